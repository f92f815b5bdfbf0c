#pragma once
// TEST HARNESS ONLY. A Perception that cheats: it projects the TRUE relative pose of the
// marker (from the simulator's vehicle state and the scenario's marker pose) and adds
// seeded noise and dropouts. It exists so that the docking loop can be tested before a
// rendering + RM-GA perception exists. Include it from tests and benchmarks only; never
// from a library or the app (nothing outside *_test.cc / *_benchmark.cc may include it).

#include <cmath>
#include <random>

#include "control/docking_loop.h"
#include "control/perception.h"

namespace vdock::testing {

struct TruthProjectionNoise {
  double position_sigma_mm = 3.0;     // per camera axis
  double rotation_sigma = 0.01;       // rad, per axis of a small rotation vector
  double dropout_probability = 0.05;  // per period
  double fitness = 0.9;               // reported when seen
  double fitness_sigma = 0.05;
  double half_field_of_view = 0.6;  // rad; outside it the marker is not seen
  double max_range_mm = 3000;
};

class TruthProjectionPerceptionForTests : public Perception {
 public:
  TruthProjectionPerceptionForTests(const DockingScenario& scenario,
                                    const TruthProjectionNoise& noise, uint64_t seed)
      : scenario_(scenario), noise_(noise), rng_(seed) {}

  MarkerObservation observe(double time_s, const VehicleState& truth) override {
    MarkerObservation o;
    o.time_s = time_s;
    const Eigen::Isometry3d T = trueLeftMarkerPose(scenario_, truth);
    const Eigen::Vector3d p = T.translation();
    const bool in_view = p.z() > 0 && p.norm() < noise_.max_range_mm &&
                         std::atan2(std::hypot(p.x(), p.y()), p.z()) < noise_.half_field_of_view;
    const bool dropped = uniform_(rng_) < noise_.dropout_probability;
    if (!in_view || dropped) {
      o.fitness = 0.05;
      return o;
    }
    const Eigen::Vector3d dp(normal_(rng_), normal_(rng_), normal_(rng_));
    const Eigen::Vector3d dr(normal_(rng_), normal_(rng_), normal_(rng_));
    o.T_left_marker = T;
    o.T_left_marker.translation() += noise_.position_sigma_mm * dp;
    const Eigen::Vector3d rv = noise_.rotation_sigma * dr;
    if (rv.norm() > 0)
      o.T_left_marker.linear() =
          Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix() * T.linear();
    o.fitness = noise_.fitness + noise_.fitness_sigma * normal_(rng_);
    o.detected = o.fitness >= 0.4;
    return o;
  }

 private:
  DockingScenario scenario_;
  TruthProjectionNoise noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace vdock::testing
