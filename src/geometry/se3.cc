#include "geometry/se3.h"

#include <algorithm>
#include <cmath>

namespace vdock {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Isometry3d makePose(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

Eigen::Isometry3d perturbLeft(const Eigen::Isometry3d& T, const Vector6d& delta) {
  const Eigen::Vector3d phi = delta.tail<3>();
  const double angle = phi.norm();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (angle > 1e-15) R = Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R * T.linear();
  out.translation() = R * T.translation() + delta.head<3>();
  return out;
}

double rotationAngleBetween(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  const Eigen::Matrix3d dR = Ra.transpose() * Rb;
  // Via the quaternion: acos of the trace is ill-conditioned near 0 and pi.
  const Eigen::Quaterniond q(dR);
  const double s = q.vec().norm();
  return 2.0 * std::atan2(s, std::abs(q.w()));
}

double rotationAngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return rotationAngleBetween(Eigen::Matrix3d(a.linear()), Eigen::Matrix3d(b.linear()));
}

Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {yaw, pitch, roll};
}

Eigen::Matrix3d rotationFromYawPitchRoll(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool isValidPose(const Eigen::Isometry3d& T, double tol) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), tol)) return false;
  return std::abs(R.determinant() - 1.0) < tol * 10;
}

}  // namespace vdock
