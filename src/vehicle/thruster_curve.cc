#include "vehicle/thruster_curve.h"

#include <algorithm>
#include <cmath>

namespace vdock {

double ThrusterCurve::thrustN(double command_v) const {
  const double d = std::clamp(command_v, min_v, max_v) - neutral_v;
  const double magnitude = std::abs(d);
  if (magnitude <= deadband_v) return 0.0;
  const double span = d > 0 ? max_v - neutral_v : neutral_v - min_v;
  const double s = std::min(1.0, (magnitude - deadband_v) / (span - deadband_v));
  const double shaped = std::pow(s, exponent);
  return d > 0 ? max_forward_thrust_n * shaped : -max_reverse_thrust_n * shaped;
}

bool ThrusterCurve::isValid() const {
  const bool finite = std::isfinite(min_v) && std::isfinite(max_v) && std::isfinite(neutral_v) &&
                      std::isfinite(deadband_v) && std::isfinite(max_forward_thrust_n) &&
                      std::isfinite(max_reverse_thrust_n) && std::isfinite(exponent);
  if (!finite) return false;
  if (!(min_v < neutral_v && neutral_v < max_v)) return false;
  const double half = std::min(max_v - neutral_v, neutral_v - min_v);
  return deadband_v >= 0 && deadband_v < half && max_forward_thrust_n >= 0 &&
         max_reverse_thrust_n >= 0 && exponent > 0;
}

ThrusterCurve t200Curve(double supply_v) {
  ThrusterCurve curve;
  const double scale = std::pow(supply_v / 16.0, 1.2);
  curve.max_forward_thrust_n *= scale;
  curve.max_reverse_thrust_n *= scale;
  return curve;
}

}  // namespace vdock
