#include "estimate/rmga/sphere_axis_rotation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include "estimate/blob_triangulation.h"
#include "estimate/rmga/pose_levenberg_marquardt.h"
#include "estimate/rmga/sphere_contrast.h"
#include "estimate/rmga/sphere_image_centre.h"

namespace vdock {

Eigen::Isometry3d turnedAboutAxis(const Eigen::Isometry3d& T, const Eigen::Vector3d& pivot,
                                  const Eigen::Vector3d& axis, double angle_rad) {
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(angle_rad, axis).toRotationMatrix();
  turn.translation() = pivot - turn.linear() * pivot;
  return turn * T;
}

Eigen::Isometry3d bestRotationAboutSphereAxis(const MarkerFitness& fitness, const StereoRig& rig,
                                              const MarkerModel& model,
                                              const Eigen::Isometry3d& T_left_marker, int a, int b,
                                              double min_gain) {
  const Eigen::Isometry3d& T = T_left_marker;
  const Eigen::Vector3d ca = T * model.spheres[a].center_mm;
  const Eigen::Vector3d cb = T * model.spheres[b].center_mm;
  if ((cb - ca).norm() < 1e-6) return T;
  const Eigen::Vector3d pivot = 0.5 * (ca + cb);
  const Eigen::Vector3d axis = (cb - ca).normalized();
  const auto turned = [&](double angle_deg) {
    return turnedAboutAxis(T, pivot, axis, angle_deg * M_PI / 180.0);
  };
  const auto other_in_view = [&](const Eigen::Isometry3d& P) {
    for (int s = 0; s < static_cast<int>(model.spheres.size()); ++s) {
      if (s == a || s == b) continue;
      for (bool right : {false, true}) {
        const PinholeCamera& cam = right ? rig.right : rig.left;
        const Eigen::Vector3d c = (right ? rig.T_right_left * P : P) * model.spheres[s].center_mm;
        if (c.z() > 0 && cam.inImage(cam.project(c))) return true;
      }
    }
    return false;
  };
  const double fitness_T = fitness.evaluate(T).total;
  double best_deg = 0.0, best_f = fitness_T;
  const auto consider = [&](double angle_deg) {
    const Eigen::Isometry3d P = turned(angle_deg);
    if (!other_in_view(P)) return;
    const double f = fitness.evaluate(P).total;
    if (f > best_f) best_f = f, best_deg = angle_deg;
  };
  for (int step = 1; step < 72; ++step) consider(5.0 * step);
  if (best_deg == 0.0) return T;
  const double coarse_deg = best_deg;
  for (int step = -4; step <= 4; ++step)
    if (step != 0) consider(coarse_deg + step);
  return best_f >= fitness_T + min_gain ? turned(best_deg) : T;
}

namespace {

// The other spheres' evidence at pose P: the sum over them of the weaker view's
// significance, and whether every one passed the thresholds in both views (the score is
// complete only then: the first view that fails ends the measuring). False (unscored)
// when a view cannot measure one of them before any failed.
bool contrastEvidence(const StereoRig& rig, const MarkerModel& model, const Eigen::Isometry3d& P,
                      int a, int b, const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                      const AxisContrastOptions& o, double* score, bool* passed) {
  const int n = static_cast<int>(model.spheres.size());
  *score = 0.0;
  *passed = true;
  for (int s = 0; s < n; ++s) {
    if (s == a || s == b) continue;
    double weaker = std::numeric_limits<double>::infinity();
    for (bool right : {false, true}) {
      Eigen::Vector2d uv;
      double radius_px;
      if (!sphereImageInView(rig, model, P, s, right, &uv, &radius_px)) return false;
      // The ring (1.8 radii) must clear every other sphere's image.
      for (int k = 0; k < n; ++k) {
        Eigen::Vector2d uv_k;
        double radius_k;
        if (k == s || !sphereImageInView(rig, model, P, k, right, &uv_k, &radius_k)) continue;
        if ((uv_k - uv).norm() < 1.8 * radius_px + radius_k) return false;
      }
      SphereContrast c;
      if (!measureSphereContrast(right ? right_bgr : left_bgr, uv, radius_px,
                                 model.colors[model.spheres[s].color], &c))
        return false;
      const double z = c.colour >= o.min_colour ? c.significance() : 0.0;
      weaker = std::min(weaker, z);
      // Failed already: the callers use the score of passing poses only.
      if (weaker < o.min_significance) {
        *passed = false;
        return true;
      }
    }
    *score += std::max(weaker, 0.0);
    *passed = *passed && weaker >= o.min_significance;
  }
  return true;
}

}  // namespace

bool sphereImageInView(const StereoRig& rig, const MarkerModel& model,
                       const Eigen::Isometry3d& T_left_marker, int s, bool right,
                       Eigen::Vector2d* uv, double* radius_px) {
  const MarkerSphere& sphere = model.spheres[s];
  const PinholeCamera& cam = right ? rig.right : rig.left;
  const Eigen::Vector3d c =
      (right ? rig.T_right_left * T_left_marker : T_left_marker) * sphere.center_mm;
  if (c.z() <= 1.2 * sphere.radius_mm) return false;
  *uv = cam.project(c);
  *radius_px = cam.fx() * sphere.radius_mm /
               std::sqrt(c.squaredNorm() - sphere.radius_mm * sphere.radius_mm);
  return cam.inImage(*uv);
}

namespace {

// One candidate turn carried through: every sphere's image located near where the turned
// pose puts it, and the pose fitted to those centres.
struct LocatedFit {
  bool ok = false;
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  double score = 0.0;               // the other spheres' evidence at the fitted pose
  double rms_px = 0.0;              // of the fitted centres
  std::vector<Eigen::Vector2d> uv;  // located centres, sphere-major, left then right
  std::vector<double> radius_px;    // predicted radii, same order
};

// A sphere's image located in one view: where the pose puts it (uv, radius_px), whether
// it was located there with its colour and significance (measured), where (found) and
// its contrast.
struct LocatedImage {
  bool done = false, measured = false;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero(), found = Eigen::Vector2d::Zero();
  double radius_px = 0.0;
  SphereContrast contrast;
};

// The located images of a and b, which every turn about their axis leaves in place, so
// the candidates of one search share them (index 2 * (sphere is b) + view).
using AxisSphereImages = std::array<LocatedImage, 4>;

// The turn puts the other spheres near their images, but only as near as the axis
// allows: its direction in depth rests on the two spheres' disparities (at 850 mm a
// pixel of disparity is 9 mm of depth), and the two-sphere rim fit's disparities were
// 4-6 px off at 40 FTU by night (the axis' yaw 40 degrees off), so the best turn on the
// circle was 80-90 degrees from the truth although it put the third sphere on its image.
// So every sphere's image is located on the frames (the most contrast within a radius of
// where the turned pose puts it; on the four frames of the sweep's misses 0.1-1 px from
// the truth for the bright spheres, 0.3-3.5 px for the faint one), and the pose fitted
// to those centres in both views, each weighted by its significance (a centre's error
// goes as the noise over the contrast), from the turned pose and from the model's
// centres aligned (Umeyama) to the centres triangulated from the two views; the fit of
// smaller residual is kept. A view of a or b whose contrast does not pass (a sphere
// darker than the water, say) keeps the place T gives it, at the weight of the clearest
// located centre. Not ok when another sphere is not located in both views or the fitted
// pose's evidence no longer passes.
LocatedFit locateAndFit(const StereoRig& rig, const MarkerModel& model, const Eigen::Isometry3d& T,
                        const Eigen::Isometry3d& T_turned, int a, int b, const cv::Mat& left_bgr,
                        const cv::Mat& right_bgr, const AxisContrastOptions& o,
                        AxisSphereImages* axis_images = nullptr) {
  LocatedFit fit;
  struct Target {
    int sphere;
    bool right;
    Eigen::Vector2d uv;
    double weight;
  };
  std::vector<Target> targets;
  const int n = static_cast<int>(model.spheres.size());
  double clearest = 0.0;
  for (int s = 0; s < n; ++s)
    for (bool right : {false, true}) {
      LocatedImage own;
      LocatedImage& im =
          axis_images && (s == a || s == b) ? (*axis_images)[2 * (s == b) + right] : own;
      if (!im.done) {
        im.done = true;
        im.measured = sphereImageInView(rig, model, T_turned, s, right, &im.uv, &im.radius_px) &&
                      locateSphereByContrast(right ? right_bgr : left_bgr, im.uv, im.radius_px,
                                             model.colors[model.spheres[s].color], im.radius_px,
                                             &im.found, &im.contrast) &&
                      im.contrast.colour >= o.min_colour &&
                      im.contrast.significance() >= o.min_significance;
      }
      Eigen::Vector2d uv = im.uv;
      const Eigen::Vector2d& found = im.found;
      const double radius_px = im.radius_px;
      const SphereContrast& contrast = im.contrast;
      const bool measured = im.measured;
      if (measured) {
        targets.push_back({s, right, found, contrast.significance()});
        clearest = std::max(clearest, contrast.significance());
      } else if (s == a || s == b) {
        Eigen::Vector3d c;
        if (!sphereImageCentreInView(rig, model.spheres[s], T, right, &uv, &c)) return fit;
        targets.push_back({s, right, uv, -1.0});
      } else {
        return fit;
      }
      fit.uv.push_back(targets.back().uv);
      fit.radius_px.push_back(radius_px);
    }
  for (Target& t : targets)
    if (t.weight < 0.0) t.weight = clearest;
  const auto residuals = [&](const Eigen::Isometry3d& P, Eigen::VectorXd* r) {
    r->resize(2 * static_cast<Eigen::Index>(targets.size()));
    for (size_t i = 0; i < targets.size(); ++i) {
      Eigen::Vector2d uv;
      Eigen::Vector3d c;
      if (!sphereImageCentreInView(rig, model.spheres[targets[i].sphere], P, targets[i].right, &uv,
                                   &c))
        return false;
      r->segment<2>(2 * static_cast<Eigen::Index>(i)) = targets[i].weight * (uv - targets[i].uv);
    }
    return true;
  };
  const auto solve = [](const Matrix6d& H, const Vector6d& g, double lambda) {
    Matrix6d A = H;
    A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
    return Vector6d(-A.ldlt().solve(g));
  };
  std::vector<Eigen::Isometry3d> starts{T_turned};
  const Eigen::Matrix3d R_lr = rig.T_right_left.linear().transpose();
  const Eigen::Vector3d o_right = -(R_lr * rig.T_right_left.translation());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  bool triangulated = true;
  for (int s = 0; s < n && triangulated; ++s) {
    Eigen::Vector3d p;
    triangulated =
        triangulateMidpoint(Eigen::Vector3d::Zero(), rig.left.pixelToRay(targets[2 * s].uv),
                            o_right, R_lr * rig.right.pixelToRay(targets[2 * s + 1].uv), &p);
    src.col(s) = model.spheres[s].center_mm;
    dst.col(s) = p;
  }
  if (triangulated)
    starts.push_back(Eigen::Isometry3d(Eigen::Matrix4d(Eigen::umeyama(src, dst, false))));
  double best_sq = std::numeric_limits<double>::infinity();
  Eigen::VectorXd r;
  for (const Eigen::Isometry3d& start : starts) {
    Eigen::Isometry3d P = start;
    Eigen::VectorXd rp;
    if (!residuals(P, &rp)) continue;
    levenbergMarquardtPose(residuals, solve, 30, &P, &rp);
    if (rp.squaredNorm() < best_sq) best_sq = rp.squaredNorm(), fit.T_left_marker = P, r = rp;
  }
  if (!std::isfinite(best_sq)) return fit;
  double sum_sq = 0.0;
  for (size_t i = 0; i < targets.size(); ++i)
    sum_sq += r.segment<2>(2 * static_cast<Eigen::Index>(i)).squaredNorm() /
              (targets[i].weight * targets[i].weight);
  fit.rms_px = std::sqrt(sum_sq / static_cast<double>(targets.size()));
  bool passed = false;
  fit.ok = contrastEvidence(rig, model, fit.T_left_marker, a, b, left_bgr, right_bgr, o, &fit.score,
                            &passed) &&
           passed;
  return fit;
}

}  // namespace

AxisContrastResult rotationAboutSphereAxisByContrast(const StereoRig& rig, const MarkerModel& model,
                                                     const Eigen::Isometry3d& T, int a, int b,
                                                     const cv::Mat& left_bgr,
                                                     const cv::Mat& right_bgr,
                                                     const AxisContrastOptions& o) {
  AxisContrastResult result;
  const int n = static_cast<int>(model.spheres.size());
  const Eigen::Vector3d ca = T * model.spheres[a].center_mm;
  const Eigen::Vector3d cb = T * model.spheres[b].center_mm;
  if ((cb - ca).norm() < 1e-6 || n < 3) return result;
  const Eigen::Vector3d pivot = 0.5 * (ca + cb);
  const Eigen::Vector3d axis = (cb - ca).normalized();
  const auto turned = [&](double angle_deg) {
    return turnedAboutAxis(T, pivot, axis, angle_deg * M_PI / 180.0);
  };
  struct Scored {
    double angle_deg, score;
  };
  std::vector<Scored> passing;
  for (int step = 0; step < 72; ++step) {
    Scored sc{5.0 * step, 0.0};
    bool passed = false;
    if (contrastEvidence(rig, model, turned(sc.angle_deg), a, b, left_bgr, right_bgr, o, &sc.score,
                         &passed) &&
        passed)
      passing.push_back(sc);
  }
  // Candidates: the best passing turn, and the best of those that put the other spheres
  // at least 4 radii from every candidate's places (beyond any overlap of the discs and
  // rings, or the halo's wing). Where the circle of places is seen nearly edge-on it
  // passes the sphere's image twice, 50-60 degrees apart (40 FTU by day, 845 mm); the
  // located centres then agree and the fits decide between the two by the disparity.
  std::sort(passing.begin(), passing.end(),
            [](const Scored& x, const Scored& y) { return x.score > y.score; });
  std::vector<Eigen::Isometry3d> candidates;
  for (const Scored& sc : passing) {
    const Eigen::Isometry3d P = turned(sc.angle_deg);
    bool apart = true;
    for (const Eigen::Isometry3d& C : candidates)
      for (int s = 0; s < n; ++s)
        if (s != a && s != b &&
            (P * model.spheres[s].center_mm - C * model.spheres[s].center_mm).norm() <
                4.0 * model.spheres[s].radius_mm)
          apart = false;
    if (apart) candidates.push_back(P);
    if (candidates.size() == 3) break;
  }
  std::vector<LocatedFit> fits;
  AxisSphereImages axis_images;
  for (const Eigen::Isometry3d& C : candidates) {
    LocatedFit f = locateAndFit(rig, model, T, C, a, b, left_bgr, right_bgr, o, &axis_images);
    if (f.ok) fits.push_back(f);
  }
  if (fits.empty()) return result;
  // Two fits that rest on different places of another sphere in a view (more than its
  // radius apart): two places show it, and nothing tells which is the sphere.
  size_t best = 0;
  for (size_t i = 1; i < fits.size(); ++i)
    if (fits[i].rms_px < fits[best].rms_px) best = i;
  for (size_t i = 0; i < fits.size(); ++i)
    for (int s = 0; s < n; ++s)
      for (int v = 0; v < 2; ++v) {
        const size_t k = 2 * s + v;
        if (s != a && s != b && (fits[i].uv[k] - fits[best].uv[k]).norm() > fits[best].radius_px[k])
          result.rival_significance = std::max(result.rival_significance, fits[i].score);
      }
  if (result.rival_significance > 0.0) return result;
  result.found = true;
  result.T_left_marker = fits[best].T_left_marker;
  result.significance = fits[best].score;
  result.fit_rms_px = fits[best].rms_px;
  return result;
}

AxisContrastResult fitToLocatedSphereCentres(const StereoRig& rig, const MarkerModel& model,
                                             const Eigen::Isometry3d& T_start,
                                             const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                             const AxisContrastOptions& options) {
  AxisContrastResult result;
  const LocatedFit f =
      locateAndFit(rig, model, T_start, T_start, -1, -1, left_bgr, right_bgr, options);
  if (!f.ok) return result;
  result.found = true;
  result.T_left_marker = f.T_left_marker;
  result.significance = f.score;
  result.fit_rms_px = f.rms_px;
  return result;
}

}  // namespace vdock
