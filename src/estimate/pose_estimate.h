#pragma once
// What every marker pose estimator returns for one stereo frame.

#include <optional>

#include <Eigen/Geometry>

namespace vdock {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseEstimate {
  bool detected = false;  // fitness >= the configured threshold
  double fitness = 0.0;   // F = F_hue + F_Bd - F_hue * F_Bd, in [0, 1]
  double fitness_hue = 0.0;
  double fitness_brightness = 0.0;
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  int generations = 0;   // GA generations run on this frame (0 for baselines)
  int evaluations = 0;   // fitness evaluations on this frame
  bool refined = false;  // the local refinement moved the pose
  double fitness_before_refine = 0.0;
  double time_ms = 0.0;  // wall time of the whole frame, label maps included
  // Covariance of (translation mm, rotation rad) from the refinement's Gauss-Newton
  // normal equations, when the refinement ran.
  std::optional<Matrix6d> covariance;
};

}  // namespace vdock
