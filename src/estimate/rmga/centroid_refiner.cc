#include "estimate/rmga/centroid_refiner.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "camera/sphere_silhouette.h"
#include "geometry/se3.h"

namespace vdock {

namespace {

struct Measurement {
  int sphere;
  bool right;
  Eigen::Vector2d uv;
};

// Outline points per silhouette: their mean is the outline's centre to well under
// 0.01 px for the near-elliptic outlines of a sphere (checked against 64 points).
constexpr int kOutline = 8;

}  // namespace

CentroidRefiner::CentroidRefiner(const StereoRig& rig, const MarkerModel& model)
    : rig_(rig), model_(model) {}

bool CentroidRefiner::predictCentre(const Eigen::Isometry3d& T, int s, bool right,
                                    Eigen::Vector2d* uv, double* radius_px) const {
  const auto& sphere = model_.spheres[s];
  const Eigen::Vector3d c_left = T * sphere.center_mm;
  const Eigen::Vector3d c = right ? Eigen::Vector3d(rig_.T_right_left * c_left) : c_left;
  SphereSilhouette sil;
  if (c.z() <= 1.2 * sphere.radius_mm || !sphereSilhouette(c, sphere.radius_mm, &sil)) return false;
  const PinholeCamera& cam = right ? rig_.right : rig_.left;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double rsum = 0.0;
  std::array<Eigen::Vector2d, kOutline> pts;
  for (int i = 0; i < kOutline; ++i) {
    const double ang = 2.0 * M_PI * i / kOutline;
    pts[i] = cam.project(sil.point(1.0, ang));
    sum += pts[i];
  }
  *uv = sum / kOutline;
  for (const auto& p : pts) rsum += (p - *uv).norm();
  *radius_px = rsum / kOutline;
  return true;
}

RefineResult CentroidRefiner::refine(const LabelMap& left, const LabelMap& right,
                                     const Eigen::Isometry3d& T_init) const {
  RefineResult result;
  result.T_left_marker = T_init;
  Eigen::Isometry3d T = T_init;
  const int ns = static_cast<int>(model_.spheres.size());

  for (int outer = 0; outer < 6; ++outer) {
    const Eigen::Isometry3d T_round = T;
    // 1. Centroids in windows around the predicted silhouettes.
    std::vector<Measurement> meas;
    int both = 0;
    for (int s = 0; s < ns; ++s) {
      int views = 0;
      for (int v = 0; v < 2; ++v) {
        const bool is_right = v == 1;
        const LabelMap& map = is_right ? right : left;
        Eigen::Vector2d uv;
        double rad;
        if (!predictCentre(T, s, is_right, &uv, &rad)) continue;
        const double W = 1.3 * rad + 2.0;  // window: the annulus test reaches this far
        if (uv.x() - W < 0 || uv.y() - W < 0 || uv.x() + W > map.width - 1 ||
            uv.y() + W > map.height - 1)
          continue;
        bool overlaps = false;
        for (int o = 0; o < ns && !overlaps; ++o) {
          if (o == s) continue;
          Eigen::Vector2d uvo;
          double rado;
          if (predictCentre(T, o, is_right, &uvo, &rado) && (uvo - uv).norm() < W + rado)
            overlaps = true;
        }
        if (overlaps) continue;
        const int channel = model_.spheres[s].color;
        // Centroid over the disk of 1.15 radii; the annulus from 1.15 to 1.3 radii must
        // be nearly free of the colour, else clutter of that colour touches the sphere
        // and would pull the centroid: such a view is left out.
        double sx = 0, sy = 0, sm = 0, ring = 0, rx = 0, ry = 0;
        int ring_n = 0;
        const int x0 = static_cast<int>(std::floor(uv.x() - W)),
                  x1 = static_cast<int>(std::ceil(uv.x() + W));
        const int y0 = static_cast<int>(std::floor(uv.y() - W)),
                  y1 = static_cast<int>(std::ceil(uv.y() + W));
        const double Win = 1.15 * rad + 1.0;
        const double W2 = W * W, Win2 = Win * Win;
        for (int y = y0; y <= y1; ++y) {
          const double dy = y - uv.y();
          for (int x = x0; x <= x1; ++x) {
            const double dx = x - uv.x();
            const double d2 = dx * dx + dy * dy;
            if (d2 > W2) continue;
            // (Equal weights for pixels >= 110 were tried: better in clear water, but
            // repeated full-image tracking in the estimator benchmark then drifted to a
            // wrong pose, F 0.82, 33 mm off.)
            const double m = map.at(x, y, channel);
            if (d2 > Win2) {
              ring += m;
              rx += m * dx;
              ry += m * dy;
              ++ring_n;
              continue;
            }
            sx += m * x;
            sy += m * y;
            sm += m;
          }
        }
        // A glow halo (forward scatter of the sphere's own light) fills the annulus
        // evenly and does not move the centroid; clutter touching the sphere fills one
        // side of it. So a coloured annulus rejects the view only when lopsided: its
        // colour's centroid off the centre by more than a quarter of the annulus radius.
        if (ring_n > 0 && ring / (255.0 * ring_n) > 0.15) {
          const double offset = std::hypot(rx, ry) / ring;
          if (!(offset < 0.25 * 1.22 * rad)) continue;
        }
        // At least 30 % of the disk must carry the colour.
        if (sm < 0.3 * 255.0 * M_PI * rad * rad) continue;
        meas.push_back({s, is_right, {sx / sm, sy / sm}});
        ++views;
      }
      both += views == 2;
    }
    if (both < 2 || meas.size() < 5) break;

    // 2. Levenberg-Marquardt on centroid reprojection, numeric Jacobian.
    auto residuals = [&](const Eigen::Isometry3d& P, Eigen::VectorXd* r) {
      r->resize(2 * static_cast<Eigen::Index>(meas.size()));
      for (size_t i = 0; i < meas.size(); ++i) {
        Eigen::Vector2d uv;
        double rad;
        if (!predictCentre(P, meas[i].sphere, meas[i].right, &uv, &rad)) return false;
        r->segment<2>(2 * i) = uv - meas[i].uv;
      }
      return true;
    };
    Eigen::VectorXd r;
    if (!residuals(T, &r)) break;
    if (outer == 0) result.cost_before = r.squaredNorm();
    double lambda = 1e-3;
    Matrix6d last_H = Matrix6d::Zero();
    for (int it = 0; it < 10; ++it) {
      ++result.iterations;
      Eigen::MatrixXd J(r.size(), 6);
      bool ok = true;
      for (int k = 0; k < 6 && ok; ++k) {
        Vector6d d = Vector6d::Zero();
        const double h = k < 3 ? 1e-3 : 1e-6;
        d[k] = h;
        Eigen::VectorXd rp;
        ok = residuals(perturbLeft(T, d), &rp);
        if (ok) J.col(k) = (rp - r) / h;
      }
      if (!ok) break;
      const Matrix6d H = J.transpose() * J;
      last_H = H;
      const Vector6d g = J.transpose() * r;
      Matrix6d A = H;
      A.diagonal() += lambda * (H.diagonal().array() + 1e-12).matrix();
      const Vector6d step = -A.ldlt().solve(g);
      if (!step.allFinite()) break;
      const Eigen::Isometry3d T_try = perturbLeft(T, step);
      Eigen::VectorXd r_try;
      if (residuals(T_try, &r_try) && r_try.squaredNorm() < r.squaredNorm()) {
        T = T_try;
        r = r_try;
        lambda = std::max(1e-9, lambda * 0.3);
        if (step.head<3>().norm() < 1e-3 && step.tail<3>().norm() < 1e-6) break;
      } else {
        lambda *= 10;
        if (lambda > 1e6) break;
      }
    }
    result.cost_after = r.squaredNorm();
    result.residuals = static_cast<int>(r.size());
    if (result.residuals > 6) {
      // Pixel residual variance from the fit, propagated through the Gauss-Newton
      // normal equations: covariance of (translation mm, rotation rad).
      const double sigma2 = result.cost_after / (result.residuals - 6);
      Eigen::FullPivLU<Matrix6d> lu(last_H);
      if (lu.isInvertible()) result.covariance = Matrix6d(sigma2 * lu.inverse());
    }
    result.converged = true;
    // Re-centre the windows until they stop moving: a window off the sphere pulls its
    // centroid toward its own centre wherever a glow halo spreads the colour.
    if ((T.translation() - T_round.translation()).norm() < 0.05 &&
        rotationAngleBetween(T, T_round) < 1e-4)
      break;
  }
  result.T_left_marker = T;
  return result;
}

}  // namespace vdock
