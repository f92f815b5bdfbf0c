#pragma once
// The seed's relative pose (seed 000, §2.4: depth x, horizontal y, vertical z, and the
// rotation about the vertical axis) from the estimator's T_left_marker.
//
// Conventions, all explicit and configurable in RelativePoseAxes:
//   - T_left_marker is in the OpenCV left camera frame (x right, y down, z forward).
//   - R_vehicle_left rotates camera axes into vehicle axes (x forward, y right, z down).
//     The relative position is the marker origin seen from the left camera, expressed in
//     vehicle axes: p = R_vehicle_left * t_left_marker. So x is depth (forward), y is
//     horizontal (+ = marker to the right), z is vertical (+ = marker below).
//     The default is a forward-looking camera: x_vehicle = z_cam, y_vehicle = x_cam,
//     z_vehicle = y_cam.
//   - R_marker_dock gives the marker's docking axes in marker coordinates: the axes the
//     vehicle's own axes should line up with when docked. The default (marker frame x
//     right, y down, z into the box): dock x = marker z, dock y = marker x, dock z = marker y,
//     so a camera looking square at the marker sees R_vehicle_dock = identity.
//   - The relative attitude is R_vehicle_dock = R_vehicle_left * R_left_marker * R_marker_dock.
//     yaw is its rotation about vehicle z (Z-Y-X Euler, rad; + = the dock's forward axis is
//     turned to the vehicle's right) and eps3 is the z component of its unit quaternion
//     (scalar part >= 0), eps3 = sin(yaw / 2) for a pure yaw. The seed controls eps3.

#include <Eigen/Geometry>

namespace vdock {

struct RelativePoseAxes {
  Eigen::Matrix3d R_vehicle_left = forwardCameraRotation();
  Eigen::Matrix3d R_marker_dock = forwardCameraRotation().transpose();

  // Camera looking along vehicle x with image x along vehicle y.
  static Eigen::Matrix3d forwardCameraRotation();
};

struct RelativePose {
  double x = 0;     // mm, depth
  double y = 0;     // mm, horizontal
  double z = 0;     // mm, vertical
  double yaw = 0;   // rad
  double eps3 = 0;  // quaternion z component of R_vehicle_dock
  double tilt = 0;  // rad, angle between the dock's z axis and the vehicle's (roll and pitch)
};

RelativePose relativePoseFromMarker(const Eigen::Isometry3d& T_left_marker,
                                    const RelativePoseAxes& axes = RelativePoseAxes{});

}  // namespace vdock
