#include "estimate/rmga/centroid_refiner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "camera/sphere_silhouette.h"
#include "estimate/rmga/linear_light.h"
#include "estimate/rmga/pose_levenberg_marquardt.h"
#include "estimate/rmga/sphere_contrast.h"
#include "estimate/rmga/sphere_image_centre.h"
#include "estimate/rmga/sphere_rim.h"
#include "geometry/se3.h"

namespace vdock {

namespace {

struct RimPoint {
  int sphere;
  bool right;
  Eigen::Vector2d xy;  // normalised coordinates (distortion removed)
};

// Outline points per silhouette, for its mean radius.
constexpr int kOutline = 8;

}  // namespace

CentroidRefiner::CentroidRefiner(const StereoRig& rig, const MarkerModel& model, bool pull_in,
                                 const PullInOptions& pull_in_options)
    : rig_(rig), model_(model), pull_in_(pull_in), pull_in_options_(pull_in_options) {}

bool CentroidRefiner::predictCentre(const Eigen::Isometry3d& T, int s, bool right,
                                    Eigen::Vector2d* uv, double* radius_px) const {
  const auto& sphere = model_.spheres[s];
  Eigen::Vector3d c;
  SphereSilhouette sil;
  if (!sphereImageCentreInView(rig_, sphere, T, right, uv, &c) ||
      !sphereSilhouette(c, sphere.radius_mm, &sil))
    return false;
  const PinholeCamera& cam = right ? rig_.right : rig_.left;
  double rsum = 0.0;
  for (int i = 0; i < kOutline; ++i) {
    const double ang = 2.0 * M_PI * i / kOutline;
    rsum += (cam.project(sil.point(1.0, ang)) - *uv).norm();
  }
  *radius_px = rsum / kOutline;
  return true;
}

namespace {

// Ray from the camera centre along d (camera frame, unit length) against the marker
// box: true when it meets the box at a distance below max_t.
bool rayMeetsBox(const MarkerBox& box, const Eigen::Isometry3d& T_marker_cam,
                 const Eigen::Vector3d& d_cam, double max_t) {
  const Eigen::Vector3d o = T_marker_cam.translation();
  const Eigen::Vector3d d = T_marker_cam.linear() * d_cam;
  const Eigen::Vector3d lo = box.center_mm - 0.5 * box.size_mm;
  const Eigen::Vector3d hi = box.center_mm + 0.5 * box.size_mm;
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  return t_near < max_t;
}

// Signed distance (normalised units, positive inside) of x from the outline of the
// sphere's image: the conic q(x) = (X.c)^2 - (|c|^2 - r^2)|X|^2, X = (x, 1), to first
// order (Sampson): q / |grad q|.
double outlineDistance(const Eigen::Vector2d& x, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d X(x.x(), x.y(), 1.0);
  const double k = c.squaredNorm() - r * r;
  const double xc = X.dot(c);
  const double q = xc * xc - k * X.squaredNorm();
  const Eigen::Vector2d grad = 2.0 * xc * c.head<2>() - 2.0 * k * x;
  return q / std::max(grad.norm(), 1e-12);
}

constexpr int kSpokes = 32;

// Where a profile p(t), t = t0 + i * step, falls through the level half-way between
// its mean over [in0, in1] and over [out0, out1] (distances along the spoke), searched
// from in1 outward; false when it does not, or rises back above the level before out0.
bool halfLevelCrossing(const std::vector<double>& p, double t0, double step, double in0, double in1,
                       double out0, double out1, double* t_edge) {
  double in = 0, out = 0;
  int n_in = 0, n_out = 0;
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * step;
    if (t >= in0 && t <= in1) in += p[i], ++n_in;
    if (t >= out0 && t <= out1) out += p[i], ++n_out;
  }
  if (n_in == 0 || n_out == 0) return false;
  in /= n_in;
  out /= n_out;
  const double mid = 0.5 * (in + out), band = 0.1 * (in - out);
  int cross = -1;
  for (int i = 1; i < n; ++i) {
    const double t = t0 + i * step;
    if (t <= in1) continue;
    if (p[i] < mid && p[i - 1] >= mid) {
      cross = i;
      break;
    }
  }
  if (cross < 0) return false;
  for (int i = cross; i < n && t0 + i * step < out0; ++i)
    if (p[i] > mid + band) return false;
  const double a = p[cross - 1], b = p[cross];
  *t_edge = t0 + (cross - 1 + (a - mid) / (a - b)) * step;
  return true;
}

// The same on the colour membership (no image at hand): inside 0.4-0.7 radii, outside
// 1.4-1.6 radii.
bool rimOnMembership(const LabelMap& map, int channel, const Eigen::Vector2d& uv,
                     const Eigen::Vector2d& dir, double rim_r, double* t_edge) {
  const double step = 0.25, t0 = 0.4 * rim_r, t1 = 1.6 * rim_r;
  const int n = static_cast<int>((t1 - t0) / step) + 1;
  std::vector<double> p(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = uv + (t0 + i * step) * dir;
    p[i] = map.sample(q.x(), q.y(), channel);
  }
  return halfLevelCrossing(p, t0, step, 0.4 * rim_r, 0.7 * rim_r, 1.4 * rim_r, 1.6 * rim_r, t_edge);
}

}  // namespace

RefineResult CentroidRefiner::refine(const LabelMap& left, const LabelMap& right,
                                     const Eigen::Isometry3d& T_init, const cv::Mat* left_bgr,
                                     const cv::Mat* right_bgr) const {
  RefineResult result;
  result.T_left_marker = T_init;
  Eigen::Isometry3d T = T_init;
  const int ns = static_cast<int>(model_.spheres.size());
  bool pulled_in = false;
  if (pull_in_) {
    const PullInResult p =
        pullInOnBlobs(rig_, model_, left, right, T_init, pull_in_options_, left_bgr, right_bgr);
    if (p.moved) {
      T = p.T_left_marker;
      pulled_in = p.views >= 5;
    }
  }

  bool by_contrast_colour = false;
  for (int outer = 0; outer < 8; ++outer) {
    const Eigen::Isometry3d T_round = T;
    // 1. Rim points of each sphere-view: along spokes from the predicted centre, the
    //    sphere's edge in the image (rimOnImage; rimOnMembership without images).
    //    Spokes whose rim the marker box hides (it stands in front of the lower part
    //    of the blue sphere of the seed marker), that near another sphere, or whose
    //    inside does not carry the sphere's colour are left out.
    std::vector<RimPoint> rims;
    std::vector<int> spheres_per_view(2, 0);
    std::vector<int> views_of(ns, 0);
    int both = 0;
    for (;;) {
      rims.clear();
      spheres_per_view.assign(2, 0);
      views_of.assign(ns, 0);
      both = 0;
      for (int s = 0; s < ns; ++s) {
        int views = 0;
        for (int v = 0; v < 2; ++v) {
          const bool is_right = v == 1;
          const LabelMap& map = is_right ? right : left;
          const PinholeCamera& cam = is_right ? rig_.right : rig_.left;
          const Eigen::Isometry3d T_cam_marker =
              is_right ? Eigen::Isometry3d(rig_.T_right_left * T) : T;
          const Eigen::Isometry3d T_marker_cam = T_cam_marker.inverse();
          Eigen::Vector2d uv;
          double rad;
          if (!predictCentre(T, s, is_right, &uv, &rad)) continue;
          // The centre must lie in the image; spokes that would leave it are left out.
          const auto in_image = [&map](const Eigen::Vector2d& p) {
            return p.x() >= 1.0 && p.y() >= 1.0 && p.x() <= map.width - 2.0 &&
                   p.y() <= map.height - 2.0;
          };
          if (!in_image(uv)) continue;
          const auto& sphere = model_.spheres[s];
          const Eigen::Vector3d c = T_cam_marker * sphere.center_mm;
          SphereSilhouette sil;
          if (!sphereSilhouette(c, sphere.radius_mm, &sil)) continue;
          // Other spheres' predicted images, grown by their own halo reach.
          std::vector<std::pair<Eigen::Vector2d, double>> others;
          for (int o = 0; o < ns; ++o) {
            if (o == s) continue;
            Eigen::Vector2d uvo;
            double rado;
            if (predictCentre(T, o, is_right, &uvo, &rado))
              others.push_back({uvo, 1.3 * rado + 2.0});
          }
          const int channel = sphere.color;
          const size_t first = rims.size();
          std::vector<int> spokes;  // the indices of the spokes measured, increasing
          for (int k = 0; k < kSpokes; ++k) {
            const double ang = 2.0 * M_PI * k / kSpokes;
            bool clean = true;
            // The box in front of the sphere's rim hides it; behind the sphere, where
            // the rim borders the box instead of water, it is only a background.
            for (double rho : {0.8, 0.9, 1.0}) {
              const Eigen::Vector3d d = sil.point(rho, ang).normalized();
              const double b = d.dot(c);
              const double disc = b * b - (c.squaredNorm() - sphere.radius_mm * sphere.radius_mm);
              const double t_sphere = b - std::sqrt(std::max(disc, 0.0));
              if (model_.box && rayMeetsBox(*model_.box, T_marker_cam, d, t_sphere)) {
                clean = false;
                break;
              }
            }
            if (!clean) continue;
            const Eigen::Vector2d rim = cam.project(sil.point(1.0, ang));
            Eigen::Vector2d dir = rim - uv;
            const double rim_r = dir.norm();
            if (rim_r < 1.0) continue;
            dir /= rim_r;
            if (!in_image(uv + 1.6 * rim_r * dir)) continue;
            for (const auto& [uvo, ro] : others)
              if ((uv + 1.6 * rim_r * dir - uvo).norm() < ro || (rim - uvo).norm() < ro)
                clean = false;
            if (!clean) continue;
            // The sphere's colour must fill the inside of the spoke: the label map's
            // membership there, or, when that left fewer than two spheres measured in
            // both views (the veil of turbid water by day beyond ~800 mm greys the
            // pixels' hue out of the class window), the colour of the inside-outside
            // difference on the frame (rimOnImage with the class).
            double member_in = 0;
            for (double f : {0.4, 0.5, 0.6, 0.7}) {
              const Eigen::Vector2d p = uv + f * rim_r * dir;
              member_in += 0.25 * map.sample(p.x(), p.y(), channel);
            }
            double t_edge = 0;
            const cv::Mat* image = is_right ? right_bgr : left_bgr;
            if (image &&
                (image->type() != CV_8UC3 || image->cols != map.width || image->rows != map.height))
              image = nullptr;
            const bool member = member_in >= 0.4;
            if (!member && !(by_contrast_colour && image)) continue;
            if (!(image ? rimOnImage(*image, uv, dir, rim_r, &t_edge,
                                     member ? nullptr : &model_.colors[channel])
                        : rimOnMembership(map, channel, uv, dir, rim_r, &t_edge))) {
              continue;
            }
            const Eigen::Vector2d edge = uv + t_edge * dir;
            rims.push_back({s, is_right, cam.pixelToNormalized(edge)});
            spokes.push_back(k);
          }
          // Rim points around at least half of the outline (a quarter of the spokes, no
          // gap wider than 180 degrees), else the apparent-size offset and the centre are
          // not separable. (The box hides about a quarter of the seed marker's blue rim;
          // a sphere near the image border keeps the spokes that stay inside.)
          int widest_gap = spokes.empty() ? kSpokes : 0;
          for (size_t i = 0; i < spokes.size(); ++i) {
            const int next = i + 1 < spokes.size() ? spokes[i + 1] : spokes[0] + kSpokes;
            widest_gap = std::max(widest_gap, next - spokes[i]);
          }
          if (static_cast<int>(spokes.size()) < kSpokes / 4 || widest_gap > kSpokes / 2) {
            rims.resize(first);
            continue;
          }
          ++views;
          ++spheres_per_view[v];
        }
        both += views == 2;
        views_of[s] = views;
      }
      // Too few spheres by the label map's colour: measure again, this round and the
      // next, with the colour of the inside-outside difference where the label map's
      // membership fails (by_contrast_colour).
      if (both >= 2 || by_contrast_colour || !left_bgr || !right_bgr) break;
      by_contrast_colour = true;
    }
    if (both < 2) break;

    // 2. Levenberg-Marquardt on the rim points' distances from the predicted outlines,
    //    numeric Jacobian. Blur, glow and the label thresholds dilate a sphere's image
    //    evenly; that offset, one per sphere (both views), is removed from its
    //    distances (eliminated in closed form: its least-squares value is their mean).
    const double f_px = 0.5 * (rig_.left.fx() + rig_.right.fx());
    auto residuals = [&](const Eigen::Isometry3d& P, Eigen::VectorXd* r) {
      r->resize(static_cast<Eigen::Index>(rims.size()));
      std::vector<double> sum(ns, 0.0);
      std::vector<int> cnt(ns, 0);
      const Eigen::Isometry3d P_right = rig_.T_right_left * P;
      for (size_t i = 0; i < rims.size(); ++i) {
        const auto& sphere = model_.spheres[rims[i].sphere];
        const Eigen::Vector3d c = (rims[i].right ? P_right : P) * sphere.center_mm;
        if (c.z() <= 1.2 * sphere.radius_mm) return false;
        const double d = f_px * outlineDistance(rims[i].xy, c, sphere.radius_mm);
        (*r)[static_cast<Eigen::Index>(i)] = d;
        sum[rims[i].sphere] += d;
        ++cnt[rims[i].sphere];
      }
      for (size_t i = 0; i < rims.size(); ++i)
        (*r)[static_cast<Eigen::Index>(i)] -= sum[rims[i].sphere] / cnt[rims[i].sphere];
      return true;
    };
    Eigen::VectorXd r;
    if (!residuals(T, &r)) break;
    if (outer == 0) result.cost_before = r.squaredNorm();
    bool full_rank = true;
    Matrix6d last_H = Matrix6d::Zero();
    // (H + lambda diag(H)) step = -g, solved on the eigenvectors of the scaled
    // H = D^1/2 S D^1/2 (D = diag H) with S's null space left out: with only two
    // spheres measured the rotation about the axis through their centres moves no rim
    // point, and the step must not wander along it (it stays as the GA found it,
    // for the estimator's observability check to resolve).
    const auto solve = [&](const Matrix6d& H, const Vector6d& g, double lambda) {
      last_H = H;
      const Eigen::Array<double, 6, 1> d_sqrt = (H.diagonal().array() + 1e-12).sqrt();
      const Matrix6d S = (H.array().colwise() / d_sqrt).rowwise() / d_sqrt.transpose();
      const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(S);
      const Vector6d gs = (g.array() / d_sqrt).matrix();
      Vector6d step_s = Vector6d::Zero();
      const double ev_max = eig.eigenvalues().maxCoeff();
      int rank = 0;
      for (int k = 0; k < 6; ++k) {
        const double ev = eig.eigenvalues()[k];
        if (ev <= 1e-9 * ev_max) continue;
        ++rank;
        const Vector6d v = eig.eigenvectors().col(k);
        step_s -= v * (v.dot(gs) / (ev + lambda));
      }
      full_rank = rank == 6;
      return Vector6d((step_s.array() / d_sqrt).matrix());
    };
    result.iterations += levenbergMarquardtPose(residuals, solve, 10, &T, &r);
    result.cost_after = r.squaredNorm();
    result.residuals = static_cast<int>(r.size());
    const int dof = result.residuals - 6 - ns;
    std::optional<Matrix6d> covariance;
    if (dof > 0 && full_rank) {
      // Pixel residual variance from the fit, propagated through the Gauss-Newton
      // normal equations: covariance of (translation mm, rotation rad).
      const double sigma2 = result.cost_after / dof;
      Eigen::FullPivLU<Matrix6d> lu(last_H);
      if (lu.isInvertible()) covariance = Matrix6d(sigma2 * lu.inverse());
    }
    result.covariance = covariance;
    result.converged = true;
    result.sphere_views = views_of;
    result.rms_px = std::sqrt(result.cost_after / std::max(1, result.residuals));
    // Re-centre the spokes until they stop moving: by less than 0.05 mm and 1e-4 rad,
    // or, from the third round on, by less than the fit's own standard error (the root
    // of the covariance's trace, translation and rotation each). Spokes measured from a
    // centre moved by less than that sample the same rims at other points, and the next
    // fit differs from this one by their noise: at 40 FTU (rims spread over 4-5 px,
    // 1.2-1.6 px residuals) the rounds wandered by 0.1-0.7 mm and 0.1-0.8 deg, within
    // 1-5 mm and 0.2-0.6 deg standard errors, until the cap of 8 rounds (7.8 rounds a
    // call in a 40 FTU dock). Stopping after the second round instead of the third was
    // measurably worse at 45-60 FTU, where the rounds still drift (docs/accuracy.md).
    const double moved_mm = (T.translation() - T_round.translation()).norm();
    const double turned_rad = rotationAngleBetween(T, T_round);
    if (moved_mm < 0.05 && turned_rad < 1e-4) break;
    if (outer >= 2 && covariance &&
        moved_mm < std::sqrt(covariance->topLeftCorner<3, 3>().trace()) &&
        turned_rad < std::sqrt(covariance->bottomRightCorner<3, 3>().trace()))
      break;
  }
  if (result.iterations == 0 && pulled_in) result.iterations = 1;
  if (result.iterations > 0) result.T_left_marker = T;
  return result;
}

}  // namespace vdock
