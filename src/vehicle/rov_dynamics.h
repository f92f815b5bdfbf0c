#pragma once
// 4-DOF ROV dynamics (surge, sway, heave, yaw; roll and pitch held at zero) driven by four
// thruster voltages in the seed's channel order (surge, yaw, heave, sway; seed 000 eq. 1-4),
// integrated with fixed-step RK4; the model of [Fossen2011] with damping on the velocity
// relative to a constant water current. Frames: world x, y horizontal, z down; vehicle x
// forward, y right, z down. Internally SI (m, m/s, rad/s, N); T_world_vehicle() in mm.
// Options: pool limits (the origin clamped into a box, outward velocity zeroed) and thrust
// noise (seeded). Constants: rov_parameters.h; voltage to thrust: thruster_curve.h.
// Allocation, current and limits in full: docs/docking.md, "vehicle/rov_dynamics.h".

#include <array>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vehicle/rov_parameters.h"
#include "vehicle/thruster_curve.h"

namespace vdock {

using ThrusterVoltages = std::array<double, 4>;

enum ThrusterChannel : int {
  kSurgeChannel = 0,
  kYawChannel = 1,
  kHeaveChannel = 2,
  kSwayChannel = 3
};

// All four channels at neutral (2.5 V).
inline ThrusterVoltages neutralVoltages(double neutral_v = 2.5) {
  return {neutral_v, neutral_v, neutral_v, neutral_v};
}

struct VehicleState {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();     // vehicle origin in world, m
  double yaw = 0.0;                                        // rad, about world z (down)
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // (u, v, w) over ground, body
  double yaw_rate_radps = 0.0;                             // r
  double time_s = 0.0;

  // Pose of the vehicle in the world, translation in mm.
  Eigen::Isometry3d T_world_vehicle() const;
};

// Vehicle state from a world pose in mm and yaw (rad), at rest.
VehicleState vehicleStateAt(const Eigen::Vector3d& p_world_mm, double yaw, double time_s = 0.0);

struct WorldLimits {
  bool enabled = false;
  Eigen::Vector3d min_m = Eigen::Vector3d::Constant(-1e9);  // vehicle origin, world, m
  Eigen::Vector3d max_m = Eigen::Vector3d::Constant(1e9);
};

struct RovConfig {
  RovParameters body = bluerov2Heavy();
  ThrusterCurve thruster = t200Curve();
  Eigen::Matrix4d allocation = defaultAllocation();
  Eigen::Vector3d current_world_mps = Eigen::Vector3d::Zero();
  double thrust_noise_fraction = 0.0;
  uint64_t seed = 1;
  WorldLimits limits;  // off by default

  // One thruster per axis in the seed's channel order, yaw couple arm 0.2 m.
  static Eigen::Matrix4d defaultAllocation();
};

class RovDynamics {
 public:
  explicit RovDynamics(const RovConfig& config, const VehicleState& initial = VehicleState{});

  // Advances by dt_s with the voltages held constant over the step (one RK4 step;
  // thruster noise drawn once per call).
  void step(const ThrusterVoltages& voltages_v, double dt_s);

  const VehicleState& state() const { return state_; }
  // Physics steps so far that ended in contact with the limits.
  int64_t contactSteps() const { return contact_steps_; }
  void setState(const VehicleState& state) { state_ = state; }
  const RovConfig& config() const { return config_; }

  // Noise-free generalized force (tau_u, tau_v, tau_w N, tau_r N m) for the voltages.
  Eigen::Vector4d generalizedForce(const ThrusterVoltages& voltages_v) const;

 private:
  using Vector8d = Eigen::Matrix<double, 8, 1>;
  Vector8d derivative(const Vector8d& x, const Eigen::Vector4d& tau) const;

  RovConfig config_;
  Eigen::Vector4d total_mass_;
  VehicleState state_;
  int64_t contact_steps_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace vdock
