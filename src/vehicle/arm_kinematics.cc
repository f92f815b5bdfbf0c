#include "vehicle/arm_kinematics.h"

#include <cmath>

namespace vdock {

Eigen::Isometry3d dhLinkTransform(const DhLink& link, double q) {
  const double theta = q + link.theta_offset;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0.0, sa, ca;
  T.translation() << link.a_mm * ct, link.a_mm * st, link.d_mm;
  return T;
}

Eigen::Isometry3d forwardKinematics(const DhTable& dh, const JointVector& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) T = T * dhLinkTransform(dh[i], q[i]);
  return T;
}

std::array<Eigen::Isometry3d, 7> linkFrames(const DhTable& dh, const JointVector& q) {
  std::array<Eigen::Isometry3d, 7> frames;
  frames[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) frames[i + 1] = frames[i] * dhLinkTransform(dh[i], q[i]);
  return frames;
}

Matrix6d geometricJacobian(const DhTable& dh, const JointVector& q) {
  const auto frames = linkFrames(dh, q);
  const Eigen::Vector3d p_flange = frames[6].translation();
  Matrix6d J;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d z = frames[i].linear().col(2);
    J.block<3, 1>(0, i) = z.cross(p_flange - frames[i].translation());
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

}  // namespace vdock
