#pragma once
// Where the docking loop gets its marker observations from.

#include "control/marker_observation.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

// One observation per control period. The loop passes the vehicle's true state ONLY so
// that a simulator-backed perception can render the camera images from it; an
// implementation must derive the observation from those images (or its own sensing),
// and control sees nothing but the returned MarkerObservation.
class Perception {
 public:
  virtual ~Perception() = default;
  virtual MarkerObservation observe(double time_s,
                                    const VehicleState& truth_for_rendering_only) = 0;
};

}  // namespace vdock
