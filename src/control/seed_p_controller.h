#pragma once
// The seed's per-axis proportional controller (seed 000 §2.4, eq. 1-4, [Seed000]):
// v_i = kp_i (desired_i - measured_i) + 2.5 V for depth x (surge), eps3 (yaw), z (heave) and
// y (sway), each clamped to [min_v, max_v] and to command_limit_v off neutral. Input: the
// relative pose of relative_pose.h (mm; eps3 or yaw in rad) and the set-point; output: the
// voltages in the vehicle's channel order (surge, yaw, heave, sway; rov_dynamics.h). Beyond
// the seed, off by default: a derivative term on the caller's estimate rate. The gains are
// negative (a voltage above neutral pushes along the vehicle's + axis; the marker's x
// shrinks as the vehicle closes in); why, and the yaw measures: docs/docking.md,
// "seed_p_controller.h".

#include <array>

#include "control/relative_pose.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

enum class YawMeasure { kEps3, kYawAngle };

// Default gains are ours (the seed tuned its gains by experiment and does not give them),
// chosen on the default BlueROV2 model with the test-only truth perception: at the T200
// curve's 20.8 N/V, kp1 = -0.008 V/mm gives 167 N/m (surge natural frequency 2.9 rad/s) and a
// steady offset of about 30 mm against a 0.1 m/s head current; kp3 = kp4 = -0.01 V/mm leave
// a 10 mm dead zone from the 0.1 V thruster deadband; kp2 = -6 V per unit eps3 (about 3 V/rad)
// leaves a 1.9 deg yaw dead zone. See docking_loop_test.cc for the closed-loop checks.
struct SeedPGains {
  double x_v_per_mm = -0.008;  // kp1
  double yaw_v = -6.0;         // kp2, V per unit eps3 (or per rad with kYawAngle)
  double z_v_per_mm = -0.01;   // kp3
  double y_v_per_mm = -0.01;   // kp4
};

// Derivative gains: V per (mm/s), V per (unit eps3 / s) or V per (rad/s).
struct DerivativeGains {
  double x_v_s_per_mm = 0;
  double yaw_v_s = 0;
  double z_v_s_per_mm = 0;
  double y_v_s_per_mm = 0;
};

// Integral gains (ours, all zero = off; V per (mm s), same sign as kp). The seed's P control
// leaves a steady offset against a constant disturbance: a 0.1 m/s cross current holds the
// vehicle off the servo y, beyond the 40 mm align tolerance (docs/docking.md). The
// integral is kept by DockingStateMachine (docking_state_machine.h), not by seedPControl.
struct IntegralGains {
  double x_v_per_mm_s = 0;
  double z_v_per_mm_s = 0;
  double y_v_per_mm_s = 0;
};

struct SeedPControllerConfig {
  SeedPGains gains;
  DerivativeGains derivative_gains;  // all zero: the seed's pure P control
  IntegralGains integral_gains;      // all zero: no integral term
  double integral_limit_v = 0.5;     // |integral| per channel (anti-windup)
  double integral_band_mm = 100;     // integrate an axis only while |error| <= this
  double rate_filter_time_s = 0.1;   // time constant of the estimate-rate filter
  YawMeasure yaw_measure = YawMeasure::kEps3;
  double neutral_v = 2.5;
  double min_v = 0.0;
  double max_v = 5.0;
  // Ours: the largest command offset from neutral per channel (surge, yaw, heave, sway;
  // V), a limit on thrust beyond the 0..5 V range. 2.5 V everywhere = the seed's range.
  std::array<double, 4> command_limit_v = {2.5, 2.5, 2.5, 2.5};
};

// Desired relative pose (mm, rad).
struct ServoSetpoint {
  double x = 600;
  double y = 15;
  double z = -20;
  double yaw = 0;
};

// Rate of change of the relative pose estimate (mm/s, rad/s and eps3 per s).
struct RelativePoseRate {
  double x = 0, y = 0, z = 0, yaw = 0, eps3 = 0;
};

// `rate` may be null (no derivative term, as with zero derivative gains).
ThrusterVoltages seedPControl(const RelativePose& measured, const ServoSetpoint& desired,
                              const SeedPControllerConfig& config,
                              const RelativePoseRate* rate = nullptr);

}  // namespace vdock
