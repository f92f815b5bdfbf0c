#pragma once
// What every marker pose estimator returns for one stereo frame.

#include <limits>
#include <optional>
#include <string>

#include <Eigen/Geometry>

namespace vdock {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PoseEstimate {
  bool detected = false;  // the pose explains both images (the estimator's own test)
  std::string reason;     // why not detected ("" when detected)
  // 1-sigma uncertainty of a detected pose: position (mm, norm of the translation's
  // standard deviations) and rotation (deg, about the worst-determined axis); NaN
  // when the estimator gives none.
  double position_sigma_mm = std::numeric_limits<double>::quiet_NaN();
  double rotation_sigma_deg = std::numeric_limits<double>::quiet_NaN();
  double fitness = 0.0;  // F = F_hue + F_Bd - F_hue * F_Bd, in [0, 1]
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
