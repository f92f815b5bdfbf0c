#pragma once
// A docking run's settings, read from a JSON scenario file.
//
// Every field but vehicle.start and marker has a default (the seed's values where the
// seed gives one); unknown keys are errors, so a typo never silently falls back to a
// default. Example (all fields; units in the names, angles in degrees at this edge):
//
// {
//   "seed": 1,
//   "timing":  {"physics_rate_hz": 400, "frame_rate_hz": 30, "timeout_s": 60,
//               "control_latency_s": 0.0333},
//   "vehicle": {"start": {"position_mm": [0, 0, 1000], "yaw_deg": 0},
//               "water_density_kg_m3": 1000, "thruster_supply_v": 16,
//               "thruster_deadband_v": 0.1, "thrust_noise_fraction": 0.0,
//               "yaw_moment_arm_m": 0.2, "pool_limits": true,
//               "half_extent_mm": [230, 230, 127]},
//   "camera":  {"R_vehicle_left": [0,0,1, 1,0,0, 0,1,0], "t_vehicle_left_mm": [250, 0, 0]},
//   "marker":  {"position_mm": [1450, 15, 980], "facing_yaw_deg": 0},
//   "water":   {"current_mps": [0.1, 0, 0], "turbidity_ftu": 40, "illuminance_lux": 1280},
//   "estimator": {"generations_per_frame": 9},
//   "controller": {"yaw_measure": "eps3",
//                  "gains": {"x_v_per_mm": -0.008, "yaw_v": -6, "z_v_per_mm": -0.01,
//                            "y_v_per_mm": -0.01},
//                  "derivative_gains": {"x_v_s_per_mm": 0, "yaw_v_s": 0, "z_v_s_per_mm": 0,
//                                       "y_v_s_per_mm": 0},
//                  "integral_gains": {"x_v_per_mm_s": 0, "z_v_per_mm_s": 0,
//                                     "y_v_per_mm_s": 0},
//                  "integral_limit_v": 0.5, "integral_band_mm": 100,
//                  "rate_filter_time_s": 0.1,
//                  "R_marker_dock": [0,1,0, 0,0,1, 1,0,0]},
//   "docking": {"detect_fitness": 0.4, "servo_x_mm": 600, "servo_y_mm": 15,
//               "servo_z_mm": -20, "servo_yaw_deg": 0, "align_tolerance_y_mm": 40,
//               "align_tolerance_z_mm": 40, "align_tolerance_yaw_deg": 7, "align_periods": 5,
//               "approach_start_x_mm": 550, "approach_end_x_mm": 350,
//               "approach_speed_mm_s": 20, "servo_ramp_mm_s": 0, "docked_tolerance_x_mm": 30,
//               "docked_periods": 5, "missed_periods_to_lose": 5, "lost_hold_s": 2,
//               "search_yaw_offset_v": 0, "align_tolerance_x_mm": 40, "gate_position_mm": 0,
//               "gate_speed_mm_s": 600, "gate_yaw_deg": 0, "gate_yaw_rate_deg_s": 57.3,
//               "estimate_filter_time_s": 0, "yaw_filter_time_s": 0, "coast_on_prediction": true,
//               "depth_hold_v_per_mm": 0, "search_surge_offset_v": 0, "search_creep_s": 20,
//               "search_heading_hold_v_per_rad": 0, "search_creep_ramp_after_s": 3,
//               "search_creep_ramp_v_per_s": 0, "search_creep_max_v": 0.4,
//               "search_brake_fitness": 0, "search_brake_hold_s": 1,
//               "search_sweep_after_creep": false,
//               "tolerance": {"x_mm": 50, "y_mm": 50, "z_mm": 50, "yaw_deg": 10}}
// }
// (search_creep_ramp_* and search_brake_*: the creep's ramp and brake, off at 0,
// docking_state_machine.h; search_creep_max_v must exceed search_surge_offset_v when the
// ramp is on.)
// docking.tolerance is the docking station's mechanical tolerance (dock_tolerance.h): the
// box about the seat (x = approach_end_x_mm, y = servo_y_mm, z = servo_z_mm, yaw =
// servo_yaw_deg) inside which the station takes the vehicle in. x_mm, y_mm, z_mm: > 0, per
// axis; yaw_deg: > 0 and below 180. It judges the runs' outcome from the vehicle's TRUE final
// pose (docking_loop.h); the state machine never reads it. Defaults: 50, 50, 50 mm and
// 10 deg (docs/docking.md, the section "docking judged from outside").
//
// Optional (unset unless present): "docking": {..., "search_heading_deg": 0}, the heading
// (heading sensor frame, within +-180) the search holds and sweeps around instead of the
// heading it started with: the dock's surveyed facing (docking_state_machine.h).
//
// Optional (off unless present; the shipped pool scenarios have them, see docs/docking.md):
//
//   "vehicle": {..., "depth_sensor": {"noise_mm": 3, "bias_mm": 0, "resolution_mm": 2},
//               "heading_sensor": {"noise_deg": 0.2, "drift_deg_per_sqrt_s": 0.05,
//                                  "rate_noise_deg_s": 0.5}}     // vehicle/navigation_sensors.h
//   "tracker": {"enabled": true, "reference_range_mm": 600, "sigma_x_mm": 10,
//               "sigma_y_mm": 5, "sigma_z_mm": 5, "sigma_yaw_deg": 6, "accel_mm_s2": 1000,
//               "yaw_accel_deg_s2": 171.9, "heading_yaw_accel_deg_s2": 1, "gate_chi2": 18.5,
//               "confirm_updates": 3, "reinit_after_rejects": 4, "max_tilt_deg": 0,
//               "tilted_position_only": false, "tilted_sigma_scale": 2,
//               "position_gate_chi2": 16.3}
//                                                      // control/relative_pose_tracker.h
//
// Optional fields for the rendered-image perception (src/experiment); the vehicle and the
// controller ignore them:
//
//   "camera":  {..., "calibration": "builtin", "noise": true}   // or a stereo.yaml path
//   "marker":  {..., "model": "seed",                           // or a marker.json path
//               "led_current_ma": {"red": 7, "green": 11, "blue": 2},   // 0..16 mA
//               "led_schedule": [{"below_lux": 500,                     // optional
//                                 "led_current_ma": {"red": 6, "green": 5, "blue": 16}}]}
//   "water":   {..., "illuminance_schedule": [{"from_s": 0, "lux": 1280},
//                                              {"from_s": 12, "lux": 80}]}
//   "pool":    {"size_mm": [4000, 2500, 1500], "surface_origin_mm": [-1000, 0]}
//   "estimator": {..., "population": 60, "predict_motion": true, "blob_consistency": true,
//                 "axis_contrast_search": true}
//
// Relative file paths are taken relative to the scenario file's folder (readDockingScenario).
// The illuminance schedule is stepwise: from each entry's from_s (strictly increasing) its
// lux holds until the next; before the first entry illuminance_lux holds.
// The LED schedule (beyond the seeds) is the dock's choice of currents by the ambient
// light it measures (a dock has its own light sensor; the vehicle knows nothing of it):
// the first entry (below_lux strictly increasing) whose below_lux exceeds the current
// illuminance gives the currents, else led_current_ma does. Bright LEDs outshine a daylit
// veil; at night the same currents bloom over dark water and the halos merge.
// The ROV world (x forward along the pool, y right, z down, origin on the water surface)
// sits in the pool with its origin at surface_origin_mm (pool plan x, y; the pool frame's
// origin is the floor centre, see sim/scene.h); renderers map it with rovWorldInPool().
//
// Matrices are 9 numbers, row-major. The marker stands upright: R_world_marker =
// Rz(facing_yaw) * R_marker_dock^T, so a vehicle at yaw = facing_yaw looking at it with the
// configured camera sees it square. Turbidity, illuminance and generations per frame are
// carried for the renderer and the estimator; the vehicle and controller do not use them.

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

// LED currents the dock sets below an ambient illuminance (see led_schedule above).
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
