#include "estimate/pnp_refine.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "geometry/se3.h"

namespace vdock {

void pnpReprojectionResiduals(const PinholeCamera& camera, const std::vector<Eigen::Vector2d>& uv,
                              const std::vector<Eigen::Vector3d>& p_obj,
                              const Eigen::Isometry3d& T_cam_obj, Eigen::VectorXd* r,
                              Eigen::MatrixXd* J) {
  const int n = static_cast<int>(p_obj.size());
  r->resize(2 * n);
  if (J) J->resize(2 * n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T_cam_obj * p_obj[i];
    if (p.z() <= 1e-9) {
      r->segment<2>(2 * i).setZero();
      if (J) J->middleRows<2>(2 * i).setZero();
      continue;
    }
    if (J) {
      Eigen::Matrix<double, 2, 3> Jp;
      r->segment<2>(2 * i) = camera.project(p, &Jp) - uv[i];
      Eigen::Matrix3d skew;
      skew << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
      J->block<2, 3>(2 * i, 0) = Jp;
      J->block<2, 3>(2 * i, 3) = -Jp * skew;
    } else {
      r->segment<2>(2 * i) = camera.project(p) - uv[i];
    }
  }
}

int refinePnp(const PinholeCamera& camera, const std::vector<Eigen::Vector2d>& uv,
              const std::vector<Eigen::Vector3d>& p_obj, Eigen::Isometry3d* T_cam_obj,
              double* rms_px, const PnpRefineOptions& options) {
  const int n = static_cast<int>(p_obj.size());
  if (n < 3 || static_cast<int>(uv.size()) != n) return -1;
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  pnpReprojectionResiduals(camera, uv, p_obj, *T_cam_obj, &r, &J);
  double cost = r.squaredNorm();
  double mu = options.initial_mu;
  int it = 0;
  bool done = false;
  while (!done && it < options.max_iterations) {
    ++it;
    const Eigen::Matrix<double, 6, 6> JtJ = J.transpose() * J;
    const Vector6d g = J.transpose() * r;
    if (g.lpNorm<Eigen::Infinity>() < options.gradient_tolerance) break;
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> A = JtJ;
      A.diagonal() *= 1.0 + mu;
      const Vector6d delta = -A.ldlt().solve(g);
      const Eigen::Isometry3d T_new = perturbLeft(*T_cam_obj, delta);
      pnpReprojectionResiduals(camera, uv, p_obj, T_new, &r_new);
      const double cost_new = r_new.squaredNorm();
      if (cost_new < cost) {
        done = cost - cost_new < options.cost_tolerance * cost ||
               delta.norm() < options.step_tolerance;
        *T_cam_obj = T_new;
        cost = cost_new;
        mu = std::max(mu * 0.1, 1e-12);
        improved = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!improved) break;
    pnpReprojectionResiduals(camera, uv, p_obj, *T_cam_obj, &r, &J);
  }
  if (rms_px) *rms_px = std::sqrt(cost / n);
  return it;
}

}  // namespace vdock
