#include "control/seed_p_controller.h"

#include <algorithm>
#include <cmath>

namespace vdock {

ThrusterVoltages seedPControl(const RelativePose& measured, const ServoSetpoint& desired,
                              const SeedPControllerConfig& config) {
  const SeedPGains& k = config.gains;
  const double yaw_error = config.yaw_measure == YawMeasure::kEps3
                               ? std::sin(desired.yaw / 2) - measured.eps3
                               : std::remainder(desired.yaw - measured.yaw, 2 * M_PI);
  auto clamp = [&](double v) { return std::clamp(v, config.min_v, config.max_v); };
  ThrusterVoltages v;
  v[kSurgeChannel] = clamp(k.x_v_per_mm * (desired.x - measured.x) + config.neutral_v);
  v[kYawChannel] = clamp(k.yaw_v * yaw_error + config.neutral_v);
  v[kHeaveChannel] = clamp(k.z_v_per_mm * (desired.z - measured.z) + config.neutral_v);
  v[kSwayChannel] = clamp(k.y_v_per_mm * (desired.y - measured.y) + config.neutral_v);
  return v;
}

}  // namespace vdock
