#include "control/docking_loop.h"

#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "control/truth_projection_perception_for_tests.h"
#include "core/testing.h"

namespace vdock {
namespace {

DockingScenario poolScenario() {
  return readDockingScenario(std::string(VDOCK_SOURCE_DIR) +
                             "/data/scenarios/pool_40ftu_1280lx.json");
}

TEST(DockingLoop, DocksInThePoolWithANoisyPerception) {
  const DockingScenario scenario = poolScenario();
  testing::TruthProjectionPerceptionForTests perception(scenario, {}, testing::seedFromTestName());
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  ASSERT_TRUE(run.docked) << dockingStateName(run.final_state) << " at " << run.simulated_s;
  EXPECT_LT(run.dock_time_s, 40.0);
  // The seed's order of states: search -> servoing -> approach -> docked; the shipped
  // scenarios' tracker confirms the marker on the third consistent detection.
  const int confirm = scenario.thresholds.tracker.confirm_updates;
  ASSERT_TRUE(scenario.thresholds.tracker.enabled);
  EXPECT_EQ(run.log[confirm - 2].state, DockingState::kSearch);
  EXPECT_EQ(run.log[confirm - 1].state, DockingState::kVisualServoing);
  EXPECT_EQ(run.log.back().state, DockingState::kDocked);
  // Where the vehicle truly is at the end (truth checked here, in the test only).
  const RelativePose& end = run.log.back().true_relative;
  EXPECT_NEAR(end.x, 350, 45);
  EXPECT_NEAR(end.y, 15, 40);
  EXPECT_NEAR(end.z, -20, 40);
  EXPECT_LT(std::abs(end.yaw), 7 * M_PI / 180);
}

TEST(DockingLoop, DocksAgainstACurrentFromAnOffsetStart) {
  DockingScenario scenario = poolScenario();
  scenario.current_world_mps = {0.0, 0.1, 0.0};
  scenario.thrust_noise_fraction = 0.05;
  scenario.start = vehicleStateAt({-100, 120, 1080}, -15 * M_PI / 180);
  testing::TruthProjectionPerceptionForTests perception(scenario, {}, testing::seedFromTestName());
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  ASSERT_TRUE(run.docked) << dockingStateName(run.final_state) << " at " << run.simulated_s;
  EXPECT_NEAR(run.log.back().true_relative.y, 15, 40);
}

TEST(DockingLoop, DocksFrom95PercentOfRandomStartsAgainstACurrent) {
  // The robustness setting (start +-150 mm, +-20 deg, 0.1 m/s current), here with
  // the test-only perception, 5 % dropouts and 5 % thrust noise: a guard on the controller
  // and the state machine, not a claim about the RM-GA.
  const DockingScenario base = poolScenario();
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> u(-1, 1);
  const int runs = 40;
  int docked = 0;
  double slowest_s = 0;
  for (int i = 0; i < runs; ++i) {
    DockingScenario s = base;
    s.seed = rng();
    s.thrust_noise_fraction = 0.05;
    const double heading = M_PI * u(rng);
    s.current_world_mps = 0.1 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
    const Eigen::Vector3d offset_mm(150 * u(rng), 150 * u(rng), 150 * u(rng));
    s.start = vehicleStateAt(base.start.p_world_m * 1000 + offset_mm,
                             base.start.yaw + 20 * M_PI / 180 * u(rng));
    testing::TruthProjectionPerceptionForTests perception(s, {}, rng());
    const DockingRunResult run = DockingLoop(s, perception).run();
    if (run.docked) {
      ++docked;
      slowest_s = std::max(slowest_s, run.dock_time_s);
    }
  }
  EXPECT_GE(docked, 38) << "of " << runs;
  EXPECT_LT(slowest_s, 45.0);
}

TEST(DockingLoop, NeverSeenTargetEndsAtTimeoutUndocked) {
  DockingScenario scenario = poolScenario();
  scenario.thresholds.timeout_s = 5.0;
  // The seed's search: no creep, no heading sweep (tested below).
  scenario.thresholds.search_surge_offset_v = 0;
  scenario.thresholds.search_heading_hold_v_per_rad = 0;
  testing::TruthProjectionNoise blind;
  blind.dropout_probability = 1.0;
  testing::TruthProjectionPerceptionForTests perception(scenario, blind, 1);
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  EXPECT_FALSE(run.docked);
  EXPECT_EQ(run.final_state, DockingState::kAborted);
  EXPECT_NEAR(run.simulated_s, 5.0, 1.0 / 30 + 1e-6);
  // Neutral thrust but for the depth hold: the slightly heavy vehicle (W - B = 0.98 N)
  // would sink 26 mm/s at neutral; the pressure sensor keeps it near its start depth.
  ASSERT_GT(scenario.thresholds.depth_hold_v_per_mm, 0);
  for (const DockingLogRow& row : run.log) {
    EXPECT_DOUBLE_EQ(row.voltages_v[kSurgeChannel], 2.5);
    EXPECT_DOUBLE_EQ(row.voltages_v[kYawChannel], 2.5);
    EXPECT_DOUBLE_EQ(row.voltages_v[kSwayChannel], 2.5);
    EXPECT_NEAR(row.voltages_v[kHeaveChannel], 2.5, 0.3);
  }
  EXPECT_NEAR(run.log.back().p_world_vehicle_mm.z(), scenario.start.p_world_m.z() * 1000, 25);
  // Without the depth hold it sinks (the seed's neutral thrust).
  scenario.thresholds.depth_hold_v_per_mm = 0;
  testing::TruthProjectionPerceptionForTests blind_again(scenario, blind, 1);
  const DockingRunResult sinking = DockingLoop(scenario, blind_again).run();
  EXPECT_GT(sinking.log.back().p_world_vehicle_mm.z() - scenario.start.p_world_m.z() * 1000, 80);
}

TEST(DockingLoop, BlindSearchCreepsThenStopsAndSweepsTheHeading) {
  DockingScenario scenario = poolScenario();
  // The shipped search looks ahead during the creep and sweeps after it: one whole sweep
  // period after the creep's window.
  ASSERT_TRUE(scenario.thresholds.search_sweep_after_creep);
  scenario.thresholds.timeout_s =
      scenario.thresholds.search_creep_s + scenario.thresholds.search_sweep_period_s + 1.0;
  ASSERT_GT(scenario.thresholds.search_sweep, 0);
  ASSERT_GT(scenario.thresholds.search_surge_offset_v, 0);
  ASSERT_TRUE(scenario.thresholds.has_search_heading);
  scenario.pool_limits = false;  // see the creep's full length
  testing::TruthProjectionNoise blind;
  blind.dropout_probability = 1.0;
  testing::TruthProjectionPerceptionForTests perception(scenario, blind, 1);
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  EXPECT_EQ(run.final_state, DockingState::kAborted);
  double min_yaw = 1e9, max_yaw = -1e9, creep_off = 0;
  const double heading = scenario.thresholds.search_heading;  // world yaw = heading here
  Eigen::Vector3d at_creep_end = Eigen::Vector3d::Zero();
  for (const DockingLogRow& row : run.log) {
    if (row.time_s <= scenario.thresholds.search_creep_s + 1e-9) {
      at_creep_end = row.p_world_vehicle_mm;
      // Creeping: the heading held on the search heading (turned to it from the start's).
      if (row.time_s > 3.0) creep_off = std::max(creep_off, std::abs(row.yaw_world - heading));
    } else {
      min_yaw = std::min(min_yaw, row.yaw_world);
      max_yaw = std::max(max_yaw, row.yaw_world);
    }
  }
  const double sweep = scenario.thresholds.search_sweep;
  EXPECT_LT(creep_off, 0.2 * sweep);
  // After the creep the heading swept about +-search_sweep around the search heading (truth
  // checked in the test only).
  EXPECT_LT(min_yaw, heading - 0.7 * sweep);
  EXPECT_GT(max_yaw, heading + 0.7 * sweep);
  EXPECT_GT(min_yaw, heading - 1.5 * sweep);
  EXPECT_LT(max_yaw, heading + 1.5 * sweep);
  // It crept forward, then (after search_creep_s) slowed to a stop.
  const Eigen::Vector3d p0 = scenario.start.p_world_m * 1000;
  EXPECT_GT((at_creep_end - p0).head<2>().norm(), 200);
  EXPECT_LT((run.log.back().p_world_vehicle_mm - at_creep_end).head<2>().norm(), 250);
  EXPECT_NEAR(run.log.back().p_world_vehicle_mm.z(), p0.z(), 30);
}

// Largest |true y - y_d| after the first 3 s. The seed's pure P control lets the BlueROV2
// model's yaw (no linear yaw damping) swing in a limit cycle of about +-6 deg with one frame
// of latency, and the sway follows it; the derivative term of the shipped scenarios damps it.
double lateralSwingAfter3s(const DockingRunResult& run) {
  double swing = 0;
  for (const DockingLogRow& row : run.log)
    if (row.time_s > 3) swing = std::max(swing, std::abs(row.true_relative.y - 15));
  return swing;
}

TEST(DockingLoop, DerivativeGainsDampTheLateralSwing) {
  DockingScenario scenario = poolScenario();
  scenario.start = vehicleStateAt({-100, 120, 1080}, -15 * M_PI / 180);
  scenario.controller.derivative_gains = DerivativeGains{};  // the seed's pure P control
  const uint64_t seed = testing::seedFromTestName();
  testing::TruthProjectionPerceptionForTests p_perception(scenario, {}, seed);
  const DockingRunResult p_only = DockingLoop(scenario, p_perception).run();
  scenario.controller.derivative_gains = {-0.002, -2.0, -0.004, -0.004};
  testing::TruthProjectionPerceptionForTests pd_perception(scenario, {}, seed);
  const DockingRunResult pd = DockingLoop(scenario, pd_perception).run();
  ASSERT_TRUE(p_only.docked);
  ASSERT_TRUE(pd.docked);
  EXPECT_LT(lateralSwingAfter3s(pd), 0.7 * lateralSwingAfter3s(p_only));
}

// Mean true lateral offset from the servo y over the rows in DockingApproach (mm).
double meanApproachOffsetY(const DockingRunResult& run, double servo_y) {
  double sum = 0;
  int n = 0;
  for (const auto& r : run.log)
    if (r.state == DockingState::kDockingApproach) sum += r.true_relative.y - servo_y, ++n;
  return n ? sum / n : NAN;
}

TEST(DockingLoop, IntegralGainsRemoveTheCrossCurrentOffset) {
  DockingScenario scenario = poolScenario();
  scenario.current_world_mps = {0.0, 0.1, 0.0};  // pushes the vehicle to its right
  scenario.start = vehicleStateAt({0, 0, 1000}, 0);
  scenario.controller.integral_gains = IntegralGains{};
  const uint64_t seed = testing::seedFromTestName();
  testing::TruthProjectionPerceptionForTests p_perception(scenario, {}, seed);
  const DockingRunResult pd = DockingLoop(scenario, p_perception).run();
  scenario.controller.integral_gains = {-0.002, -0.0025, -0.0025};
  testing::TruthProjectionPerceptionForTests i_perception(scenario, {}, seed);
  const DockingRunResult pid = DockingLoop(scenario, i_perception).run();
  ASSERT_TRUE(pd.docked);
  ASSERT_TRUE(pid.docked);
  const double servo_y = scenario.thresholds.servo_setpoint.y;
  // Without the integral the current holds the vehicle well off (the marker's y shrinks as
  // the vehicle drifts right); with it the offset is a fraction.
  EXPECT_LT(meanApproachOffsetY(pd, servo_y), -15);
  EXPECT_LT(std::abs(meanApproachOffsetY(pid, servo_y)),
            0.4 * std::abs(meanApproachOffsetY(pd, servo_y)));
}

TEST(DockingLoop, SameSeedSameRun) {
  const DockingScenario scenario = poolScenario();
  auto once = [&](uint64_t seed) {
    testing::TruthProjectionPerceptionForTests perception(scenario, {}, seed);
    return DockingLoop(scenario, perception).run();
  };
  const DockingRunResult a = once(7), b = once(7);
  ASSERT_EQ(a.log.size(), b.log.size());
  EXPECT_EQ(a.log.back().p_world_vehicle_mm, b.log.back().p_world_vehicle_mm);
  EXPECT_EQ(a.dock_time_s, b.dock_time_s);
}

// Perception that records what it was called with.
class RecordingPerception : public Perception {
 public:
  std::vector<double> times;
  MarkerObservation observe(double time_s, const VehicleState& truth) override {
    times.push_back(time_s);
    EXPECT_DOUBLE_EQ(truth.time_s, time_s);
    MarkerObservation o;
    o.time_s = time_s;
    return o;
  }
};

TEST(DockingLoop, ObservesAtTheFrameRateOnSimulatedTime) {
  DockingScenario scenario = poolScenario();
  scenario.thresholds.timeout_s = 2.0;
  RecordingPerception perception;
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  ASSERT_EQ(perception.times.size(), 61u);  // t = 0, 1/30, ..., 2 s
  for (size_t k = 0; k < perception.times.size(); ++k)
    EXPECT_NEAR(perception.times[k], k / 30.0, 1.0 / 400 + 1e-9);
  EXPECT_EQ(run.log.size(), perception.times.size());
}

// Sees the marker 100 mm too far, always.
class FixedViewPerception : public Perception {
 public:
  MarkerObservation observe(double time_s, const VehicleState&) override {
    MarkerObservation o;
    o.detected = true;
    o.fitness = 0.9;
    o.time_s = time_s;
    o.T_left_marker.translation() = Eigen::Vector3d(15, -20, 700);
    return o;
  }
};

TEST(DockingLoop, CommandsReachTheThrustersAfterTheControlLatency) {
  DockingScenario scenario = poolScenario();
  scenario.thresholds.timeout_s = 0.5;
  scenario.thresholds.tracker.enabled = false;  // act on the first detection
  scenario.control_latency_s = 0.1;
  FixedViewPerception perception;
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  const double x0 = scenario.start.p_world_m.x() * 1000;
  ASSERT_GT(run.log.size(), 7u);
  EXPECT_GT(run.log[0].voltages_v[kSurgeChannel], 2.9);  // commanded forward at once
  for (int k = 0; k <= 3; ++k) EXPECT_DOUBLE_EQ(run.log[k].p_world_vehicle_mm.x(), x0) << k;
  EXPECT_GT(run.log[5].p_world_vehicle_mm.x(), x0 + 0.1);
  scenario.control_latency_s = 0;
  const DockingRunResult immediate = DockingLoop(scenario, perception).run();
  EXPECT_GT(immediate.log[1].p_world_vehicle_mm.x(), x0 + 0.01);
}

TEST(DockingLoop, WritesTheLogAsCsv) {
  const DockingScenario scenario = poolScenario();
  testing::TruthProjectionPerceptionForTests perception(scenario, {}, 3);
  const DockingRunResult run = DockingLoop(scenario, perception).run();
  const auto path = testing::scratchDir() / "log.csv";
  writeDockingLogCsv(path, run.log);
  std::ifstream in(path);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header.substr(0, 19), "time_s,state,true_w");
  EXPECT_NE(header.find("v4_sway_v"), std::string::npos);
  EXPECT_NE(header.find("raw_yaw_deg,raw_tilt_deg,track"), std::string::npos);
  EXPECT_NE(first.find(",Search,"), std::string::npos) << first;
  EXPECT_NE(first.find(",tentative"), std::string::npos) << first;
  size_t lines = 2;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, run.log.size() + 1);
}

}  // namespace
}  // namespace vdock
