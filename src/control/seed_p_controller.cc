#include "control/seed_p_controller.h"

#include <algorithm>
#include <cmath>

namespace vdock {

ThrusterVoltages seedPControl(const RelativePose& measured, const ServoSetpoint& desired,
                              const SeedPControllerConfig& config, const RelativePoseRate* rate) {
  const SeedPGains& k = config.gains;
  const double yaw_error = config.yaw_measure == YawMeasure::kEps3
                               ? std::sin(desired.yaw / 2) - measured.eps3
                               : std::remainder(desired.yaw - measured.yaw, 2 * M_PI);
  RelativePoseRate r;
  if (rate) r = *rate;
  const DerivativeGains& kd = config.derivative_gains;
  const double yaw_rate = config.yaw_measure == YawMeasure::kEps3 ? r.eps3 : r.yaw;
  auto clamp = [&](double v) { return std::clamp(v, config.min_v, config.max_v); };
  ThrusterVoltages v;
  const auto limit = [&](int channel) {
    v[channel] = std::clamp(v[channel], config.neutral_v - config.command_limit_v[channel],
                            config.neutral_v + config.command_limit_v[channel]);
  };
  v[kSurgeChannel] =
      clamp(k.x_v_per_mm * (desired.x - measured.x) - kd.x_v_s_per_mm * r.x + config.neutral_v);
  v[kYawChannel] = clamp(k.yaw_v * yaw_error - kd.yaw_v_s * yaw_rate + config.neutral_v);
  v[kHeaveChannel] =
      clamp(k.z_v_per_mm * (desired.z - measured.z) - kd.z_v_s_per_mm * r.z + config.neutral_v);
  v[kSwayChannel] =
      clamp(k.y_v_per_mm * (desired.y - measured.y) - kd.y_v_s_per_mm * r.y + config.neutral_v);
  for (int channel = 0; channel < 4; ++channel) limit(channel);
  return v;
}

}  // namespace vdock
