#include "estimate/rmga/pose_refiner.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "camera/sphere_silhouette.h"
#include "geometry/se3.h"

namespace vdock {

namespace {}  // namespace

PoseRefiner::PoseRefiner(const StereoRig& rig, const MarkerModel& model,
                         const RefineOptions& options)
    : rig_(rig), model_(model), options_(options) {
  // Rings spread from 0.55 to 1.45 radii: any ring crossing the blob's edge gives a
  // gradient, so the basin covers the GA's plateau (its best pose can be a quarter
  // radius off while still scoring F = 1 on nearest-pixel samples).
  ring_rho_ = {0.55, 0.7, 0.82, 0.92, 1.08, 1.18, 1.3, 1.45};
  ring_target_ = {1, 1, 1, 1, 0, 0, 0, 0};
}

double PoseRefiner::accumulate(const LabelMap& left, const LabelMap& right,
                               const std::vector<Term>& terms, const Eigen::Isometry3d& T,
                               double log_scale, Matrix7d* H, Vector7d* g, int* count) const {
  double cost = 0.0;
  int n = 0;
  if (H) {
    H->setZero();
    g->setZero();
  }
  const Eigen::Matrix3d R_rl = rig_.T_right_left.linear();
  for (const Term& term : terms) {
    const auto& sphere = model_.spheres[term.sphere];
    const Eigen::Vector3d c_left = T * sphere.center_mm;
    const Eigen::Vector3d c = term.right ? Eigen::Vector3d(rig_.T_right_left * c_left) : c_left;
    SphereSilhouette sil;
    if (c.z() <= 1.05 * sphere.radius_mm || !sphereSilhouette(c, sphere.radius_mm, &sil)) continue;
    const PinholeCamera& cam = term.right ? rig_.right : rig_.left;
    const LabelMap& map = term.right ? right : left;
    Eigen::Matrix<double, 3, 6> dp;
    dp.leftCols<3>().setIdentity();
    dp.rightCols<3>() = -skew(c_left);
    if (term.right) dp = R_rl * dp;
    const double scale = std::exp(log_scale);
    for (size_t k = 0; k < ring_rho_.size(); ++k) {
      for (int i = 0; i < angles_; ++i) {
        const double ang = 2.0 * M_PI * (i + 0.5 * (k % 2)) / angles_;
        const Eigen::Vector3d s = sil.point(ring_rho_[k] * scale, ang);
        const Eigen::Vector3d offset = s - sil.center;
        if (s.z() <= 1e-6) continue;
        Eigen::Matrix<double, 2, 3> J;
        const Eigen::Vector2d uv = H ? cam.project(s, &J) : cam.project(s);
        float du = 0, dv = 0;
        const double m = map.sample(uv.x(), uv.y(), term.channel, &du, &dv);
        const double res = m - ring_target_[k];
        cost += res * res;
        ++n;
        if (H) {
          const Eigen::RowVector3d grad = Eigen::RowVector2d(du, dv) * J;
          Eigen::Matrix<double, 1, 7> row;
          row.head<6>() = grad * dp;
          row(6) = grad * offset;
          H->noalias() += row.transpose() * row;
          g->noalias() += row.transpose() * res;
        }
      }
    }
  }
  if (count) *count = n;
  return cost;
}

RefineResult PoseRefiner::refine(const LabelMap& left, const LabelMap& right,
                                 const Eigen::Isometry3d& T_init,
                                 const std::vector<double>& hue_scores,
                                 const std::vector<double>& brightness_scores) const {
  const int ns = static_cast<int>(model_.spheres.size());
  std::vector<Term> terms;
  for (int view = 0; view < 2; ++view)
    for (int s = 0; s < ns; ++s) {
      const size_t idx = static_cast<size_t>(view * ns + s);
      if (idx < hue_scores.size() && hue_scores[idx] >= options_.min_channel_score)
        terms.push_back({s, view == 1, model_.spheres[s].color});
      if (idx < brightness_scores.size() && brightness_scores[idx] >= options_.min_brightness_score)
        terms.push_back({s, view == 1, left.brightness_channel});
    }

  RefineResult result;
  result.T_left_marker = T_init;
  // Six unknowns need views of at least two spheres in some image pair; with fewer
  // terms than that the problem is under-determined, so leave the pose alone.
  if (terms.size() < 3) return result;

  Matrix7d H;
  Vector7d g;
  int count = 0;
  double log_scale = 0.0;
  double cost = accumulate(left, right, terms, T_init, log_scale, &H, &g, &count);
  result.cost_before = cost;
  double lambda = 1e-3;
  Eigen::Isometry3d T = T_init;
  for (int it = 0; it < options_.max_iterations; ++it) {
    result.iterations = it + 1;
    Matrix7d A = H;
    A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
    const Vector7d step = -A.ldlt().solve(g);
    if (!step.allFinite()) break;
    const Vector6d delta = step.head<6>();
    const Eigen::Isometry3d T_try = perturbLeft(T, delta);
    const double scale_try = std::clamp(log_scale + step(6), -0.4, 0.4);
    int count_try = 0;
    const double cost_try =
        accumulate(left, right, terms, T_try, scale_try, nullptr, nullptr, &count_try);
    if (cost_try < cost && count_try >= count - 4) {
      T = T_try;
      log_scale = scale_try;
      cost = accumulate(left, right, terms, T, log_scale, &H, &g, &count);
      lambda = std::max(1e-7, lambda * 0.3);
      if (delta.head<3>().norm() < options_.min_step_mm && delta.tail<3>().norm() < 1e-5) {
        result.converged = true;
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e4) {
        result.converged = true;  // no downhill step left: a minimum
        break;
      }
    }
  }
  result.T_left_marker = T;
  result.cost_after = cost;
  result.residuals = count;
  result.silhouette_scale = std::exp(log_scale);
  if (count > 7) {
    const double sigma2 = cost / (count - 7);
    Eigen::FullPivLU<Matrix7d> lu(H);
    if (lu.isInvertible())
      result.covariance = Matrix6d(sigma2 * lu.inverse().topLeftCorner<6, 6>());
  }
  return result;
}

}  // namespace vdock
