#include "vehicle/navigation_sensors.h"

#include <algorithm>
#include <cmath>

namespace vdock {

NavigationSensors::NavigationSensors(const NavigationSensorsConfig& config, uint64_t seed)
    : config_(config), rng_(seed) {}

NavigationReading NavigationSensors::read(const VehicleState& truth) {
  NavigationReading r;
  if (config_.depth.enabled) {
    const DepthSensorConfig& c = config_.depth;
    double d = truth.p_world_m.z() * 1000.0 + c.bias_mm + c.noise_mm * normal_(rng_);
    if (c.resolution_mm > 0) d = c.resolution_mm * std::round(d / c.resolution_mm);
    r.has_depth = true;
    r.depth_mm = d;
  }
  if (config_.heading.enabled) {
    const HeadingSensorConfig& c = config_.heading;
    const double dt = started_ ? std::max(0.0, truth.time_s - last_time_s_) : 0.0;
    drift_rad_ += c.drift_rad_per_sqrt_s * std::sqrt(dt) * normal_(rng_);
    r.has_heading = true;
    r.heading = std::remainder(truth.yaw + drift_rad_ + c.noise_rad * normal_(rng_), 2 * M_PI);
    r.yaw_rate_radps = truth.yaw_rate_radps + c.rate_noise_radps * normal_(rng_);
  }
  started_ = true;
  last_time_s_ = truth.time_s;
  return r;
}

}  // namespace vdock
