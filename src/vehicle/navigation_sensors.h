#pragma once
// The vehicle's own navigation sensors, simulated: a pressure (depth) sensor and the
// heading of an attitude and heading reference system (gyro-integrated yaw) with its
// yaw rate. The BlueROV2 carries both (Blue Robotics Bar30: 0.2 mbar = 2 mm of water
// resolution; the flight controller's IMU). The docking loop reads them from the vehicle's
// true state, as it renders the cameras from it; what reaches control is the reading:
//   depth   = true depth + bias + white noise, quantised to the resolution;
//   heading = true yaw + drift + white noise, the drift a random walk (a gyro's bias
//             integrated; indoors a magnetometer does not help);
//   yaw rate = true rate + white noise.
// Each sensor is off unless enabled; every draw comes from one seeded stream.

#include <cstdint>
#include <random>

#include "vehicle/rov_dynamics.h"

namespace vdock {

struct DepthSensorConfig {
  bool enabled = false;
  double noise_mm = 3.0;       // standard deviation of the white noise
  double bias_mm = 0.0;        // fixed offset (e.g. an atmospheric-pressure error)
  double resolution_mm = 2.0;  // quantisation step (0 = none)
};

struct HeadingSensorConfig {
  bool enabled = false;
  double noise_rad = 0.2 * M_PI / 180;              // white noise on the heading
  double drift_rad_per_sqrt_s = 0.05 * M_PI / 180;  // random-walk drift
  double rate_noise_radps = 0.5 * M_PI / 180;       // white noise on the yaw rate
};

struct NavigationSensorsConfig {
  DepthSensorConfig depth;
  HeadingSensorConfig heading;
};

// One reading per control period; the has_ flags say which sensors the vehicle has.
struct NavigationReading {
  bool has_depth = false;
  double depth_mm = 0;  // + down, world z of the vehicle origin
  bool has_heading = false;
  double heading = 0;         // rad, about world z (down), same sense as VehicleState::yaw
  double yaw_rate_radps = 0;  // rad/s
};

class NavigationSensors {
 public:
  NavigationSensors(const NavigationSensorsConfig& config, uint64_t seed);
  bool any() const { return config_.depth.enabled || config_.heading.enabled; }
  NavigationReading read(const VehicleState& truth);

 private:
  NavigationSensorsConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool started_ = false;
  double last_time_s_ = 0;
  double drift_rad_ = 0;
};

}  // namespace vdock
