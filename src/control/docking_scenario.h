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
//               "yaw_moment_arm_m": 0.2},
//   "camera":  {"R_vehicle_left": [0,0,1, 1,0,0, 0,1,0], "t_vehicle_left_mm": [250, 0, 0]},
//   "marker":  {"position_mm": [1450, 15, 980], "facing_yaw_deg": 0},
//   "water":   {"current_mps": [0.1, 0, 0], "turbidity_ftu": 40, "illuminance_lux": 1280},
//   "estimator": {"generations_per_frame": 9},
//   "controller": {"yaw_measure": "eps3",
//                  "gains": {"x_v_per_mm": -0.008, "yaw_v": -6, "z_v_per_mm": -0.01,
//                            "y_v_per_mm": -0.01},
//                  "derivative_gains": {"x_v_s_per_mm": 0, "yaw_v_s": 0, "z_v_s_per_mm": 0,
//                                       "y_v_s_per_mm": 0},
//                  "rate_filter_time_s": 0.1,
//                  "R_marker_dock": [0,1,0, 0,0,1, 1,0,0]},
//   "docking": {"detect_fitness": 0.4, "servo_x_mm": 600, "servo_y_mm": 15,
//               "servo_z_mm": -20, "servo_yaw_deg": 0, "align_tolerance_y_mm": 40,
//               "align_tolerance_z_mm": 40, "align_tolerance_yaw_deg": 7, "align_periods": 5,
//               "approach_start_x_mm": 550, "approach_end_x_mm": 350,
//               "approach_speed_mm_s": 20, "docked_tolerance_x_mm": 30, "docked_periods": 5,
//               "missed_periods_to_lose": 5, "lost_hold_s": 2, "search_yaw_offset_v": 0}
// }
//
// Matrices are 9 numbers, row-major. The marker stands upright: R_world_marker =
// Rz(facing_yaw) * R_marker_dock^T, so a vehicle at yaw = facing_yaw looking at it with the
// configured camera sees it square. Turbidity, illuminance and generations per frame are
// carried for the renderer and the estimator; the vehicle and controller do not use them.

#include <cstdint>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "control/docking_state_machine.h"
#include "control/relative_pose.h"
#include "control/seed_p_controller.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

struct DockingScenario {
  uint64_t seed = 1;
  double physics_rate_hz = 400;
  double frame_rate_hz = 30;
  int generations_per_frame = 9;  // for the RM-GA perception, unused here
  double turbidity_ftu = 0;
  double illuminance_lux = 1280;

  double timeout_s = 60;                // copied into thresholds.timeout_s
  double control_latency_s = 1.0 / 30;  // image to thrust: one frame of RM-GA work

  VehicleState start;
  double water_density_kg_m3 = 1000;
  double thruster_supply_v = 16;
  double thruster_deadband_v = 0.1;
  double thrust_noise_fraction = 0;
  double yaw_moment_arm_m = 0.2;
  Eigen::Vector3d current_world_mps = Eigen::Vector3d::Zero();

  Eigen::Isometry3d T_vehicle_left = Eigen::Isometry3d::Identity();  // mm
  double marker_facing_yaw = 0;                                      // rad
  Eigen::Vector3d p_world_marker = Eigen::Vector3d::Zero();          // mm

  SeedPControllerConfig controller;
  Eigen::Matrix3d R_marker_dock = RelativePoseAxes::forwardCameraRotation().transpose();
  DockingThresholds thresholds;

  // The BlueROV2 Heavy with this scenario's water, thrusters, current and noise seed.
  RovConfig rovConfig() const;
  // R_vehicle_left from T_vehicle_left, R_marker_dock as configured.
  RelativePoseAxes axes() const;
  // The marker's pose in the world (mm), from its position and facing yaw.
  Eigen::Isometry3d T_world_marker() const;
};

// Parses a scenario object; `source` names it in errors (a file path). Throws InputError
// naming the field ("docking.approach_end_x_mm") for missing, unknown or bad values.
DockingScenario parseDockingScenario(const nlohmann::json& root, const std::string& source);

DockingScenario readDockingScenario(const std::filesystem::path& path);

// The scenario as JSON in the file format (for result folders); parses back to the same.
nlohmann::json dockingScenarioToJson(const DockingScenario& scenario);

}  // namespace vdock
