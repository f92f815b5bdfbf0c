#include "control/dock_tolerance.h"

#include <cmath>

#include <gtest/gtest.h>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"
#include "control/truth_projection_perception_for_tests.h"
#include "core/testing.h"

namespace vdock {
namespace {

constexpr double kRadPerDeg = M_PI / 180;

DockingScenario tolerancePoolScenario() {
  return readDockingScenario(std::string(VDOCK_SOURCE_DIR) +
                             "/data/scenarios/pool_40ftu_1280lx.json");
}

TEST(DockTolerance, SeatIsTheApproachEndOnTheServoSetpoint) {
  DockingThresholds th;
  th.approach_end_x_mm = 340;
  th.servo_setpoint = {600, 12, -25, 2 * kRadPerDeg};
  const ServoSetpoint seat = dockSeat(th);
  EXPECT_EQ(seat.x, 340);
  EXPECT_EQ(seat.y, 12);
  EXPECT_EQ(seat.z, -25);
  EXPECT_EQ(seat.yaw, 2 * kRadPerDeg);
}

TEST(DockTolerance, ABoxPerAxisAboutTheSeatWithYawWrapped) {
  const DockTolerance tol{50, 40, 30, 10 * kRadPerDeg};
  const ServoSetpoint seat{350, 15, -20, 175 * kRadPerDeg};
  RelativePose p;
  p.x = 350, p.y = 15, p.z = -20, p.yaw = 175 * kRadPerDeg;
  EXPECT_TRUE(withinDockTolerance(tol, seat, p));
  RelativePose q = p;
  q.x = 399.9;
  EXPECT_TRUE(withinDockTolerance(tol, seat, q));
  q.x = 400.1;
  EXPECT_FALSE(withinDockTolerance(tol, seat, q));
  q = p, q.y = 15 - 40.1;
  EXPECT_FALSE(withinDockTolerance(tol, seat, q));
  q = p, q.z = -20 + 29.9;
  EXPECT_TRUE(withinDockTolerance(tol, seat, q));
  q.z = -20 + 30.1;
  EXPECT_FALSE(withinDockTolerance(tol, seat, q));
  q = p, q.yaw = -176 * kRadPerDeg;  // 9 deg from 175 across +-180
  EXPECT_TRUE(withinDockTolerance(tol, seat, q));
  EXPECT_NEAR(offsetFromSeat(seat, q).yaw, 9 * kRadPerDeg, 1e-12);
  q.yaw = 164 * kRadPerDeg;
  EXPECT_FALSE(withinDockTolerance(tol, seat, q));
}

// A log of one row ending in `state` with the true pose `truth`.
DockingRunResult endingIn(DockingState state, const RelativePose& truth) {
  DockingRunResult r;
  DockingLogRow row;
  row.time_s = 12.5;
  row.state = state;
  row.true_relative = truth;
  r.log.push_back(row);
  r.final_state = state;
  return r;
}

TEST(JudgeDockingRun, EstimateSaysDockedButTheTruePoseIsOutsideSoNotDocked) {
  const DockingScenario s = tolerancePoolScenario();
  const ServoSetpoint seat = dockSeat(s.thresholds);
  RelativePose truth;
  truth.x = seat.x, truth.y = seat.y + s.dock_tolerance.y_mm + 5, truth.z = seat.z;
  DockingRunResult r = endingIn(DockingState::kDocked, truth);
  judgeDockingRun(s, r);
  EXPECT_TRUE(r.docked_by_estimate);
  EXPECT_DOUBLE_EQ(r.estimate_dock_time_s, 12.5);
  EXPECT_FALSE(r.docked);
  EXPECT_EQ(r.dock_time_s, 0);

  truth.y = seat.y + s.dock_tolerance.y_mm - 5;  // inside: both agree
  r = endingIn(DockingState::kDocked, truth);
  judgeDockingRun(s, r);
  EXPECT_TRUE(r.docked && r.docked_by_estimate);
  EXPECT_DOUBLE_EQ(r.dock_time_s, 12.5);

  r = endingIn(DockingState::kAborted, truth);  // in the seat at the timeout: docked by truth
  judgeDockingRun(s, r);
  EXPECT_TRUE(r.docked);
  EXPECT_FALSE(r.docked_by_estimate);

  r = DockingRunResult{};  // no log: nothing docked
  judgeDockingRun(s, r);
  EXPECT_FALSE(r.docked || r.docked_by_estimate);
}

// The test perception with every detection shifted sideways in the camera frame: a biased
// estimate the machine trusts.
class LaterallyBiasedPerception : public Perception {
 public:
  LaterallyBiasedPerception(const DockingScenario& s, double bias_mm, uint64_t seed)
      : inner_(s, {}, seed), bias_mm_(bias_mm) {}
  MarkerObservation observe(double t, const VehicleState& truth) override {
    MarkerObservation o = inner_.observe(t, truth);
    o.T_left_marker.translation().x() += bias_mm_;  // camera x = vehicle y (forward camera)
    return o;
  }

 private:
  testing::TruthProjectionPerceptionForTests inner_;
  double bias_mm_;
};

TEST(DockingLoop, ARunDockedOnABiasedEstimateIsNotDockedByTheTruePose) {
  const DockingScenario s = tolerancePoolScenario();
  // The estimate puts the marker 80 mm further right than it is: the machine centres it and
  // docks 80 mm to the side of the seat, outside the 50 mm tolerance.
  ASSERT_LT(s.dock_tolerance.y_mm, 80 - 20);
  LaterallyBiasedPerception perception(s, 80, testing::seedFromTestName());
  const DockingRunResult run = DockingLoop(s, perception).run();
  ASSERT_TRUE(run.docked_by_estimate) << dockingStateName(run.final_state);
  EXPECT_EQ(run.final_state, DockingState::kDocked);
  EXPECT_FALSE(run.docked);
  EXPECT_NEAR(run.log.back().true_relative.y - dockSeat(s.thresholds).y, -80, 25);

  testing::TruthProjectionPerceptionForTests unbiased(s, {}, testing::seedFromTestName());
  const DockingRunResult fair = DockingLoop(s, unbiased).run();
  EXPECT_TRUE(fair.docked && fair.docked_by_estimate);
  EXPECT_DOUBLE_EQ(fair.dock_time_s, fair.estimate_dock_time_s);
}

}  // namespace
}  // namespace vdock
