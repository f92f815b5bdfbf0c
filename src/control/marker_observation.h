#pragma once
// What the docking controller is given each control period: the marker pose as the
// estimator saw it, never ground truth.

#include <Eigen/Geometry>

namespace vdock {

struct MarkerObservation {
  bool detected = false;  // the estimator's own verdict (e.g. RM-GA fitness above its threshold)
  double fitness = 0.0;   // the estimator's score of T_left_marker (RM-GA: 0..~1.3)
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();  // OpenCV left camera, mm
  double time_s = 0.0;  // time of the image the estimate came from
};

}  // namespace vdock
