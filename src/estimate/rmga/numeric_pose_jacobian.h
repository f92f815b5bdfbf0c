#pragma once
// Forward-difference Jacobian of a residual vector with respect to a left perturbation
// of a pose (translation mm first, rotation rad second; geometry/se3.h perturbLeft),
// steps 1e-3 mm and 1e-6 rad: the rim fit's and the pull-in's Levenberg-Marquardt.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/se3.h"

namespace vdock {

// residuals(T, &r) returns false when r cannot be evaluated at T; r0 = residuals at T.
// False (J undefined) when a perturbed pose cannot be evaluated.
template <class Residuals>
bool numericPoseJacobian(const Residuals& residuals, const Eigen::Isometry3d& T,
                         const Eigen::VectorXd& r0, Eigen::MatrixXd* J) {
  J->resize(r0.size(), 6);
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    const double h = k < 3 ? 1e-3 : 1e-6;
    d[k] = h;
    Eigen::VectorXd rp;
    if (!residuals(perturbLeft(T, d), &rp)) return false;
    J->col(k) = (rp - r0) / h;
  }
  return true;
}

}  // namespace vdock
