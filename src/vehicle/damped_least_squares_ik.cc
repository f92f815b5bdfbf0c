#include "vehicle/damped_least_squares_ik.h"

#include <Eigen/Cholesky>

namespace vdock {

Eigen::Matrix<double, 6, 1> flangePoseError(const DhTable& dh, const Eigen::Isometry3d& target,
                                            const JointVector& q) {
  const Eigen::Isometry3d T = forwardKinematics(dh, q);
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(target.linear() * T.linear().transpose()));
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - T.translation();
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

int refineInverseKinematics(const DhTable& dh, const Eigen::Isometry3d& T_base_flange,
                            JointVector* q, const DampedLeastSquaresOptions& options) {
  const double L = options.length_scale_mm;
  const double lambda2 = options.damping * options.damping;
  for (int it = 0; it <= options.max_iterations; ++it) {
    Eigen::Matrix<double, 6, 1> e = flangePoseError(dh, T_base_flange, *q);
    if (e.head<3>().norm() <= options.position_tolerance_mm &&
        e.tail<3>().norm() <= options.rotation_tolerance)
      return it;
    if (it == options.max_iterations) break;
    Matrix6d J = geometricJacobian(dh, *q);
    J.topRows<3>() /= L;
    e.head<3>() /= L;
    const Matrix6d A = J * J.transpose() + lambda2 * Matrix6d::Identity();
    *q += J.transpose() * A.ldlt().solve(e);
  }
  return -1;
}

}  // namespace vdock
