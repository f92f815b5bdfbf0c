#pragma once
// Relative motions for eye-in-hand calibration, AX = XB, from stations where the arm
// reports T_base_flange_i and the camera sees a fixed target as T_camera_target_i.
//
// With X = T_flange_camera and the target fixed in the base frame,
//   T_base_flange_i X T_camera_target_i = T_base_flange_j X T_camera_target_j,
// so for each pair (i, j):
//   A = T_base_flange_j^-1 T_base_flange_i   (flange motion)
//   B = T_camera_target_j T_camera_target_i^-1   (camera motion)
// satisfy A X = X B.
//
// Pairs whose rotation is small carry almost no information on X's rotation and spoil
// the least-squares methods (the fault of OpenCV 4.6's calibrateHandEye, which uses
// consecutive stations only); the rotation angle is invariant under conjugation, so
// |angle(A) - angle(B)| also flags inconsistent pairs.

#include <vector>

#include <Eigen/Geometry>

namespace vdock {

struct HandEyeMotion {
  Eigen::Isometry3d A;  // flange motion
  Eigen::Isometry3d B;  // camera motion
};

struct HandEyeMotionOptions {
  double min_rotation = 0.17;         // rad (about 10 deg): drop smaller motions
  double max_angle_mismatch = 0.035;  // rad (about 2 deg): |angle(A) - angle(B)|
};

// All pairs i < j that pass the filters; returns their number.
int handEyeMotionPairs(const std::vector<Eigen::Isometry3d>& T_base_flange,
                       const std::vector<Eigen::Isometry3d>& T_camera_target,
                       std::vector<HandEyeMotion>* motions,
                       const HandEyeMotionOptions& options = {});

// The translation of X given its rotation, by least squares over the motions:
//   (R_A - I) t_X = R_X t_B - t_A.
Eigen::Vector3d handEyeTranslation(const std::vector<HandEyeMotion>& motions,
                                   const Eigen::Matrix3d& R_X);

// RMS over the motions of the rotation (rad) and translation (mm) of (A X)^-1 (X B).
void handEyeResidual(const std::vector<HandEyeMotion>& motions, const Eigen::Isometry3d& X,
                     double* rotation_rms, double* translation_rms_mm);

}  // namespace vdock
