#pragma once
// Seeded RGB-D connector scenes over seed 003's platform range, and how far an
// estimated connector pose is from the truth.

#include <cstdint>
#include <vector>

#include "sim/rgbd_renderer.h"

namespace vdock {

struct ConnectorTrialRange {
  double standoff_mm = 400.0;     // nominal distance along the camera axis
  double translation_mm = 100.0;  // each of x, y, z uniform in +-translation_mm
  double tilt_deg = 5.0;          // rotation about each axis uniform in +-tilt_deg
  bool random_slot_yaw = true;    // a uniform yaw of the slots on top of the tilt
  double light_min = 0.3, light_max = 1.6;
};

struct ConnectorTrial {
  ConnectorScene scene;
  Lighting lighting;
  uint64_t noise_seed = 0;
};

// `count` scenes drawn from `seed`; the same arguments give the same scenes.
std::vector<ConnectorTrial> seedRangeConnectorTrials(int count, uint64_t seed,
                                                     const ConnectorTrialRange& range = {},
                                                     const ConnectorModel& model = seedConnector());

// Attitude error (rad) up to the slots' symmetry: the smallest angle between the
// estimate and any of the truth's equivalent poses.
double connectorAttitudeError(const Eigen::Isometry3d& T_estimate, const Eigen::Isometry3d& T_truth,
                              const ConnectorModel& model);

}  // namespace vdock
