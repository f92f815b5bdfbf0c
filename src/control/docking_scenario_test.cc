#include "control/docking_scenario.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"

namespace vdock {
namespace {

nlohmann::json minimal() {
  return nlohmann::json::parse(R"({
    "vehicle": {"start": {"position_mm": [0, 0, 1000]}},
    "marker": {"position_mm": [1200, 0, 1000]}
  })");
}

// The field named by the InputError that parsing `j` throws ("" if none is thrown).
std::string rejectedField(const nlohmann::json& j) {
  try {
    parseDockingScenario(j, "test.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "test.json");
    return e.field();
  }
  return "";
}

TEST(DockingScenario, MinimalScenarioTakesTheSeedDefaults) {
  const DockingScenario s = parseDockingScenario(minimal(), "test.json");
  EXPECT_EQ(s.physics_rate_hz, 400);
  EXPECT_EQ(s.frame_rate_hz, 30);
  EXPECT_EQ(s.thresholds.detect_fitness, 0.4);
  EXPECT_EQ(s.thresholds.servo_setpoint.x, 600);
  EXPECT_EQ(s.thresholds.servo_setpoint.y, 15);
  EXPECT_EQ(s.thresholds.servo_setpoint.z, -20);
  EXPECT_NEAR(s.thresholds.align_tolerance_yaw, 7 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.thresholds.align_periods, 5);
  EXPECT_EQ(s.thresholds.approach_start_x_mm, 550);
  EXPECT_EQ(s.thresholds.approach_end_x_mm, 350);
  EXPECT_EQ(s.thresholds.timeout_s, 60);
  EXPECT_EQ(s.controller.yaw_measure, YawMeasure::kEps3);
  EXPECT_NEAR(s.start.p_world_m.z(), 1.0, 1e-12);
}

TEST(DockingScenario, ReadsEveryField) {
  nlohmann::json j = minimal();
  j["seed"] = 42;
  j["timing"] = {{"physics_rate_hz", 1000},
                 {"frame_rate_hz", 15},
                 {"timeout_s", 25},
                 {"control_latency_s", 0.05}};
  j["vehicle"]["start"]["yaw_deg"] = 10;
  j["vehicle"]["thruster_supply_v"] = 12;
  j["vehicle"]["thrust_noise_fraction"] = 0.05;
  j["vehicle"]["water_density_kg_m3"] = 1025;
  j["vehicle"]["yaw_moment_arm_m"] = 0.25;
  j["water"] = {{"current_mps", {0.1, 0, 0}}, {"turbidity_ftu", 40}, {"illuminance_lux", 80}};
  j["estimator"] = {{"generations_per_frame", 12}};
  j["controller"] = {{"yaw_measure", "yaw"},
                     {"gains", {{"x_v_per_mm", -0.003}}},
                     {"derivative_gains", {{"yaw_v_s", -2}}},
                     {"rate_filter_time_s", 0.2}};
  j["docking"] = {
      {"approach_speed_mm_s", 15}, {"lost_hold_s", 1.5}, {"align_tolerance_yaw_deg", 5}};
  const DockingScenario s = parseDockingScenario(j, "test.json");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.physics_rate_hz, 1000);
  EXPECT_EQ(s.frame_rate_hz, 15);
  EXPECT_EQ(s.thresholds.timeout_s, 25);
  EXPECT_EQ(s.control_latency_s, 0.05);
  EXPECT_NEAR(s.start.yaw, 10 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.generations_per_frame, 12);
  EXPECT_EQ(s.turbidity_ftu, 40);
  EXPECT_EQ(s.illuminance_lux, 80);
  EXPECT_EQ(s.controller.yaw_measure, YawMeasure::kYawAngle);
  EXPECT_EQ(s.controller.gains.x_v_per_mm, -0.003);
  EXPECT_EQ(s.controller.gains.y_v_per_mm, SeedPGains{}.y_v_per_mm);
  EXPECT_EQ(s.controller.derivative_gains.yaw_v_s, -2);
  EXPECT_EQ(s.controller.derivative_gains.x_v_s_per_mm, 0);
  EXPECT_EQ(s.controller.rate_filter_time_s, 0.2);
  EXPECT_EQ(s.thresholds.approach_speed_mm_s, 15);
  EXPECT_EQ(s.thresholds.lost_hold_s, 1.5);
  EXPECT_NEAR(s.thresholds.align_tolerance_yaw, 5 * M_PI / 180, 1e-12);
  const RovConfig rov = s.rovConfig();
  EXPECT_EQ(rov.current_world_mps, Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(rov.thrust_noise_fraction, 0.05);
  EXPECT_EQ(rov.seed, 42u);
  EXPECT_NEAR(rov.thruster.max_forward_thrust_n, t200Curve(12).max_forward_thrust_n, 1e-12);
  EXPECT_EQ(rov.allocation(3, kYawChannel), 0.25);
  EXPECT_EQ(rov.body.water_density_kg_m3, 1025);
}

TEST(DockingScenario, RoundTripsThroughJson) {
  nlohmann::json j = minimal();
  j["water"] = {{"current_mps", {0.1, -0.05, 0}}, {"turbidity_ftu", 12.5}};
  j["marker"]["facing_yaw_deg"] = 30;
  const DockingScenario a = parseDockingScenario(j, "a");
  const nlohmann::json written = dockingScenarioToJson(a);
  const DockingScenario b = parseDockingScenario(written, "b");
  EXPECT_EQ(dockingScenarioToJson(b), written);
  EXPECT_TRUE(a.T_world_marker().isApprox(b.T_world_marker(), 1e-12));
}

TEST(DockingScenario, ReadsTheTrackerAndNavigationSensorsAndRoundTrips) {
  nlohmann::json j = minimal();
  j["tracker"] = {{"sigma_yaw_deg", 6},      {"max_tilt_deg", 20},
                  {"confirm_updates", 4},    {"tilted_position_only", true},
                  {"tilted_sigma_scale", 3}, {"position_gate_chi2", 12}};
  j["vehicle"]["depth_sensor"] = {{"noise_mm", 2}};
  j["vehicle"]["heading_sensor"] = {{"drift_deg_per_sqrt_s", 0.1}};
  j["docking"] = {{"depth_hold_v_per_mm", 0.01}, {"coast_on_prediction", false}};
  j["estimator"] = {{"blob_consistency", false}};
  const DockingScenario a = parseDockingScenario(j, "a");
  EXPECT_FALSE(a.render.blob_consistency);
  EXPECT_TRUE(a.thresholds.tracker.enabled);
  EXPECT_NEAR(a.thresholds.tracker.sigma_yaw, 6 * M_PI / 180, 1e-12);
  EXPECT_NEAR(a.thresholds.tracker.max_tilt, 20 * M_PI / 180, 1e-12);
  EXPECT_EQ(a.thresholds.tracker.confirm_updates, 4);
  EXPECT_TRUE(a.thresholds.tracker.tilted_position_only);
  EXPECT_EQ(a.thresholds.tracker.tilted_sigma_scale, 3);
  EXPECT_EQ(a.thresholds.tracker.position_gate_chi2, 12);
  // The camera's lever arm comes from the camera mounting, not from the tracker section.
  EXPECT_EQ(a.thresholds.tracker.camera_x_mm, 250);
  EXPECT_TRUE(a.navigation.depth.enabled);
  EXPECT_EQ(a.navigation.depth.noise_mm, 2);
  EXPECT_TRUE(a.navigation.heading.enabled);
  EXPECT_NEAR(a.navigation.heading.drift_rad_per_sqrt_s, 0.1 * M_PI / 180, 1e-12);
  EXPECT_EQ(a.thresholds.depth_hold_v_per_mm, 0.01);
  EXPECT_FALSE(a.thresholds.coast_on_prediction);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  // Off unless given.
  const DockingScenario plain = parseDockingScenario(minimal(), "c");
  EXPECT_FALSE(plain.thresholds.tracker.enabled);
  EXPECT_FALSE(plain.navigation.depth.enabled);
  EXPECT_FALSE(plain.navigation.heading.enabled);
  EXPECT_TRUE(plain.render.blob_consistency);
}

TEST(DockingScenario, RejectsBadTrackerAndSensorFields) {
  nlohmann::json j = minimal();
  j["tracker"] = {{"gate", 3}};
  EXPECT_EQ(rejectedField(j), "tracker.gate");
  j = minimal();
  j["tracker"] = {{"sigma_x_mm", -1}};
  EXPECT_EQ(rejectedField(j), "tracker.sigma_x_mm");
  j = minimal();
  j["tracker"] = {{"max_tilt_deg", 200}};
  EXPECT_EQ(rejectedField(j), "tracker.max_tilt_deg");
  j = minimal();
  j["tracker"] = {{"tilted_position_only", 1}};
  EXPECT_EQ(rejectedField(j), "tracker.tilted_position_only");
  j = minimal();
  j["tracker"] = {{"tilted_sigma_scale", 0}};
  EXPECT_EQ(rejectedField(j), "tracker.tilted_sigma_scale");
  j = minimal();
  j["tracker"] = {{"position_gate_chi2", -1}};
  EXPECT_EQ(rejectedField(j), "tracker.position_gate_chi2");
  j = minimal();
  j["vehicle"]["depth_sensor"] = {{"noise_mm", -2}};
  EXPECT_EQ(rejectedField(j), "vehicle.depth_sensor.noise_mm");
  j = minimal();
  j["vehicle"]["heading_sensor"] = {{"bias", 1}};
  EXPECT_EQ(rejectedField(j), "vehicle.heading_sensor.bias");
  j = minimal();
  j["docking"] = {{"depth_hold_v_per_mm", 5}};
  EXPECT_EQ(rejectedField(j), "docking.depth_hold_v_per_mm");
}

TEST(DockingScenario, SearchHeadingIsOptionalCheckedAndRoundTrips) {
  nlohmann::json j = minimal();
  EXPECT_FALSE(parseDockingScenario(j, "a").thresholds.has_search_heading);
  EXPECT_FALSE(dockingScenarioToJson(parseDockingScenario(j, "a"))["docking"].contains(
      "search_heading_deg"));
  j["docking"] = {{"search_heading_deg", -12.5}};
  const DockingScenario a = parseDockingScenario(j, "a");
  EXPECT_TRUE(a.thresholds.has_search_heading);
  EXPECT_NEAR(a.thresholds.search_heading, -12.5 * M_PI / 180, 1e-12);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_NEAR(written["docking"]["search_heading_deg"].get<double>(), -12.5, 1e-9);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  j["docking"] = {{"search_heading_deg", 190}};
  EXPECT_EQ(rejectedField(j), "docking.search_heading_deg");
  j["docking"] = {{"search_heading_deg", "north"}};
  EXPECT_EQ(rejectedField(j), "docking.search_heading_deg");
}

TEST(DockingScenario, DockToleranceDefaultsReadsRoundTripsAndRejectsBadValuesNamingTheField) {
  nlohmann::json j = minimal();
  const DockingScenario plain = parseDockingScenario(j, "test.json");
  EXPECT_EQ(plain.dock_tolerance.x_mm, 50);
  EXPECT_EQ(plain.dock_tolerance.y_mm, 50);
  EXPECT_EQ(plain.dock_tolerance.z_mm, 50);
  EXPECT_NEAR(plain.dock_tolerance.yaw, 10 * M_PI / 180, 1e-12);
  j["docking"] = {{"tolerance", {{"x_mm", 30}, {"y_mm", 25}, {"z_mm", 20}, {"yaw_deg", 5}}}};
  const DockingScenario a = parseDockingScenario(j, "test.json");
  EXPECT_EQ(a.dock_tolerance.x_mm, 30);
  EXPECT_EQ(a.dock_tolerance.y_mm, 25);
  EXPECT_EQ(a.dock_tolerance.z_mm, 20);
  EXPECT_NEAR(a.dock_tolerance.yaw, 5 * M_PI / 180, 1e-12);
  // The state machine's thresholds do not carry it.
  EXPECT_EQ(a.thresholds.align_tolerance_y_mm, plain.thresholds.align_tolerance_y_mm);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_NEAR(written["docking"]["tolerance"]["yaw_deg"].get<double>(), 5, 1e-9);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  j["docking"] = {{"tolerance", {{"y_mm", 40}}}};  // a partial object keeps the other defaults
  EXPECT_EQ(parseDockingScenario(j, "test.json").dock_tolerance.x_mm, 50);
  EXPECT_EQ(parseDockingScenario(j, "test.json").dock_tolerance.y_mm, 40);

  const std::vector<std::pair<nlohmann::json, std::string>> bad = {
      {{{"x_mm", 0}}, "docking.tolerance.x_mm"},
      {{{"y_mm", -5}}, "docking.tolerance.y_mm"},
      {{{"z_mm", "wide"}}, "docking.tolerance.z_mm"},
      {{{"yaw_deg", 180}}, "docking.tolerance.yaw_deg"},
      {{{"yaw_deg", 0}}, "docking.tolerance.yaw_deg"},
      {{{"roll_deg", 5}}, "docking.tolerance.roll_deg"},
      {nlohmann::json::array({50, 50, 50}), "docking.tolerance"}};
  for (const auto& [value, field] : bad) {
    nlohmann::json b = minimal();
    b["docking"] = {{"tolerance", value}};
    EXPECT_EQ(rejectedField(b), field) << value.dump();
  }
  // One clear message naming the file and the field.
  nlohmann::json b = minimal();
  b["docking"] = {{"tolerance", {{"x_mm", -1}}}};
  try {
    parseDockingScenario(b, "pool.json");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "pool.json: field 'docking.tolerance.x_mm': expected a positive number");
  }
}

TEST(DockingScenario, ReadsTheCreepRampAndBrakeAndRejectsBadValues) {
  nlohmann::json j = minimal();
  const DockingScenario plain = parseDockingScenario(j, "a");
  EXPECT_EQ(plain.thresholds.search_creep_ramp_v_per_s, 0);  // off unless given
  EXPECT_EQ(plain.thresholds.search_brake_fitness, 0);
  j["docking"] = {{"search_surge_offset_v", 0.15},     {"search_creep_ramp_after_s", 2.5},
                  {"search_creep_ramp_v_per_s", 0.05}, {"search_creep_max_v", 0.4},
                  {"search_brake_fitness", 0.3},       {"search_brake_hold_s", 1.5}};
  const DockingScenario a = parseDockingScenario(j, "a");
  EXPECT_EQ(a.thresholds.search_creep_ramp_after_s, 2.5);
  EXPECT_EQ(a.thresholds.search_creep_ramp_v_per_s, 0.05);
  EXPECT_EQ(a.thresholds.search_creep_max_v, 0.4);
  EXPECT_EQ(a.thresholds.search_brake_fitness, 0.3);
  EXPECT_EQ(a.thresholds.search_brake_hold_s, 1.5);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_EQ(written["docking"]["search_creep_ramp_v_per_s"].get<double>(), 0.05);
  EXPECT_EQ(written["docking"]["search_brake_fitness"].get<double>(), 0.3);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  nlohmann::json bad = j;
  bad["docking"]["search_creep_ramp_v_per_s"] = -0.1;
  EXPECT_EQ(rejectedField(bad), "docking.search_creep_ramp_v_per_s");
  bad = j;
  bad["docking"]["search_creep_max_v"] = 0.1;  // not above the base offset 0.15
  EXPECT_EQ(rejectedField(bad), "docking.search_creep_max_v");
  bad["docking"]["search_creep_max_v"] = 3;
  EXPECT_EQ(rejectedField(bad), "docking.search_creep_max_v");
  bad = j;
  bad["docking"]["search_creep_ramp_after_s"] = -1;
  EXPECT_EQ(rejectedField(bad), "docking.search_creep_ramp_after_s");
  bad = j;
  bad["docking"]["search_brake_fitness"] = 2.5;
  EXPECT_EQ(rejectedField(bad), "docking.search_brake_fitness");
  bad = j;
  bad["docking"]["search_brake_hold_s"] = "long";
  EXPECT_EQ(rejectedField(bad), "docking.search_brake_hold_s");
}

TEST(DockingScenario, ReadsCandidateSteeringFacingCreepAndApproachHoldAndRejectsBadValues) {
  nlohmann::json j = minimal();
  const DockingScenario plain = parseDockingScenario(j, "a");
  EXPECT_EQ(plain.thresholds.search_candidate_fitness, 0);  // all off unless given
  EXPECT_EQ(plain.thresholds.search_creep_facing, 0);
  EXPECT_FALSE(plain.thresholds.search_sweep_after_creep);
  EXPECT_EQ(plain.thresholds.approach_hold_periods, 0);
  EXPECT_EQ(plain.thresholds.approach_resume_s, 0);
  j["docking"] = {{"search_candidate_fitness", 0.15}, {"search_candidate_hold_s", 1.5},
                  {"search_candidate_surge_v", 0.25}, {"search_candidate_close_mm", 80},
                  {"search_creep_facing_deg", 10},    {"search_sweep_after_creep", true},
                  {"approach_hold_periods", 15},      {"approach_resume_s", 2}};
  j["tracker"] = {{"enabled", true}};
  const DockingScenario a = parseDockingScenario(j, "a");
  EXPECT_EQ(a.thresholds.search_candidate_fitness, 0.15);
  EXPECT_EQ(a.thresholds.search_candidate_hold_s, 1.5);
  EXPECT_EQ(a.thresholds.search_candidate_surge_v, 0.25);
  EXPECT_EQ(a.thresholds.search_candidate_close_mm, 80);
  EXPECT_TRUE(a.thresholds.search_sweep_after_creep);
  EXPECT_NEAR(a.thresholds.search_creep_facing, 10 * M_PI / 180, 1e-12);
  EXPECT_EQ(a.thresholds.approach_hold_periods, 15);
  EXPECT_EQ(a.thresholds.approach_resume_s, 2);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_EQ(written["docking"]["search_candidate_fitness"].get<double>(), 0.15);
  EXPECT_EQ(written["docking"]["approach_hold_periods"].get<int>(), 15);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  const std::vector<std::pair<std::string, nlohmann::json>> bad_values = {
      {"search_candidate_fitness", 2.5}, {"search_candidate_fitness", -0.1},
      {"search_candidate_hold_s", 0},    {"search_candidate_surge_v", 3},
      {"search_candidate_close_mm", -1}, {"search_creep_facing_deg", 200},
      {"approach_hold_periods", -1},     {"approach_hold_periods", 1.5},
      {"approach_resume_s", -1},         {"search_sweep_after_creep", 1}};
  for (const auto& [key, value] : bad_values) {
    nlohmann::json bad = j;
    bad["docking"][key] = value;
    EXPECT_EQ(rejectedField(bad), "docking." + key) << key << " = " << value;
  }
  // The hold coasts on the track's prediction: it needs the tracker.
  nlohmann::json untracked = j;
  untracked.erase("tracker");
  EXPECT_EQ(rejectedField(untracked), "docking.approach_hold_periods");
}

TEST(DockingScenario, ReadsTheIntegralTermAndRejectsBadValues) {
  nlohmann::json j = minimal();
  const DockingScenario plain = parseDockingScenario(j, "a");
  EXPECT_EQ(plain.controller.integral_gains.y_v_per_mm_s, 0);  // off unless given
  j["controller"] = {{"integral_gains", {{"x_v_per_mm_s", -0.002}, {"y_v_per_mm_s", -0.0025}}},
                     {"integral_limit_v", 0.4},
                     {"integral_band_mm", 80}};
  const DockingScenario a = parseDockingScenario(j, "a");
  EXPECT_EQ(a.controller.integral_gains.x_v_per_mm_s, -0.002);
  EXPECT_EQ(a.controller.integral_gains.y_v_per_mm_s, -0.0025);
  EXPECT_EQ(a.controller.integral_gains.z_v_per_mm_s, 0);
  EXPECT_EQ(a.controller.integral_limit_v, 0.4);
  EXPECT_EQ(a.controller.integral_band_mm, 80);
  const nlohmann::json written = dockingScenarioToJson(a);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  j["controller"] = {{"integral_gains", {{"yaw_v_s", 1}}}};
  EXPECT_EQ(rejectedField(j), "controller.integral_gains.yaw_v_s");
  j["controller"] = {{"integral_limit_v", 3}};
  EXPECT_EQ(rejectedField(j), "controller.integral_limit_v");
  j["controller"] = {{"integral_limit_v", 0}};
  EXPECT_EQ(rejectedField(j), "controller.integral_limit_v");
  j["controller"] = {{"integral_band_mm", -5}};
  EXPECT_EQ(rejectedField(j), "controller.integral_band_mm");
}

TEST(DockingScenario, MarkerIsSeenSquareFromItsFacingYaw) {
  nlohmann::json j = minimal();
  j["marker"]["facing_yaw_deg"] = 40;
  const DockingScenario s = parseDockingScenario(j, "test.json");
  const VehicleState at = vehicleStateAt({0, 0, 0}, 40 * M_PI / 180);
  const Eigen::Isometry3d T_left_marker =
      (at.T_world_vehicle() * s.T_vehicle_left).inverse() * s.T_world_marker();
  EXPECT_TRUE(T_left_marker.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(relativePoseFromMarker(T_left_marker, s.axes()).yaw, 0.0, 1e-12);
}

TEST(DockingScenario, RejectsUnknownKeysNamingThem) {
  nlohmann::json j = minimal();
  j["speed"] = 3;
  EXPECT_EQ(rejectedField(j), "speed");
  j = minimal();
  j["docking"] = {{"aproach_end_x_mm", 300}};
  EXPECT_EQ(rejectedField(j), "docking.aproach_end_x_mm");
  j = minimal();
  j["controller"] = {{"gains", {{"kp1", 1}}}};
  EXPECT_EQ(rejectedField(j), "controller.gains.kp1");
}

TEST(DockingScenario, RejectsBadRatesAndImpossibleThresholds) {
  auto with = [](const std::string& section, const std::string& key, nlohmann::json value) {
    nlohmann::json j = minimal();
    j[section][key] = value;
    return rejectedField(j);
  };
  EXPECT_EQ(with("timing", "physics_rate_hz", -400), "timing.physics_rate_hz");
  EXPECT_EQ(with("timing", "physics_rate_hz", 100), "timing.physics_rate_hz");
  EXPECT_EQ(with("timing", "frame_rate_hz", 0), "timing.frame_rate_hz");
  EXPECT_EQ(with("timing", "frame_rate_hz", 1000), "timing.frame_rate_hz");
  EXPECT_EQ(with("timing", "timeout_s", -1), "timing.timeout_s");
  EXPECT_EQ(with("timing", "control_latency_s", -0.01), "timing.control_latency_s");
  EXPECT_EQ(with("docking", "approach_end_x_mm", 600), "docking.approach_end_x_mm");
  EXPECT_EQ(with("docking", "align_periods", 0), "docking.align_periods");
  EXPECT_EQ(with("docking", "align_periods", 2.5), "docking.align_periods");
  EXPECT_EQ(with("docking", "align_tolerance_y_mm", 0), "docking.align_tolerance_y_mm");
  EXPECT_EQ(with("docking", "detect_fitness", -0.1), "docking.detect_fitness");
  EXPECT_EQ(with("docking", "approach_speed_mm_s", 0), "docking.approach_speed_mm_s");
  EXPECT_EQ(with("docking", "lost_hold_s", -1), "docking.lost_hold_s");
  EXPECT_EQ(with("docking", "servo_x_mm", "600"), "docking.servo_x_mm");
  EXPECT_EQ(with("water", "turbidity_ftu", -5), "water.turbidity_ftu");
  EXPECT_EQ(with("water", "current_mps", nlohmann::json::array({0.1, 0})), "water.current_mps");
  EXPECT_EQ(with("estimator", "generations_per_frame", 0), "estimator.generations_per_frame");
  EXPECT_EQ(with("controller", "yaw_measure", "roll"), "controller.yaw_measure");
  EXPECT_EQ(with("camera", "R_vehicle_left", nlohmann::json::array({1, 0, 0, 0, 1, 0, 0, 0, 2})),
            "camera.R_vehicle_left");
  nlohmann::json j = minimal();
  j["vehicle"]["thruster_deadband_v"] = 3;
  EXPECT_EQ(rejectedField(j), "vehicle.thruster_deadband_v");
  j = minimal();
  j.erase("marker");
  EXPECT_EQ(rejectedField(j), "marker");
  j = minimal();
  j["vehicle"]["start"].erase("position_mm");
  EXPECT_EQ(rejectedField(j), "vehicle.start.position_mm");
  EXPECT_EQ(rejectedField(nlohmann::json::array()), "");  // not an object: still an InputError
}

TEST(DockingScenario, ReadsTheRenderingFields) {
  nlohmann::json j = minimal();
  j["camera"] = {{"calibration", "calib/stereo.yaml"}, {"noise", false}};
  j["marker"]["model"] = "/abs/marker.json";
  j["marker"]["led_current_ma"] = {{"red", 6}, {"green", 6}, {"blue", 1}};
  j["water"] = nlohmann::json::parse(
      R"({"illuminance_lux": 1280,
          "illuminance_schedule": [{"from_s": 0, "lux": 640}, {"from_s": 10, "lux": 80}]})");
  j["pool"] = {{"size_mm", {6000, 3000, 2000}}, {"surface_origin_mm", {-2000, 100}}};
  j["estimator"] = {{"population", 40}};
  const DockingScenario s = parseDockingScenario(j, "dir/test.json", "dir");
  EXPECT_EQ(s.source, "dir/test.json");
  EXPECT_EQ(s.render.calibration, "dir/calib/stereo.yaml");  // relative to the file's folder
  EXPECT_EQ(s.render.marker_model, "/abs/marker.json");
  EXPECT_FALSE(s.render.camera_noise);
  ASSERT_EQ(s.render.led_current_ma.size(), 3u);
  double blue = -1;
  for (const auto& [color, ma] : s.render.led_current_ma)
    if (color == "blue") blue = ma;
  EXPECT_EQ(blue, 1);
  EXPECT_EQ(s.render.pool_size_mm, Eigen::Vector3d(6000, 3000, 2000));
  EXPECT_EQ(s.render.population, 40);
  EXPECT_EQ(s.illuminanceAt(0), 640);
  EXPECT_EQ(s.illuminanceAt(9.99), 640);
  EXPECT_EQ(s.illuminanceAt(10), 80);
  EXPECT_EQ(s.illuminanceAt(100), 80);
  // Round trip keeps them.
  const DockingScenario b = parseDockingScenario(dockingScenarioToJson(s), "b");
  EXPECT_EQ(dockingScenarioToJson(b), dockingScenarioToJson(s));
}

TEST(DockingScenario, RenderingFieldsDefaultToTheBuiltinRigAndSeedMarker) {
  const DockingScenario s = parseDockingScenario(minimal(), "test.json", "some/dir");
  EXPECT_EQ(s.render.calibration, "builtin");
  EXPECT_EQ(s.render.marker_model, "seed");
  EXPECT_TRUE(s.render.camera_noise);
  EXPECT_TRUE(s.illuminance_schedule.empty());
  EXPECT_EQ(s.illuminanceAt(30), s.illuminance_lux);
}

TEST(DockingScenario, RovWorldMapsIntoThePoolZUpWithTheOriginOnTheSurface) {
  nlohmann::json j = minimal();
  j["pool"] = {{"size_mm", {4000, 2500, 1500}}, {"surface_origin_mm", {-1000, 200}}};
  const DockingScenario s = parseDockingScenario(j, "test.json");
  const Eigen::Isometry3d T = s.rovWorldInPool();
  // 1 m down, 0.3 m ahead, 0.1 m to the right in the ROV world.
  EXPECT_TRUE((T * Eigen::Vector3d(300, 100, 1000)).isApprox(Eigen::Vector3d(-700, 100, 500)));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
}

TEST(DockingScenario, RejectsBadRenderingFields) {
  nlohmann::json j = minimal();
  j["marker"]["led_current_ma"] = {{"red", 17}};
  EXPECT_EQ(rejectedField(j), "marker.led_current_ma.red");
  j = minimal();
  j["marker"]["led_current_ma"] = 7;
  EXPECT_EQ(rejectedField(j), "marker.led_current_ma");
  j = minimal();
  j["camera"] = {{"noise", "yes"}};
  EXPECT_EQ(rejectedField(j), "camera.noise");
  j = minimal();
  j["camera"] = {{"calibration", ""}};
  EXPECT_EQ(rejectedField(j), "camera.calibration");
  j = minimal();
  j["water"] = nlohmann::json::parse(
      R"({"illuminance_schedule": [{"from_s": 5, "lux": 80}, {"from_s": 5, "lux": 8}]})");
  EXPECT_EQ(rejectedField(j), "water.illuminance_schedule[1].from_s");
  j = minimal();
  j["water"] = nlohmann::json::parse(R"({"illuminance_schedule": [{"from_s": 0}]})");
  EXPECT_EQ(rejectedField(j), "water.illuminance_schedule[0].lux");
  j = minimal();
  j["water"] = nlohmann::json::parse(R"({"illuminance_schedule": [{"from_s": 0, "lux": -1}]})");
  EXPECT_EQ(rejectedField(j), "water.illuminance_schedule[0].lux");
  j = minimal();
  j["water"] =
      nlohmann::json::parse(R"({"illuminance_schedule": [{"from_s": 0, "lux": 1, "lx": 2}]})");
  EXPECT_EQ(rejectedField(j), "water.illuminance_schedule[0].lx");
  j = minimal();
  j["pool"] = {{"size_mm", {4000, 0, 1500}}};
  EXPECT_EQ(rejectedField(j), "pool.size_mm");
  j = minimal();
  j["pool"] = {{"surface_origin_mm", {-2500, 0}}};
  EXPECT_EQ(rejectedField(j), "pool.surface_origin_mm");
  j = minimal();
  j["pool"] = {{"depth", 3}};
  EXPECT_EQ(rejectedField(j), "pool.depth");
  j = minimal();
  j["estimator"] = {{"population", 2}};
  EXPECT_EQ(rejectedField(j), "estimator.population");
}

TEST(DockingScenario, LedScheduleChoosesTheCurrentsByIlluminanceAndRoundTrips) {
  nlohmann::json j = minimal();
  j["marker"]["led_current_ma"] = {{"red", 12}, {"green", 16}, {"blue", 8}};
  j["marker"]["led_schedule"] = nlohmann::json::parse(R"([
      {"below_lux": 100, "led_current_ma": {"red": 4, "green": 4, "blue": 12}},
      {"below_lux": 500, "led_current_ma": {"red": 6, "green": 5, "blue": 16}}])");
  const DockingScenario s = parseDockingScenario(j, "test.json");
  ASSERT_EQ(s.render.led_schedule.size(), 2u);
  const auto blue = [&](double lux) {
    for (const auto& [c, ma] : s.render.ledCurrentsAt(lux))
      if (c == "blue") return ma;
    return -1.0;
  };
  EXPECT_EQ(blue(0), 12);
  EXPECT_EQ(blue(99.9), 12);
  EXPECT_EQ(blue(100), 16);
  EXPECT_EQ(blue(499), 16);
  EXPECT_EQ(blue(500), 8);
  EXPECT_EQ(blue(1280), 8);
  const nlohmann::json written = dockingScenarioToJson(s);
  EXPECT_EQ(dockingScenarioToJson(parseDockingScenario(written, "b")), written);
  // Without a schedule, one set of currents at every illuminance.
  EXPECT_EQ(parseDockingScenario(minimal(), "m").render.ledCurrentsAt(80),
            parseDockingScenario(minimal(), "m").render.led_current_ma);
}

TEST(DockingScenario, RejectsBadLedSchedules) {
  nlohmann::json j = minimal();
  j["marker"]["led_schedule"] = {{"below_lux", 100}};
  EXPECT_EQ(rejectedField(j), "marker.led_schedule");
  j["marker"]["led_schedule"] = nlohmann::json::parse(R"([{"below_lux": 100}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[0].led_current_ma");
  j["marker"]["led_schedule"] = nlohmann::json::parse(R"([{"led_current_ma": {"red": 1}}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[0].below_lux");
  j["marker"]["led_schedule"] =
      nlohmann::json::parse(R"([{"below_lux": 0, "led_current_ma": {"red": 1}}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[0].below_lux");
  j["marker"]["led_schedule"] =
      nlohmann::json::parse(R"([{"below_lux": 100, "led_current_ma": {"red": 20}}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[0].led_current_ma.red");
  j["marker"]["led_schedule"] = nlohmann::json::parse(R"([
      {"below_lux": 500, "led_current_ma": {"red": 1}},
      {"below_lux": 100, "led_current_ma": {"red": 2}}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[1].below_lux");
  j["marker"]["led_schedule"] =
      nlohmann::json::parse(R"([{"below_lux": 100, "led_current_ma": {"red": 1}, "lux": 3}])");
  EXPECT_EQ(rejectedField(j), "marker.led_schedule[0].lux");
}

TEST(DockingScenario, NonObjectRootIsAnInputError) {
  EXPECT_THROW(parseDockingScenario(nlohmann::json::array(), "x.json"), InputError);
}

TEST(DockingScenario, ShippedPoolScenariosParse) {
  for (const char* name :
       {"pool_40ftu_1280lx.json", "pool_40ftu_80lx.json", "pool_clear_1280lx.json"}) {
    const DockingScenario s =
        readDockingScenario(std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/" + name);
    EXPECT_EQ(s.turbidity_ftu, std::string(name).find("40ftu") != std::string::npos ? 40 : 0)
        << name;
    EXPECT_EQ(s.render.calibration, "builtin") << name;
  }
  EXPECT_THROW(readDockingScenario("/nonexistent/scenario.json"), InputError);
}

}  // namespace
}  // namespace vdock
