// Closed-loop docking through the real renderer and the RM-GA (no ground truth to control).

#include <cmath>

#include <gtest/gtest.h>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"
#include "core/error.h"
#include "experiment/rendered_stereo_perception.h"

namespace vdock {
namespace {

// Clear water, daylight; the vehicle starts nearly aligned with the marker about 600 mm in
// front of its left camera, and the approach is short and brisk so that the run is short.
nlohmann::json nearlyAlignedClearWater() {
  return nlohmann::json::parse(R"({
    "seed": 7,
    "timing": {"timeout_s": 12},
    "vehicle": {"start": {"position_mm": [0, -50, 1000], "yaw_deg": 2}},
    "camera": {"R_vehicle_left": [0, 0, 1, 1, 0, 0, 0, 1, 0], "t_vehicle_left_mm": [250, 0, 0]},
    "marker": {"position_mm": [860, 15, 980], "facing_yaw_deg": 0},
    "water": {"turbidity_ftu": 0, "illuminance_lux": 1280},
    "estimator": {"generations_per_frame": 6},
    "controller": {"derivative_gains": {"x_v_s_per_mm": -0.002, "yaw_v_s": -2,
                                        "z_v_s_per_mm": -0.004, "y_v_s_per_mm": -0.004}},
    "docking": {"approach_start_x_mm": 550, "approach_end_x_mm": 450,
                "approach_speed_mm_s": 50}
  })");
}

TEST(RenderedStereoPerception, EstimatesTheTruePoseFromTheRenderedPair) {
  const DockingScenario s = parseDockingScenario(nearlyAlignedClearWater(), "test.json");
  RenderedStereoPerception perception(s);
  MarkerObservation o;
  for (int i = 0; i < 3; ++i) o = perception.observe(i / 30.0, s.start);  // let the GA lock on
  ASSERT_TRUE(o.detected) << "fitness " << o.fitness;
  const Eigen::Isometry3d truth = trueLeftMarkerPose(s, s.start);
  EXPECT_LT((o.T_left_marker.translation() - truth.translation()).norm(), 15.0)
      << "estimated " << o.T_left_marker.translation().transpose() << " true "
      << truth.translation().transpose();
  const Eigen::AngleAxisd dR(o.T_left_marker.linear().transpose() * truth.linear());
  EXPECT_LT(std::abs(dR.angle()), 5 * M_PI / 180);
  EXPECT_EQ(perception.lastFrame().left_bgr.cols, perception.rig().left.width());
}

TEST(RenderedDocking, NearlyAlignedInClearWaterDocks) {
  const DockingScenario s = parseDockingScenario(nearlyAlignedClearWater(), "test.json");
  RenderedStereoPerception perception(s);
  DockingLoop loop(s, perception);
  const DockingRunResult r = loop.run();
  ASSERT_TRUE(r.docked) << "final state " << dockingStateName(r.final_state) << " at "
                        << r.simulated_s << " s";
  EXPECT_LT(r.dock_time_s, 10.0);
  const RelativePose& end = r.log.back().true_relative;
  EXPECT_LT(end.x, s.thresholds.approach_end_x_mm + s.thresholds.docked_tolerance_x_mm + 20);
  EXPECT_LT(std::abs(end.y - s.thresholds.servo_setpoint.y), s.thresholds.align_tolerance_y_mm);
  EXPECT_LT(std::abs(end.z - s.thresholds.servo_setpoint.z), s.thresholds.align_tolerance_z_mm);
}

TEST(RenderedDocking, TargetNeverSeenEndsAtTheTimeoutUndocked) {
  nlohmann::json j = nearlyAlignedClearWater();
  j["timing"]["timeout_s"] = 1.0;
  j["vehicle"]["start"]["yaw_deg"] = 180;  // looking away from the marker
  j["vehicle"]["start"]["position_mm"] = {600, -50, 1000};
  const DockingScenario s = parseDockingScenario(j, "test.json");
  RenderedStereoPerception perception(s);
  DockingLoop loop(s, perception);
  const DockingRunResult r = loop.run();
  EXPECT_FALSE(r.docked);
  EXPECT_EQ(r.final_state, DockingState::kAborted);
  EXPECT_NEAR(r.simulated_s, 1.0, 2.0 / s.frame_rate_hz);
  for (const DockingLogRow& row : r.log) EXPECT_FALSE(row.detected) << "at " << row.time_s;
}

TEST(RenderedStereoPerception, RejectsLedColoursTheMarkerLacksAndStartsOutsideThePool) {
  nlohmann::json j = nearlyAlignedClearWater();
  j["marker"]["led_current_ma"] = {{"red", 7}, {"yellow", 3}};
  try {
    RenderedStereoPerception p(parseDockingScenario(j, "test.json"));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "marker.led_current_ma.yellow");
  }
  j = nearlyAlignedClearWater();
  j["vehicle"]["start"]["position_mm"] = {0, 0, 1700};  // below the 1.5 m deep floor
  try {
    RenderedStereoPerception p(parseDockingScenario(j, "test.json"));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "vehicle.start.position_mm");
  }
}

}  // namespace
}  // namespace vdock
