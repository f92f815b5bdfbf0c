#pragma once
// The controller's channel voltages as ArduSub's MANUAL_CONTROL axes, and back
// (ArduSub: ArduSub/joystick.cpp, transform_manual_control_to_rc_override).
//
// Each channel's voltage v is first normalised about neutral to u in [-1, 1]:
//   u = (v - neutral_v) / (max_v - neutral_v)  for v >= neutral_v
//   u = (v - neutral_v) / (neutral_v - min_v)  below it            (clamped to [-1, 1])
// then, in ArduSub's scaling (x, y, r in -1000..1000; z in 0..1000 with 500 neutral):
//   x = 1000 u_surge   forward +      (vehicle x)
//   y = 1000 u_sway    right +        (vehicle y)
//   r = 1000 u_yaw     turn right +   (about vehicle z, down: the heading increases)
//   z = 500 - 500 u_heave             ArduSub's z is throttle, up +; vdock's heave channel
//                                     pushes along vehicle z, down +
// rounded to the nearest integer. The autopilot then applies its pilot gain (JS_GAIN) to
// x, y, r and its throttle scaling to z, so full scale here is the pilot's full stick,
// not a thrust. In ALT_HOLD, z = 500 holds the depth.
// The inverse (voltagesFromManualControl) is what vdock's ArduSub stand-in applies.

#include <cstdint>
#include <string>

#include "vehicle/rov_dynamics.h"

namespace vdock {

struct ManualControlAxes {
  int16_t x = 0, y = 0, z = 500, r = 0;
};

struct VoltageRange {
  double neutral_v = 2.5;
  double min_v = 0.0;
  double max_v = 5.0;
  // "" when min_v < neutral_v < max_v, all finite; else "field: what".
  std::string validate() const;
};

ManualControlAxes manualControlFromVoltages(const ThrusterVoltages& voltages_v,
                                            const VoltageRange& range = {});
ThrusterVoltages voltagesFromManualControl(const ManualControlAxes& axes,
                                           const VoltageRange& range = {});

}  // namespace vdock
