#include "estimate/rmga/sphere_centre_pull_in.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "estimate/rmga/linear_light.h"
#include "estimate/rmga/pose_levenberg_marquardt.h"
#include "estimate/rmga/sphere_image_centre.h"
#include "geometry/se3.h"

namespace vdock {

namespace {

struct BlobCentre {
  int sphere;
  bool right;
  Eigen::Vector2d uv;
};

// Predicted centre (pixels) and, if asked, the approximate radius (pixels) of sphere s's
// image (sphere_image_centre.h).
bool predict(const StereoRig& rig, const MarkerModel& model, const Eigen::Isometry3d& T, int s,
             bool right, Eigen::Vector2d* uv, double* radius_px) {
  const auto& sphere = model.spheres[s];
  Eigen::Vector3d c;
  if (!sphereImageCentreInView(rig, sphere, T, right, uv, &c)) return false;
  const PinholeCamera& cam = right ? rig.right : rig.left;
  if (radius_px) *radius_px = 0.5 * (cam.fx() + cam.fy()) * sphere.radius_mm / c.norm();
  return true;
}

// Mean shift of a disc of radius w on channel `ch` of the map, from uv, each pixel's
// membership weighted by its brightest channel in linear light when the frame is
// given. False when the disc's mean membership ends below min_mean.
bool meanShift(const LabelMap& map, const cv::Mat* bgr, int ch, Eigen::Vector2d uv, double w,
               double min_mean, int iterations, Eigen::Vector2d* out) {
  const auto& lin = srgbToLinearTable();
  const double w2 = w * w;
  double mean = 0.0;
  for (int it = 0; it < iterations; ++it) {
    const int x0 = std::max(0, static_cast<int>(std::floor(uv.x() - w)));
    const int x1 = std::min(map.width - 1, static_cast<int>(std::ceil(uv.x() + w)));
    const int y0 = std::max(0, static_cast<int>(std::floor(uv.y() - w)));
    const int y1 = std::min(map.height - 1, static_cast<int>(std::ceil(uv.y() + w)));
    double sm = 0, sw = 0, sx = 0, sy = 0;
    int n = 0;
    for (int y = y0; y <= y1; ++y) {
      const double dy = y - uv.y();
      const uint8_t* row = bgr ? bgr->ptr<uint8_t>(y) : nullptr;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x - uv.x();
        if (dx * dx + dy * dy > w2) continue;
        ++n;
        const double m = map.at(x, y, ch);
        if (m <= 0) continue;
        sm += m;
        const double wm =
            row ? m * std::max({lin[row[3 * x]], lin[row[3 * x + 1]], lin[row[3 * x + 2]]}) : m;
        sw += wm;
        sx += wm * x;
        sy += wm * y;
      }
    }
    if (n == 0 || sw <= 0) return false;
    mean = sm / (255.0 * n);
    const Eigen::Vector2d next(sx / sw, sy / sw);
    const double shift = (next - uv).norm();
    uv = next;
    if (shift < 0.1) break;
  }
  if (mean < min_mean) return false;
  *out = uv;
  return true;
}

}  // namespace

PullInResult pullInOnBlobs(const StereoRig& rig, const MarkerModel& model, const LabelMap& left,
                           const LabelMap& right, const Eigen::Isometry3d& T_left_marker,
                           const PullInOptions& options, const cv::Mat* left_bgr,
                           const cv::Mat* right_bgr) {
  PullInResult result;
  result.T_left_marker = T_left_marker;
  const int ns = static_cast<int>(model.spheres.size());
  std::vector<BlobCentre> blobs;
  for (int s = 0; s < ns; ++s) {
    int views = 0;
    for (int v = 0; v < 2; ++v) {
      const bool is_right = v == 1;
      const LabelMap& map = is_right ? right : left;
      const cv::Mat* bgr = is_right ? right_bgr : left_bgr;
      if (bgr && (bgr->type() != CV_8UC3 || bgr->cols != map.width || bgr->rows != map.height))
        bgr = nullptr;
      Eigen::Vector2d uv, found;
      double r;
      if (!predict(rig, model, T_left_marker, s, is_right, &uv, &r)) continue;
      if (uv.x() < 0 || uv.y() < 0 || uv.x() > map.width - 1 || uv.y() > map.height - 1) continue;
      if (!meanShift(map, bgr, model.spheres[s].color, uv, std::max(2.0, options.window_radii * r),
                     options.min_mean_membership, options.max_shift_iterations, &found))
        continue;
      blobs.push_back({s, is_right, found});
      result.largest_shift_px = std::max(result.largest_shift_px, (found - uv).norm());
      ++views;
    }
    result.spheres_in_both += views == 2;
  }
  result.views = static_cast<int>(blobs.size());
  if (result.spheres_in_both < 2) return result;

  const auto residuals = [&](const Eigen::Isometry3d& T, Eigen::VectorXd* r) {
    r->resize(2 * static_cast<Eigen::Index>(blobs.size()));
    for (size_t i = 0; i < blobs.size(); ++i) {
      Eigen::Vector2d uv;
      if (!predict(rig, model, T, blobs[i].sphere, blobs[i].right, &uv, nullptr)) return false;
      r->segment<2>(2 * static_cast<Eigen::Index>(i)) = uv - blobs[i].uv;
    }
    return true;
  };
  Eigen::Isometry3d T = T_left_marker;
  Eigen::VectorXd r;
  if (!residuals(T, &r)) return result;
  const double n = static_cast<double>(blobs.size());
  result.rms_before_px = std::sqrt(r.squaredNorm() / n);
  const auto solve = [](const Matrix6d& H, const Vector6d& g, double lambda) {
    Matrix6d A = H;
    A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
    return Vector6d(-A.ldlt().solve(g));
  };
  levenbergMarquardtPose(residuals, solve, 20, &T, &r);
  result.rms_after_px = std::sqrt(r.squaredNorm() / n);
  if (result.rms_after_px < result.rms_before_px) {
    result.T_left_marker = T;
    result.moved = true;
  }
  return result;
}

}  // namespace vdock
