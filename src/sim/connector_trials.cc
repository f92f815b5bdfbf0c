#include "sim/connector_trials.h"

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/se3.h"

namespace vdock {

std::vector<ConnectorTrial> seedRangeConnectorTrials(int count, uint64_t seed,
                                                     const ConnectorTrialRange& range,
                                                     const ConnectorModel& model) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> light(range.light_min, range.light_max);
  std::vector<ConnectorTrial> trials;
  for (int i = 0; i < count; ++i) {
    ConnectorTrial t;
    t.scene.connector = model;
    const double yaw = range.random_slot_yaw ? 180.0 * unit(rng) : 0.0;
    const Eigen::Matrix3d tilt = rotationFromYawPitchRoll(range.tilt_deg * kDeg * unit(rng),
                                                          range.tilt_deg * kDeg * unit(rng),
                                                          range.tilt_deg * kDeg * unit(rng));
    t.scene.T_camera_connector.linear() =
        tilt * Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.scene.T_camera_connector.translation() =
        Eigen::Vector3d(range.translation_mm * unit(rng), range.translation_mm * unit(rng),
                        range.standoff_mm + range.translation_mm * unit(rng));
    t.scene.texture_seed = rng();
    t.lighting.level = light(rng);
    t.lighting.light_camera_mm += Eigen::Vector3d(20 * unit(rng), 20 * unit(rng), 0);
    t.noise_seed = rng();
    trials.push_back(t);
  }
  return trials;
}

double connectorAttitudeError(const Eigen::Isometry3d& T_estimate, const Eigen::Isometry3d& T_truth,
                              const ConnectorModel& model) {
  const double sym = model.slotSymmetryDeg() * std::numbers::pi / 180.0;
  const int n = std::max(1, static_cast<int>(std::lround(2 * std::numbers::pi / sym)));
  double best = 1e9;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d R =
        T_truth.linear() * Eigen::AngleAxisd(k * sym, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    best = std::min(best, rotationAngleBetween(T_estimate.linear(), R));
  }
  return best;
}

}  // namespace vdock
