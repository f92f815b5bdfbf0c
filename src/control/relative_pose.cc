#include "control/relative_pose.h"

#include <algorithm>
#include <cmath>

#include "geometry/se3.h"

namespace vdock {

Eigen::Matrix3d RelativePoseAxes::forwardCameraRotation() {
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return R;
}

RelativePose relativePoseFromMarker(const Eigen::Isometry3d& T_left_marker,
                                    const RelativePoseAxes& axes) {
  RelativePose pose;
  const Eigen::Vector3d p = axes.R_vehicle_left * T_left_marker.translation();
  pose.x = p.x();
  pose.y = p.y();
  pose.z = p.z();
  const Eigen::Matrix3d R_vehicle_dock =
      axes.R_vehicle_left * T_left_marker.linear() * axes.R_marker_dock;
  Eigen::Quaterniond q(R_vehicle_dock);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  pose.eps3 = q.z();
  pose.yaw = yawPitchRoll(R_vehicle_dock)[0];
  pose.tilt = std::acos(std::clamp(R_vehicle_dock(2, 2), -1.0, 1.0));
  return pose;
}

}  // namespace vdock
