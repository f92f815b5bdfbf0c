#include "vehicle/manual_control_mapping.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace vdock {
namespace {

double normalisedAboutNeutral(double v, const VoltageRange& r) {
  const double u = v >= r.neutral_v ? (v - r.neutral_v) / (r.max_v - r.neutral_v)
                                    : (v - r.neutral_v) / (r.neutral_v - r.min_v);
  return std::clamp(std::isfinite(u) ? u : 0.0, -1.0, 1.0);
}

double voltageAboutNeutral(double u, const VoltageRange& r) {
  u = std::clamp(u, -1.0, 1.0);
  return u >= 0 ? r.neutral_v + u * (r.max_v - r.neutral_v)
                : r.neutral_v + u * (r.neutral_v - r.min_v);
}

int16_t manualAxis(double value) { return static_cast<int16_t>(std::lround(value)); }

}  // namespace

std::string VoltageRange::validate() const {
  if (!(std::isfinite(min_v) && std::isfinite(neutral_v) && std::isfinite(max_v)))
    return "neutral_v: the voltages must be finite";
  if (!(min_v < neutral_v && neutral_v < max_v))
    return "neutral_v: expected min_v < neutral_v < max_v";
  return "";
}

ManualControlAxes manualControlFromVoltages(const ThrusterVoltages& v, const VoltageRange& r) {
  ManualControlAxes a;
  a.x = manualAxis(1000 * normalisedAboutNeutral(v[kSurgeChannel], r));
  a.y = manualAxis(1000 * normalisedAboutNeutral(v[kSwayChannel], r));
  a.r = manualAxis(1000 * normalisedAboutNeutral(v[kYawChannel], r));
  a.z = manualAxis(500 - 500 * normalisedAboutNeutral(v[kHeaveChannel], r));
  return a;
}

ThrusterVoltages voltagesFromManualControl(const ManualControlAxes& a, const VoltageRange& r) {
  ThrusterVoltages v;
  v[kSurgeChannel] = voltageAboutNeutral(a.x / 1000.0, r);
  v[kSwayChannel] = voltageAboutNeutral(a.y / 1000.0, r);
  v[kYawChannel] = voltageAboutNeutral(a.r / 1000.0, r);
  v[kHeaveChannel] = voltageAboutNeutral((500 - a.z) / 500.0, r);
  return v;
}

}  // namespace vdock
