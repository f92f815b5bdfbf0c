#pragma once
// Levenberg-Marquardt on a pose with a forward-difference Jacobian: the loop shared by
// the rim fit (centroid_refiner.h) and the pull-in (sphere_centre_pull_in.h).
//
// The pose is updated by a left perturbation (translation mm first, rotation rad second;
// geometry/se3.h perturbLeft), Jacobian steps 1e-3 mm and 1e-6 rad. Each iteration asks
// solve(H, g, lambda) for the step (H = J^T J, g = J^T r); a step that lowers |r|^2 is
// kept and lambda falls by 0.3 (floor 1e-9), else lambda grows tenfold and the loop ends
// above 1e6. It also ends after a kept step below 1e-3 mm and 1e-6 rad, when a perturbed
// pose cannot be evaluated, or when the step is not finite.

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimate/pose_estimate.h"
#include "geometry/se3.h"

namespace vdock {

// residuals(T, &r) returns false when r cannot be evaluated at T; r0 = residuals at T.
// False (J undefined) when a perturbed pose cannot be evaluated.
template <class Residuals>
bool numericPoseJacobian(const Residuals& residuals, const Eigen::Isometry3d& T,
                         const Eigen::VectorXd& r0, Eigen::MatrixXd* J) {
  J->resize(r0.size(), 6);
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    const double h = k < 3 ? 1e-3 : 1e-6;
    d[k] = h;
    Eigen::VectorXd rp;
    if (!residuals(perturbLeft(T, d), &rp)) return false;
    J->col(k) = (rp - r0) / h;
  }
  return true;
}

// Runs at most max_iterations iterations from *T, whose residuals are *r on entry; on
// return *T is the best pose and *r its residuals. solve(const Matrix6d& H, const
// Vector6d& g, double lambda) returns the step. Returns the iterations started.
template <class Residuals, class Solve>
int levenbergMarquardtPose(const Residuals& residuals, const Solve& solve, int max_iterations,
                           Eigen::Isometry3d* T, Eigen::VectorXd* r) {
  double lambda = 1e-3;
  int iterations = 0;
  for (int it = 0; it < max_iterations; ++it) {
    ++iterations;
    Eigen::MatrixXd J;
    if (!numericPoseJacobian(residuals, *T, *r, &J)) break;
    const Matrix6d H = J.transpose() * J;
    const Vector6d g = J.transpose() * *r;
    const Vector6d step = solve(H, g, lambda);
    if (!step.allFinite()) break;
    const Eigen::Isometry3d T_try = perturbLeft(*T, step);
    Eigen::VectorXd r_try;
    if (residuals(T_try, &r_try) && r_try.squaredNorm() < r->squaredNorm()) {
      *T = T_try;
      *r = r_try;
      lambda = std::max(1e-9, lambda * 0.3);
      if (step.head<3>().norm() < 1e-3 && step.tail<3>().norm() < 1e-6) break;
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  return iterations;
}

}  // namespace vdock
