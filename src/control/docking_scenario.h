#pragma once
// A docking run's settings (DockingScenario), read from a JSON scenario file: timing,
// vehicle start and physics, camera mount, marker pose, water, estimator, controller gains,
// docking thresholds and the station's tolerance. Units are in the field names (mm, s,
// lux, FTU, mA; angles in degrees in the file, radians here); frames: the ROV world (x
// forward, y right, z down, origin on the water surface) and the seed's relative axes
// (relative_pose.h). Every field but vehicle.start and marker has a default. Failure:
// InputError naming the file and the field for a missing, unknown or bad value. The
// fields, their defaults and an example: docs/file_formats.md, "Docking scenario".

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "control/dock_tolerance.h"
#include "control/docking_state_machine.h"
#include "control/relative_pose.h"
#include "control/seed_p_controller.h"
#include "vehicle/navigation_sensors.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

// LED currents the dock sets below an ambient illuminance (marker.led_schedule: the first
// step whose below_lux exceeds the illuminance applies, else led_current_ma).
struct LedCurrentStep {
  double below_lux = 0;
  std::vector<std::pair<std::string, double>> led_current_ma;
};

// What the rendering perception needs beyond the vehicle and the controller.
struct DockingRenderSettings {
  std::string calibration = "builtin";  // stereo.yaml path, or "builtin" (sim::builtinStereoRig)
  std::string marker_model = "seed";    // marker.json path, or "seed" (seedMarker)
  // LED current per marker colour name, mA (the simulator's default: seed 002's best).
  std::vector<std::pair<std::string, double>> led_current_ma = {
      {"red", 7.0}, {"green", 11.0}, {"blue", 2.0}};
  std::vector<LedCurrentStep> led_schedule;  // empty: led_current_ma at every illuminance
  // The currents at ambient illuminance lux (the schedule, else led_current_ma).
  const std::vector<std::pair<std::string, double>>& ledCurrentsAt(double lux) const;
  bool camera_noise = true;
  Eigen::Vector3d pool_size_mm = Eigen::Vector3d(4000, 2500, 1500);  // length, width, depth
  Eigen::Vector2d surface_origin_mm = Eigen::Vector2d(-1000, 0);     // ROV origin, pool plan
  int population = 60;                                               // RM-GA population
  bool predict_motion = true;    // RM-GA constant-velocity prediction (rmga_estimator.h)
  bool blob_consistency = true;  // RM-GA blob-triangulation cross-check (rmga_estimator.h)
  // RM-GA search for a sphere too faint for its hue by its contrast (rmga_estimator.h).
  bool axis_contrast_search = true;
};

struct IlluminanceStep {
  double from_s = 0;
  double lux = 0;
};

struct DockingScenario {
  std::string source;  // the file (or name) it was read from, for error messages
  uint64_t seed = 1;
  double physics_rate_hz = 400;
  double frame_rate_hz = 30;
  int generations_per_frame = 9;  // for the RM-GA perception, unused here
  double turbidity_ftu = 0;
  double illuminance_lux = 1280;
  std::vector<IlluminanceStep> illuminance_schedule;  // empty: illuminance_lux throughout
  DockingRenderSettings render;

  double timeout_s = 60;                // copied into thresholds.timeout_s
  double control_latency_s = 1.0 / 30;  // image to thrust: one frame of RM-GA work

  VehicleState start;
  double water_density_kg_m3 = 1000;
  double thruster_supply_v = 16;
  double thruster_deadband_v = 0.1;
  double thrust_noise_fraction = 0;
  double yaw_moment_arm_m = 0.2;
  Eigen::Vector3d current_world_mps = Eigen::Vector3d::Zero();
  // Pool floor, surface and walls as limits on the vehicle origin (rov_dynamics.h), the pool
  // (pool.size_mm, pool.surface_origin_mm) shrunk by the vehicle's half extent. The default
  // extent is horizontally about the BlueROV2's half length (457 mm / 2, Blue Robotics'
  // published size; estimate, used on both horizontal axes since the vehicle turns) and
  // half its height (254 mm / 2).
  bool pool_limits = true;
  Eigen::Vector3d vehicle_half_extent_mm = Eigen::Vector3d(230, 230, 127);
  NavigationSensorsConfig
      navigation;  // vehicle.depth_sensor, vehicle.heading_sensor; off unless given

  Eigen::Isometry3d T_vehicle_left = Eigen::Isometry3d::Identity();  // mm
  double marker_facing_yaw = 0;                                      // rad
  Eigen::Vector3d p_world_marker = Eigen::Vector3d::Zero();          // mm

  SeedPControllerConfig controller;
  Eigen::Matrix3d R_marker_dock = RelativePoseAxes::forwardCameraRotation().transpose();
  DockingThresholds thresholds;
  // The station's mechanical tolerance about dockSeat(thresholds), for judging runs from the
  // true pose (docking.tolerance); not part of the thresholds: control never sees it.
  DockTolerance dock_tolerance;

  // The BlueROV2 Heavy with this scenario's water, thrusters, current and noise seed.
  RovConfig rovConfig() const;
  // R_vehicle_left from T_vehicle_left, R_marker_dock as configured.
  RelativePoseAxes axes() const;
  // The marker's pose in the world (mm), from its position and facing yaw.
  Eigen::Isometry3d T_world_marker() const;
  // Ambient illuminance at time t (the schedule, else illuminance_lux).
  double illuminanceAt(double time_s) const;
  // T_pool_world: maps ROV world points (z down, origin on the surface at
  // render.surface_origin_mm) into the pool frame (z up, origin at the floor centre):
  // x_pool = x + ox, y_pool = -y + oy, z_pool = depth - z (a 180 degree turn about x).
  Eigen::Isometry3d rovWorldInPool() const;
};

// Parses a scenario object; `source` names it in errors (a file path). Throws InputError
// naming the field ("docking.approach_end_x_mm") for missing, unknown or bad values.
// Relative calibration / marker paths are resolved against base_dir when it is not empty.
DockingScenario parseDockingScenario(const nlohmann::json& root, const std::string& source,
                                     const std::filesystem::path& base_dir = {});

DockingScenario readDockingScenario(const std::filesystem::path& path);

// The scenario as JSON in the file format (for result folders); parses back to the same.
nlohmann::json dockingScenarioToJson(const DockingScenario& scenario);

}  // namespace vdock
