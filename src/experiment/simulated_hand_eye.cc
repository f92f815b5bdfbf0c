#include "experiment/simulated_hand_eye.h"

#include <numbers>
#include <random>
#include <vector>

#include "estimate/hand_eye_motions.h"
#include "estimate/hand_eye_park_martin.h"
#include "geometry/se3.h"

namespace vdock::experiment {

SimulatedHandEye simulateHandEyeCalibration(const ArmModel& arm_true, const JointVector& q_centre,
                                            uint64_t seed, const SimulatedHandEyeOptions& options) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Isometry3d& X = arm_true.T_flange_camera;
  Eigen::Isometry3d T_camera_target0 = Eigen::Isometry3d::Identity();
  T_camera_target0.translation().z() = options.target_distance_mm;
  const Eigen::Isometry3d T_base_target =
      forwardKinematics(arm_true.dh, q_centre) * X * T_camera_target0;

  std::vector<Eigen::Isometry3d> T_base_flange, T_camera_target;
  for (int i = 0; i < options.stations; ++i) {
    JointVector q = q_centre;
    for (int j = 0; j < 6; ++j)
      q[j] += (j < 3 ? options.joint_spread_rad : options.wrist_spread_rad) * u(rng);
    const Eigen::Isometry3d T_bf = forwardKinematics(arm_true.dh, q);
    Vector6d arm_noise = Vector6d::Zero(), cam_noise;
    for (int k = 0; k < 3; ++k) arm_noise[k] = options.arm_sigma_mm * g(rng);
    for (int k = 0; k < 6; ++k)
      cam_noise[k] = (k < 3 ? options.target_sigma_mm : options.target_sigma_deg * kDeg) * g(rng);
    T_base_flange.push_back(perturbLeft(T_bf, arm_noise));
    T_camera_target.push_back(perturbLeft((T_bf * X).inverse() * T_base_target, cam_noise));
  }
  SimulatedHandEye result;
  std::vector<HandEyeMotion> motions;
  result.motions_used = handEyeMotionPairs(T_base_flange, T_camera_target, &motions);
  result.ok = handEyeParkMartin(motions, &result.T_flange_camera) == 1;
  if (result.ok) {
    result.position_error_mm = (result.T_flange_camera.translation() - X.translation()).norm();
    result.rotation_error_deg = rotationAngleBetween(result.T_flange_camera, X) / kDeg;
  }
  return result;
}

}  // namespace vdock::experiment
