#include "control/quintic_time_scaling.h"

#include <algorithm>

namespace vdock {

double QuinticTimeScaling::s(double t_s) const {
  const double u = std::clamp(t_s / duration_s, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

double QuinticTimeScaling::ds(double t_s) const {
  const double u = std::clamp(t_s / duration_s, 0.0, 1.0);
  return 30.0 * u * u * (1.0 - u) * (1.0 - u) / duration_s;
}

double QuinticTimeScaling::dds(double t_s) const {
  const double u = std::clamp(t_s / duration_s, 0.0, 1.0);
  return 60.0 * u * (1.0 - 3.0 * u + 2.0 * u * u) / (duration_s * duration_s);
}

double QuinticTimeScaling::durationFor(double path_rate, double max_speed) {
  return kPeakRate * path_rate / max_speed;
}

}  // namespace vdock
