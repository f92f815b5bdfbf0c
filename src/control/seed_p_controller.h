#pragma once
// The seed's per-axis proportional controller (seed 000, §2.4, eq. 1-4):
//
//   v1 = kp1 (x_d - x) + 2.5        depth direction (surge channel)
//   v2 = kp2 (eps3_d - eps3) + 2.5  rotation about the vertical axis (yaw channel)
//   v3 = kp3 (z_d - z) + 2.5        vertical direction (heave channel)
//   v4 = kp4 (y_d - y) + 2.5        horizontal direction (sway channel)
//
// each clamped to [min_v, max_v]. Voltages come out in the vehicle's channel order
// (vehicle/rov_dynamics.h: surge, yaw, heave, sway). x, y, z, eps3 are the relative pose
// of relative_pose.h.
//
// Signs: the seed gives no signs. In vdock a voltage above neutral pushes the vehicle
// along its + axis, and (x, y, z) is the marker seen from the vehicle, which shrinks as the
// vehicle moves toward it. So every axis needs a negative gain to close the loop (too far:
// x > x_d, x_d - x < 0, forward thrust needs v1 > 2.5). The same holds for yaw: a dock turned
// to the right (eps3 > 0) needs a right turn (v2 > 2.5). The defaults are negative.
//
// With YawMeasure::kEps3 (the seed's choice) the yaw error is sin(yaw_d / 2) - eps3 and
// kp2 is in volts per unit eps3; with kYawAngle it is yaw_d - yaw in radians.

#include "control/relative_pose.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

enum class YawMeasure { kEps3, kYawAngle };

struct SeedPGains {
  double x_v_per_mm = -0.004;  // kp1
  double yaw_v = -3.0;         // kp2, V per unit eps3 (or per rad with kYawAngle)
  double z_v_per_mm = -0.01;   // kp3
  double y_v_per_mm = -0.01;   // kp4
};

struct SeedPControllerConfig {
  SeedPGains gains;
  YawMeasure yaw_measure = YawMeasure::kEps3;
  double neutral_v = 2.5;
  double min_v = 0.0;
  double max_v = 5.0;
};

// Desired relative pose (mm, rad).
struct ServoSetpoint {
  double x = 600;
  double y = 15;
  double z = -20;
  double yaw = 0;
};

ThrusterVoltages seedPControl(const RelativePose& measured, const ServoSetpoint& desired,
                              const SeedPControllerConfig& config);

}  // namespace vdock
