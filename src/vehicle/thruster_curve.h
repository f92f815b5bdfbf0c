#pragma once
// Command voltage to thrust of one thruster channel, as the seed's ROV drives its
// thrusters (seed 000, §2.4): 0-5 V, 2.5 V neutral, more than 2.5 V pushes forward.
//
//   d = clamp(v, min_v, max_v) - neutral_v
//   |d| <= deadband_v                   -> T = 0
//   s = (|d| - deadband_v) / (span - deadband_v),   span = max_v - neutral_v
//   T = +max_forward_thrust_n * s^exponent   (d > 0)
//   T = -max_reverse_thrust_n * s^exponent   (d < 0)
//
// Voltages outside [min_v, max_v] saturate at the ends. The defaults are a Blue Robotics
// T200 at a 16 V supply: about 50 N forward (estimate, shared/reference.md); reverse
// thrust 0.8 times forward (estimate: the T200 pushes less in reverse); a deadband of
// 0.1 V = 4 % of the half range (estimate, in line with the ESC's +-25 us of +-400 us
// around 1500 us); a linear curve beyond the deadband (estimate; exponent is there to
// fit a measured curve). scaledToSupply() scales thrust with supply voltage.

namespace vdock {

struct ThrusterCurve {
  double min_v = 0.0;
  double max_v = 5.0;
  double neutral_v = 2.5;
  double deadband_v = 0.1;             // estimate
  double max_forward_thrust_n = 50.0;  // estimate: T200 at 16 V
  double max_reverse_thrust_n = 40.0;  // estimate: 0.8 x forward
  double exponent = 1.0;               // estimate: linear beyond the deadband

  // Thrust in newtons for a command voltage (any value; saturated at the ends).
  double thrustN(double command_v) const;

  // True when the fields describe a usable curve (ordered voltages, deadband inside the
  // half range, non-negative thrusts, exponent > 0).
  bool isValid() const;
};

// The T200 curve at a supply voltage other than 16 V: thrust scales as
// (supply_v / 16)^1.2, the ratio of Blue Robotics' published 12 V and 16 V maxima
// (about 3.7 and 5.25 kgf; estimate, read from their chart, not measured here).
ThrusterCurve t200Curve(double supply_v = 16.0);

}  // namespace vdock
