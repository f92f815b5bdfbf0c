#include "control/docking_state_machine.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vdock {
namespace {

constexpr double kPeriod = 1.0 / 30.0;

// An observation of the marker at relative pose (x, y, z mm, yaw rad) in vehicle axes,
// with the default camera mounting.
MarkerObservation seen(double t, double x, double y, double z, double yaw = 0,
                       double fitness = 0.9) {
  const RelativePoseAxes axes;
  MarkerObservation o;
  o.detected = true;
  o.fitness = fitness;
  o.time_s = t;
  o.T_left_marker.linear() = axes.R_vehicle_left.transpose() *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                             axes.R_marker_dock.transpose();
  o.T_left_marker.translation() = axes.R_vehicle_left.transpose() * Eigen::Vector3d(x, y, z);
  return o;
}

MarkerObservation unseen(double t) {
  MarkerObservation o;
  o.time_s = t;
  return o;
}

class DockingStateMachineTest : public ::testing::Test {
 protected:
  DockingThresholds thresholds;
  SeedPControllerConfig controller;
  double t = 0;
  // Feeds one observation at the current time and advances the clock by a period.
  DockingCommand feed(DockingStateMachine& m, const MarkerObservation& o) {
    const DockingCommand c = m.update(o);
    t += kPeriod;
    return c;
  }
  // Feeds aligned detections at the servo point until the machine is in DockingApproach
  // (within 2 s of the clock).
  void driveIntoApproach(DockingStateMachine& m) {
    while (m.state() != DockingState::kDockingApproach && t < 2) feed(m, seen(t, 600, 15, -20));
  }
};

TEST_F(DockingStateMachineTest, SearchesWithNeutralThrustUntilFitnessReachesThreshold) {
  DockingStateMachine m(thresholds, controller);
  DockingCommand c = feed(m, unseen(t));
  EXPECT_EQ(c.state, DockingState::kSearch);
  for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  c = feed(m, seen(t, 700, 100, 0, 0, 0.39));  // detected but below F = 0.4
  EXPECT_EQ(c.state, DockingState::kSearch);
  c = feed(m, seen(t, 700, 100, 0, 0, 0.4));
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  EXPECT_TRUE(c.has_measurement);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], controller.gains.x_v_per_mm * (600 - 700) + 2.5, 1e-9);
  EXPECT_NEAR(c.voltages_v[kSwayChannel], controller.gains.y_v_per_mm * (15 - 100) + 2.5, 1e-9);
}

TEST_F(DockingStateMachineTest, StartsApproachAfterFiveAlignedPeriodsOnly) {
  DockingStateMachine m(thresholds, controller);
  // Aligned in x, y, z, yaw (all just inside their tolerances).
  EXPECT_EQ(feed(m, seen(t, 600 - 39, 15 + 39, -20 - 39, 6.9 * M_PI / 180)).state,
            DockingState::kVisualServoing);  // aligned period 1
  for (int i = 2; i <= 4; ++i)
    EXPECT_EQ(feed(m, seen(t, 600, 15, -20)).state, DockingState::kVisualServoing) << i;
  // A period out of tolerance (yaw 7.1 deg) restarts the count.
  EXPECT_EQ(feed(m, seen(t, 600, 15, -20, 7.1 * M_PI / 180)).state, DockingState::kVisualServoing);
  for (int i = 1; i <= 4; ++i)
    EXPECT_EQ(feed(m, seen(t, 600, 15, -20)).state, DockingState::kVisualServoing) << i;
  EXPECT_EQ(feed(m, seen(t, 600, 15, -20)).state, DockingState::kDockingApproach);
}

TEST_F(DockingStateMachineTest, ApproachWaitsForXNearTheServoTarget) {
  DockingStateMachine m(thresholds, controller);
  // y, z, yaw aligned but still 300 mm too far (x = 900) or 100 mm too close: no approach.
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(feed(m, seen(t, 900, 15, -20)).state, DockingState::kVisualServoing) << i;
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(feed(m, seen(t, 500, 15, -20)).state, DockingState::kVisualServoing) << i;
  EXPECT_EQ(feed(m, seen(t, 600 + 41, 15, -20)).state, DockingState::kVisualServoing);
  // The seed's own criterion (y, z, yaw only) with an unbounded x tolerance.
  thresholds.align_tolerance_x_mm = 1e9;
  DockingStateMachine seed(thresholds, controller);
  for (int i = 0; i < 4; ++i) feed(seed, seen(t, 500, 15, -20));
  EXPECT_EQ(feed(seed, seen(t, 500, 15, -20)).state, DockingState::kDockingApproach);
}

TEST_F(DockingStateMachineTest, JumpingEstimateIsGatedToNeutralThenReacquired) {
  thresholds.gate_position_mm = 40;
  thresholds.gate_speed_mm_s = 300;  // 40 + 10 mm allowed per period
  thresholds.gate_yaw = 5 * M_PI / 180;
  thresholds.gate_yaw_rate = 0;
  DockingStateMachine m(thresholds, controller);
  feed(m, seen(t, 700, 100, 0));
  ASSERT_EQ(m.state(), DockingState::kVisualServoing);
  // A plausible move passes, a 200 mm jump is gated: neutral thrust, no measurement.
  EXPECT_TRUE(feed(m, seen(t, 730, 100, 0)).has_measurement);
  DockingCommand c = feed(m, seen(t, 930, 100, 0));
  EXPECT_TRUE(c.gated);
  EXPECT_FALSE(c.has_measurement);
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  // A yaw flip of 10 deg is gated too.
  EXPECT_TRUE(feed(m, seen(t, 730, 100, 0, 10 * M_PI / 180)).gated);
  // The jump persists: after missed_periods_to_lose gated periods the target is lost, and
  // the next detection re-acquires at the new place without the gate.
  for (int i = 3; i < thresholds.missed_periods_to_lose; ++i)
    EXPECT_TRUE(feed(m, seen(t, 930, 100, 0)).gated);
  c = feed(m, seen(t, 930, 100, 0));
  EXPECT_EQ(c.state, DockingState::kLostTarget);
  c = feed(m, seen(t, 930, 100, 0));
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  EXPECT_TRUE(c.has_measurement);
  EXPECT_NEAR(c.measured.x, 930, 1e-6);
}

TEST_F(DockingStateMachineTest, SmoothedEstimateFollowsAStepGradually) {
  thresholds.estimate_filter_time_s = 0.1;
  DockingStateMachine m(thresholds, controller);
  EXPECT_NEAR(feed(m, seen(t, 700, 100, 0)).measured.x, 700, 1e-9);  // starts at the estimate
  const double a = kPeriod / (0.1 + kPeriod);
  EXPECT_NEAR(feed(m, seen(t, 760, 100, 0)).measured.x, 700 + a * 60, 1e-6);
}

TEST_F(DockingStateMachineTest, OutOfToleranceInYOrZKeepsServoing) {
  DockingStateMachine m(thresholds, controller);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(feed(m, seen(t, 600, 15 + 41, -20)).state, DockingState::kVisualServoing);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(feed(m, seen(t, 600, 15, -20 - 41)).state, DockingState::kVisualServoing);
}

TEST_F(DockingStateMachineTest, ApproachRampsFrom550To350AndDocks) {
  DockingStateMachine m(thresholds, controller);
  for (int i = 0; i < 5; ++i) feed(m, seen(t, 600, 15, -20));
  ASSERT_EQ(m.state(), DockingState::kDockingApproach);
  const double approach_start = t - kPeriod;
  DockingCommand c = feed(m, seen(t, 600, 15, -20));
  EXPECT_NEAR(c.setpoint.x, 550 - 20 * (t - kPeriod - approach_start), 1e-9);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], controller.gains.x_v_per_mm * (c.setpoint.x - 600) + 2.5,
              1e-9);
  // Ramp lasts 200 mm / 20 mm/s = 10 s; the vehicle (here) stays at 500: no docking.
  while (t - approach_start < 12) {
    c = feed(m, seen(t, 500, 15, -20));
    ASSERT_EQ(c.state, DockingState::kDockingApproach);
  }
  EXPECT_DOUBLE_EQ(c.setpoint.x, 350);
  // Within end + 30 mm and aligned for five periods: docked.
  for (int i = 1; i <= 4; ++i)
    EXPECT_EQ(feed(m, seen(t, 379, 15, -20)).state, DockingState::kDockingApproach);
  const double dock_time = t;
  c = feed(m, seen(t, 379, 15, -20));
  EXPECT_EQ(c.state, DockingState::kDocked);
  EXPECT_DOUBLE_EQ(m.dockedTime(), dock_time);
  for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  // Docked is terminal.
  EXPECT_EQ(feed(m, unseen(t)).state, DockingState::kDocked);
  EXPECT_EQ(feed(m, seen(t, 600, 500, 500)).state, DockingState::kDocked);
}

TEST_F(DockingStateMachineTest, LosesTargetAfterMissedPeriodsHoldsNeutralAndReacquires) {
  DockingStateMachine m(thresholds, controller);
  feed(m, seen(t, 700, 100, 0));
  ASSERT_EQ(m.state(), DockingState::kVisualServoing);
  const int n = thresholds.missed_periods_to_lose;
  ASSERT_GE(n, 2);
  // n - 1 misses: still servoing, neutral thrust.
  for (int i = 0; i < n - 1; ++i) {
    const DockingCommand c = feed(m, unseen(t));
    EXPECT_EQ(c.state, DockingState::kVisualServoing);
    for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  }
  // A detection resets the miss count.
  feed(m, seen(t, 700, 100, 0));
  for (int i = 0; i < n - 1; ++i) feed(m, unseen(t));
  EXPECT_EQ(m.state(), DockingState::kVisualServoing);
  DockingCommand c = feed(m, unseen(t));
  EXPECT_EQ(c.state, DockingState::kLostTarget);
  for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  // Low fitness is no re-acquisition; a good detection is.
  EXPECT_EQ(feed(m, seen(t, 700, 100, 0, 0, 0.2)).state, DockingState::kLostTarget);
  EXPECT_EQ(feed(m, seen(t, 700, 100, 0)).state, DockingState::kVisualServoing);
}

TEST_F(DockingStateMachineTest, LostDuringApproachReturnsToServoingAt600) {
  DockingStateMachine m(thresholds, controller);
  for (int i = 0; i < 5; ++i) feed(m, seen(t, 600, 15, -20));
  ASSERT_EQ(m.state(), DockingState::kDockingApproach);
  for (int i = 0; i < thresholds.missed_periods_to_lose; ++i) feed(m, unseen(t));
  ASSERT_EQ(m.state(), DockingState::kLostTarget);
  const DockingCommand c = feed(m, seen(t, 500, 15, -20));
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  EXPECT_DOUBLE_EQ(c.setpoint.x, 600);
}

TEST_F(DockingStateMachineTest, ApproachHoldCoastsThroughAShortLossWithTheRampHeld) {
  thresholds.tracker.enabled = true;
  thresholds.approach_hold_periods = 12;
  DockingStateMachine m(thresholds, controller);
  driveIntoApproach(m);
  ASSERT_EQ(m.state(), DockingState::kDockingApproach);
  for (int i = 0; i < 30; ++i) feed(m, seen(t, 540, 15, -20));  // 1 s into the ramp
  DockingCommand c = feed(m, unseen(t));
  ASSERT_TRUE(c.coasting);
  const double held = c.setpoint.x;
  EXPECT_LT(held, 550 - 19);
  // 10 more misses (11 in all, more than missed_periods_to_lose = 5): still approaching,
  // coasting, the setpoint held.
  for (int i = 1; i < 11; ++i) {
    c = feed(m, unseen(t));
    ASSERT_EQ(c.state, DockingState::kDockingApproach) << i;
    EXPECT_TRUE(c.coasting);
    EXPECT_DOUBLE_EQ(c.setpoint.x, held);
  }
  // Back: the ramp resumes from the held x at its speed.
  c = feed(m, seen(t, 535, 15, -20));
  EXPECT_EQ(c.state, DockingState::kDockingApproach);
  EXPECT_DOUBLE_EQ(c.setpoint.x, held);
  c = feed(m, seen(t, 535, 15, -20));
  EXPECT_NEAR(c.setpoint.x, held - 20 * kPeriod, 1e-9);
  // A loss longer than the hold loses the target.
  for (int i = 0; i < 11; ++i) ASSERT_EQ(feed(m, unseen(t)).state, DockingState::kDockingApproach);
  EXPECT_EQ(feed(m, unseen(t)).state, DockingState::kLostTarget);
}

TEST_F(DockingStateMachineTest, ApproachHoldNeedsTheLastPoseInsideTheFunnel) {
  thresholds.tracker.enabled = true;
  thresholds.approach_hold_periods = 12;
  DockingStateMachine m(thresholds, controller);
  driveIntoApproach(m);
  ASSERT_EQ(m.state(), DockingState::kDockingApproach);
  for (int i = 0; i < 10; ++i) feed(m, seen(t, 560, 15 + 45, -20));  // y outside +-40 mm
  for (int i = 0; i < thresholds.missed_periods_to_lose - 1; ++i)
    ASSERT_EQ(feed(m, unseen(t)).state, DockingState::kDockingApproach);
  EXPECT_EQ(feed(m, unseen(t)).state, DockingState::kLostTarget);
}

TEST_F(DockingStateMachineTest, ApproachResumesFromTheMeasuredXAfterALossWhenAsked) {
  thresholds.tracker.enabled = true;
  thresholds.approach_resume_s = 1.5;
  DockingStateMachine m(thresholds, controller);
  driveIntoApproach(m);
  ASSERT_EQ(m.state(), DockingState::kDockingApproach);
  for (int i = 0; i < thresholds.missed_periods_to_lose; ++i) feed(m, unseen(t));
  ASSERT_EQ(m.state(), DockingState::kLostTarget);
  // The new track needs confirm_updates (3) detections; then it is back in the approach
  // with the ramp starting at the measured x (480 mm), not servoing toward 600 mm.
  DockingCommand c;
  for (int i = 0; i < 3; ++i) c = feed(m, seen(t, 480, 15, -20));
  EXPECT_EQ(c.state, DockingState::kDockingApproach);
  EXPECT_NEAR(c.setpoint.x, 480, 1.0);
  c = feed(m, seen(t, 480, 15, -20));
  EXPECT_NEAR(c.setpoint.x, 480 - 20 * kPeriod, 1.0);
  EXPECT_LT(c.setpoint.x, 480);
}

TEST_F(DockingStateMachineTest, ApproachResumeNeedsAnAlignedPoseWithinTheTime) {
  thresholds.tracker.enabled = true;
  thresholds.approach_resume_s = 0.5;
  for (const double y : {15.0 + 60.0, 15.0}) {
    DockingStateMachine m(thresholds, controller);
    t = 0;
    driveIntoApproach(m);
    ASSERT_EQ(m.state(), DockingState::kDockingApproach);
    for (int i = 0; i < thresholds.missed_periods_to_lose; ++i) feed(m, unseen(t));
    ASSERT_EQ(m.state(), DockingState::kLostTarget);
    if (y == 15.0)  // aligned but too late: 0.6 s after the loss
      for (int i = 0; i < 18; ++i) feed(m, unseen(t));
    DockingCommand c;
    for (int i = 0; i < 3; ++i) c = feed(m, seen(t, 480, y, -20));
    EXPECT_EQ(c.state, DockingState::kVisualServoing) << y;
    EXPECT_DOUBLE_EQ(c.setpoint.x, 600);
  }
}

TEST_F(DockingStateMachineTest, LostTargetFallsBackToSearchAfterHoldTime) {
  DockingStateMachine m(thresholds, controller);
  feed(m, seen(t, 700, 100, 0));
  for (int i = 0; i < thresholds.missed_periods_to_lose; ++i) feed(m, unseen(t));
  ASSERT_EQ(m.state(), DockingState::kLostTarget);
  const double lost_at = t - kPeriod;
  while (t - lost_at < thresholds.lost_hold_s - 1e-6)
    ASSERT_EQ(feed(m, unseen(t)).state, DockingState::kLostTarget) << t - lost_at;
  EXPECT_EQ(feed(m, unseen(t)).state, DockingState::kSearch);
  EXPECT_EQ(feed(m, seen(t, 700, 100, 0)).state, DockingState::kVisualServoing);
}

TEST_F(DockingStateMachineTest, SearchTurnOffsetIsAppliedOnlyWhileSearching) {
  thresholds.search_yaw_offset_v = 0.3;
  DockingStateMachine m(thresholds, controller);
  EXPECT_DOUBLE_EQ(feed(m, unseen(t)).voltages_v[kYawChannel], 2.8);
  feed(m, seen(t, 700, 100, 0));
  for (int i = 0; i < thresholds.missed_periods_to_lose; ++i) feed(m, unseen(t));
  ASSERT_EQ(m.state(), DockingState::kLostTarget);
  EXPECT_DOUBLE_EQ(feed(m, unseen(t)).voltages_v[kYawChannel], 2.5);
}

TEST_F(DockingStateMachineTest, InitialSearchCreepsHoldingHeadingButNotAfterALoss) {
  thresholds.search_surge_offset_v = 0.2;
  thresholds.search_creep_s = 0.5;
  thresholds.search_heading_hold_v_per_rad = 2.0;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.1;
  DockingCommand c = m.update(unseen(t), &nav);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.7);
  EXPECT_DOUBLE_EQ(c.voltages_v[kYawChannel], 2.5);
  t += kPeriod;
  nav.heading = 0.15;  // drifted right: turn left
  c = m.update(unseen(t), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 - 2.0 * 0.05, 1e-9);
  // The creep ends after search_creep_s.
  t = 0.6;
  c = m.update(unseen(t), &nav);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.5);
  // Seen, then lost and back in Search: no creep, no heading hold.
  DockingStateMachine n(thresholds, controller);
  t = 0;
  n.update(seen(t, 700, 15, -20), &nav);
  for (int k = 0; k < thresholds.missed_periods_to_lose; ++k) n.update(unseen(t += kPeriod), &nav);
  ASSERT_EQ(n.state(), DockingState::kLostTarget);
  t += thresholds.lost_hold_s + kPeriod;
  c = n.update(unseen(t), &nav);
  ASSERT_EQ(c.state, DockingState::kSearch);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.5);
  // The heading hold restarts from the heading Search was entered with.
  EXPECT_DOUBLE_EQ(c.voltages_v[kYawChannel], 2.5);
  nav.heading = 0.05;
  c = n.update(unseen(t += kPeriod), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 + 2.0 * 0.1, 1e-9);
}

TEST_F(DockingStateMachineTest, CreepRampsUpAfterTheGivenTimeWithoutACandidateToItsCeiling) {
  thresholds.search_surge_offset_v = 0.15;
  thresholds.search_creep_s = 20;
  thresholds.search_creep_ramp_after_s = 3;
  thresholds.search_creep_ramp_v_per_s = 0.05;
  thresholds.search_creep_max_v = 0.4;
  DockingStateMachine m(thresholds, controller);
  EXPECT_NEAR(m.update(unseen(0.0)).voltages_v[kSurgeChannel], 2.65, 1e-9);
  EXPECT_NEAR(m.update(unseen(3.0)).voltages_v[kSurgeChannel], 2.65, 1e-9);
  EXPECT_NEAR(m.update(unseen(5.0)).voltages_v[kSurgeChannel], 2.75, 1e-9);
  EXPECT_NEAR(m.update(unseen(12.0)).voltages_v[kSurgeChannel], 2.9, 1e-9);  // the ceiling
  // Still bounded by search_creep_s.
  EXPECT_NEAR(m.update(unseen(20.0)).voltages_v[kSurgeChannel], 2.5, 1e-9);
  // Without the ramp the offset stays at the base.
  thresholds.search_creep_ramp_v_per_s = 0;
  DockingStateMachine plain(thresholds, controller);
  plain.update(unseen(0.0));
  EXPECT_NEAR(plain.update(unseen(12.0)).voltages_v[kSurgeChannel], 2.65, 1e-9);
}

TEST_F(DockingStateMachineTest, ACandidateBrakesTheCreepAndTheRampRestartsAfterTheHold) {
  thresholds.search_surge_offset_v = 0.15;
  thresholds.search_creep_s = 20;
  thresholds.search_creep_ramp_after_s = 2;
  thresholds.search_creep_ramp_v_per_s = 0.1;
  thresholds.search_creep_max_v = 0.5;
  thresholds.search_brake_fitness = 0.3;
  thresholds.search_brake_hold_s = 1;
  DockingStateMachine m(thresholds, controller);
  EXPECT_NEAR(m.update(unseen(0.0)).voltages_v[kSurgeChannel], 2.65, 1e-9);
  EXPECT_NEAR(m.update(unseen(4.0)).voltages_v[kSurgeChannel], 2.85, 1e-9);
  // A faint candidate (not detected, F below detect_fitness): the creep stops.
  MarkerObservation faint = unseen(4.5);
  faint.fitness = 0.32;
  DockingCommand c = m.update(faint);
  EXPECT_EQ(c.state, DockingState::kSearch);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.5);
  EXPECT_DOUBLE_EQ(m.update(unseen(5.4)).voltages_v[kSurgeChannel], 2.5);  // within the hold
  // After the hold the creep restarts at its base and ramps again 2 s later.
  EXPECT_NEAR(m.update(unseen(5.6)).voltages_v[kSurgeChannel], 2.65, 1e-9);
  EXPECT_NEAR(m.update(unseen(8.5)).voltages_v[kSurgeChannel], 2.65 + 0.1 * 1.0, 1e-9);
  // A fitness below the brake threshold does not brake.
  MarkerObservation noise = unseen(8.6);
  noise.fitness = 0.2;
  EXPECT_GT(m.update(noise).voltages_v[kSurgeChannel], 2.7);
  // Without the brake a candidate changes nothing.
  thresholds.search_brake_fitness = 0;
  DockingStateMachine plain(thresholds, controller);
  plain.update(unseen(0.0));
  faint.time_s = 1.0;
  EXPECT_NEAR(plain.update(faint).voltages_v[kSurgeChannel], 2.65, 1e-9);
}

TEST_F(DockingStateMachineTest, ACandidateTurnsTheSearchTowardItAndClosesInUntilNear) {
  thresholds.search_heading_hold_v_per_rad = 2.0;
  thresholds.search_sweep = 0.4;
  thresholds.search_sweep_period_s = 4.0;
  thresholds.has_search_heading = true;
  thresholds.search_heading = 0.0;
  thresholds.search_surge_offset_v = 0.15;
  thresholds.search_brake_fitness = 0.3;
  thresholds.search_candidate_fitness = 0.15;
  thresholds.search_candidate_hold_s = 2.0;
  thresholds.search_candidate_surge_v = 0.3;
  thresholds.search_candidate_close_mm = 100;
  thresholds.tracker.camera_x_mm = 250;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.1;
  m.update(unseen(0.0), &nav);
  // A rim-confirmed detection below detect_fitness at x 750, y 300 (to the right) from the
  // camera: bearing atan2(300, 750 + 250) from the vehicle origin; the sweep is suspended,
  // the surge drives at 0.3 V overriding the brake (F 0.35 >= 0.3).
  const double bearing = std::atan2(300.0, 1000.0);
  DockingCommand c = m.update(seen(1.0, 750, 300, -20, 0, 0.35), &nav);
  EXPECT_EQ(c.state, DockingState::kSearch);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 + 2.0 * bearing, 1e-9);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], 2.8, 1e-9);
  // Still steering toward that heading 1.9 s later with nothing seen; the sweep (which at
  // t = 2.9 s would want -0.4 rad) is not followed.
  nav.heading = 0.1 + bearing - 0.05;
  c = m.update(unseen(2.9), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 + 2.0 * 0.05, 1e-9);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], 2.8, 1e-9);
  // After the hold: back to the sweep and the creep.
  c = m.update(unseen(3.1), &nav);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], 2.65, 1e-9);
  EXPECT_LT(c.voltages_v[kYawChannel], 2.5);
  // A candidate within servo x + 100 mm: steer, but no surge.
  nav.heading = 0.0;
  c = m.update(seen(3.2, 690, 0, -20, 0, 0.2), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5, 1e-9);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.5);
  // Not detected by the estimator, or below search_candidate_fitness: no candidate.
  DockingStateMachine n(thresholds, controller);
  n.update(unseen(0.0), &nav);
  MarkerObservation faint = seen(0.5, 750, 300, -20, 0, 0.35);
  faint.detected = false;
  EXPECT_NEAR(n.update(faint, &nav).voltages_v[kYawChannel], 2.5 + 2.0 * 0.4 * std::sin(M_PI / 4),
              1e-9);
  EXPECT_NEAR(n.update(seen(1.6, 750, 300, -20, 0, 0.1), &nav).voltages_v[kSurgeChannel], 2.65,
              1e-9);
}

TEST_F(DockingStateMachineTest, FacingGatedCreepRampsOnlyWhileTheHeadingFacesTheDock) {
  thresholds.search_surge_offset_v = 0.15;
  thresholds.search_creep_s = 20;
  thresholds.search_creep_ramp_after_s = 0;
  thresholds.search_creep_ramp_v_per_s = 0.1;
  thresholds.search_creep_max_v = 0.6;
  thresholds.search_heading_hold_v_per_rad = 2.0;
  thresholds.has_search_heading = true;
  thresholds.search_heading = 0.0;
  thresholds.search_creep_facing = 10 * M_PI / 180;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.05;  // 2.9 deg: facing
  m.update(unseen(0.0), &nav);
  EXPECT_NEAR(m.update(unseen(2.0), &nav).voltages_v[kSurgeChannel], 2.5 + 0.35, 1e-9);
  nav.heading = -0.3;  // 17 deg away: the base creep only
  EXPECT_NEAR(m.update(unseen(3.0), &nav).voltages_v[kSurgeChannel], 2.65, 1e-9);
  nav.heading = 0.1;  // facing again: the ramp's value, which kept growing
  EXPECT_NEAR(m.update(unseen(4.0), &nav).voltages_v[kSurgeChannel], 2.5 + 0.55, 1e-9);
}

TEST_F(DockingStateMachineTest, SearchSweepsTheHeadingAroundItsStart) {
  thresholds.search_heading_hold_v_per_rad = 2.0;
  thresholds.search_sweep = 0.5;
  thresholds.search_sweep_period_s = 4.0;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.2;
  EXPECT_DOUBLE_EQ(m.update(unseen(0.0), &nav).voltages_v[kYawChannel], 2.5);
  // A quarter period later the wanted heading is 0.2 + 0.5: turn right.
  EXPECT_NEAR(m.update(unseen(1.0), &nav).voltages_v[kYawChannel], 2.5 + 2.0 * 0.5, 1e-9);
  EXPECT_NEAR(m.update(unseen(3.0), &nav).voltages_v[kYawChannel], 2.5 - 2.0 * 0.5, 1e-9);
}

TEST_F(DockingStateMachineTest, SweepAfterCreepLooksAheadDuringTheFirstCreepOnly) {
  thresholds.search_heading_hold_v_per_rad = 2.0;
  thresholds.search_sweep = 0.5;
  thresholds.search_sweep_period_s = 4.0;
  thresholds.search_surge_offset_v = 0.4;
  thresholds.search_creep_s = 10.0;
  thresholds.has_search_heading = true;
  thresholds.search_heading = 0.0;
  thresholds.search_sweep_after_creep = true;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.1;
  // Creeping: the heading hold alone (the sweep would want +0.5 at t = 1 s).
  EXPECT_NEAR(m.update(unseen(0.0), &nav).voltages_v[kYawChannel], 2.5 - 2.0 * 0.1, 1e-9);
  DockingCommand c = m.update(unseen(1.0), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 - 2.0 * 0.1, 1e-9);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], 2.9, 1e-9);
  // The creep window over: the sweep from phase 0, a quarter period later +0.5.
  EXPECT_NEAR(m.update(unseen(10.0), &nav).voltages_v[kYawChannel], 2.5 - 2.0 * 0.1, 1e-9);
  c = m.update(unseen(11.0), &nav);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 + 2.0 * 0.4, 1e-9);
  EXPECT_DOUBLE_EQ(c.voltages_v[kSurgeChannel], 2.5);
  // Seen early, then lost: the next Search sweeps at once (from entering it).
  DockingStateMachine n(thresholds, controller);
  n.update(unseen(0.0), &nav);
  n.update(seen(0.5, 700, 15, -20), &nav);
  double t_lost = 0.5;
  for (int k = 0; k < thresholds.missed_periods_to_lose; ++k)
    n.update(unseen(t_lost += kPeriod), &nav);
  ASSERT_EQ(n.state(), DockingState::kLostTarget);
  t_lost += thresholds.lost_hold_s + kPeriod;
  ASSERT_EQ(n.update(unseen(t_lost), &nav).state, DockingState::kSearch);
  nav.heading = 0.0;
  EXPECT_NEAR(n.update(unseen(t_lost + 1.0), &nav).voltages_v[kYawChannel], 2.5 + 2.0 * 0.5, 1e-6);
}

TEST_F(DockingStateMachineTest, SearchHoldsAndSweepsAroundTheGivenHeadingNotTheStartOne) {
  thresholds.search_heading_hold_v_per_rad = 2.0;
  thresholds.search_sweep = 0.5;
  thresholds.search_sweep_period_s = 4.0;
  thresholds.has_search_heading = true;
  thresholds.search_heading = -0.1;
  DockingStateMachine m(thresholds, controller);
  NavigationReading nav;
  nav.has_heading = true;
  nav.heading = 0.3;  // arrived 0.4 rad right of the dock's heading: turn left
  EXPECT_NEAR(m.update(unseen(0.0), &nav).voltages_v[kYawChannel], 2.5 - 2.0 * 0.4, 1e-9);
  // A quarter period later the wanted heading is -0.1 + 0.5.
  EXPECT_NEAR(m.update(unseen(1.0), &nav).voltages_v[kYawChannel], 2.5 + 2.0 * 0.1, 1e-9);
  // After a loss the search holds the same heading again, not the one it was lost at.
  m.update(seen(1.1, 700, 15, -20), &nav);
  double t_lost = 1.1;
  for (int k = 0; k < thresholds.missed_periods_to_lose; ++k)
    m.update(unseen(t_lost += kPeriod), &nav);
  ASSERT_EQ(m.state(), DockingState::kLostTarget);
  t_lost += thresholds.lost_hold_s + kPeriod;
  nav.heading = 0.5;
  const DockingCommand c = m.update(unseen(t_lost), &nav);
  ASSERT_EQ(c.state, DockingState::kSearch);
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 - 2.0 * 0.6, 1e-9);
}

TEST_F(DockingStateMachineTest, IntegralTermAccumulatesWhileTrackingAndHoldsWhenLost) {
  controller.integral_gains.y_v_per_mm_s = -0.003;
  controller.integral_limit_v = 0.2;
  controller.integral_band_mm = 100;
  DockingStateMachine m(thresholds, controller);
  // y 35 mm right of the servo y (15): the P term alone is -0.01 * -20 = +0.2 V of sway.
  DockingCommand c = feed(m, seen(t, 600, 35, -20));
  ASSERT_EQ(c.state, DockingState::kVisualServoing);
  const double p_only = c.voltages_v[kSwayChannel];
  c = feed(m, seen(t, 600, 35, -20));
  EXPECT_NEAR(c.voltages_v[kSwayChannel], p_only + 0.003 * 20 * kPeriod, 1e-9);
  for (int k = 0; k < 200; ++k) c = feed(m, seen(t, 600, 35, -20));
  EXPECT_NEAR(c.voltages_v[kSwayChannel], p_only + 0.2, 1e-9);  // clamped at the limit
  // Lost: the P term is gone, the integral offset stays.
  for (int k = 0; k < thresholds.missed_periods_to_lose; ++k) c = feed(m, unseen(t));
  ASSERT_EQ(c.state, DockingState::kLostTarget);
  EXPECT_NEAR(c.voltages_v[kSwayChannel], 2.5 + 0.2, 1e-9);
  // Outside the band the axis does not integrate.
  DockingStateMachine n(thresholds, controller);
  feed(n, seen(t, 600, 200, -20));
  c = feed(n, seen(t, 600, 200, -20));
  EXPECT_NEAR(c.voltages_v[kSwayChannel], 2.5 + 0.01 * 185, 1e-9);
}

TEST_F(DockingStateMachineTest, TiltedPositionUpdatesKeepTheTargetWhenAsked) {
  thresholds.tracker.enabled = true;
  thresholds.tracker.max_tilt = 20 * M_PI / 180;
  // The marker seen rolled by 65 deg about the vehicle's x axis: a tilted, wrong pose.
  MarkerObservation tilted = seen(0, 600, 15, -20);
  const RelativePoseAxes axes;
  tilted.T_left_marker.linear() =
      axes.R_vehicle_left.transpose() *
      Eigen::AngleAxisd(65 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      axes.R_marker_dock.transpose();
  for (const bool position_only : {false, true}) {
    thresholds.tracker.tilted_position_only = position_only;
    DockingStateMachine m(thresholds, controller);
    t = 0;
    for (int k = 0; k < thresholds.tracker.confirm_updates; ++k) feed(m, seen(t, 600, 15, -20));
    ASSERT_EQ(m.state(), DockingState::kVisualServoing);
    DockingCommand c;
    for (int k = 0; k < 3 * thresholds.missed_periods_to_lose; ++k) {
      tilted.time_s = t;
      c = feed(m, tilted);
    }
    if (position_only) {
      EXPECT_NE(c.state, DockingState::kLostTarget);
      EXPECT_EQ(c.track, TrackUpdate::kPosition);
      EXPECT_TRUE(c.has_measurement);
    } else {
      EXPECT_EQ(c.state, DockingState::kLostTarget);
    }
  }
}

TEST_F(DockingStateMachineTest, ServoRampMovesTheXSetpointFromTheEstimateAtItsSpeed) {
  thresholds.servo_ramp_mm_s = 60;
  DockingStateMachine m(thresholds, controller);
  DockingCommand c = feed(m, seen(t, 900, 15, -20));
  ASSERT_EQ(c.state, DockingState::kVisualServoing);
  EXPECT_NEAR(c.setpoint.x, 900, 1e-9);
  for (int k = 1; k <= 30; ++k) c = feed(m, seen(t, 900, 15, -20));
  EXPECT_NEAR(c.setpoint.x, 900 - 60, 1e-6);  // one second later
  // Aligned in y, z and yaw but far in x: no approach yet, even with the setpoint near.
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  for (int k = 0; k < 200; ++k) c = feed(m, seen(t, 700, 15, -20));
  EXPECT_NEAR(c.setpoint.x, 600, 1e-9);  // reaches and stays at servo x
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
}

TEST_F(DockingStateMachineTest, AbortsAtTimeoutFromAnyState) {
  thresholds.timeout_s = 1.0;
  for (int scenario = 0; scenario < 3; ++scenario) {
    DockingStateMachine m(thresholds, controller);
    t = 5.0;  // the clock need not start at zero
    while (t < 5.0 + 1.0 - 1e-6) {
      const MarkerObservation o = scenario == 0   ? unseen(t)
                                  : scenario == 1 ? seen(t, 900, 200, 0)
                                                  : seen(t, 600, 15, -20);
      ASSERT_NE(feed(m, o).state, DockingState::kAborted);
    }
    const DockingCommand c = feed(m, seen(t, 600, 15, -20));
    EXPECT_EQ(c.state, DockingState::kAborted) << scenario;
    for (double v : c.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
    EXPECT_TRUE(m.finished());
  }
}

TEST_F(DockingStateMachineTest, EstimateRateIsFilteredAndRestartsAfterAMiss) {
  controller.rate_filter_time_s = 0.0;  // raw differences
  DockingStateMachine m(thresholds, controller);
  EXPECT_DOUBLE_EQ(feed(m, seen(t, 700, 100, 0)).rate.x, 0.0);  // first detection
  EXPECT_NEAR(feed(m, seen(t, 690, 100, 0)).rate.x, -10 * 30.0, 1e-6);
  feed(m, unseen(t));
  EXPECT_DOUBLE_EQ(feed(m, seen(t, 600, 100, 0)).rate.x, 0.0);  // no jump across the gap
  // With a time constant the rate follows a step in velocity gradually.
  controller.rate_filter_time_s = 0.1;
  DockingStateMachine f(thresholds, controller);
  feed(f, seen(t, 700, 100, 0));
  const double first = feed(f, seen(t, 690, 100, 0)).rate.x;
  const double a = kPeriod / (0.1 + kPeriod);
  EXPECT_NEAR(first, a * -300.0, 1e-6);
}

TEST_F(DockingStateMachineTest, TrackerNeedsConsistentDetectionsBeforeServoing) {
  thresholds.tracker.enabled = true;  // confirm_updates 3
  DockingStateMachine m(thresholds, controller);
  EXPECT_EQ(feed(m, seen(t, 800, 20, -10)).state, DockingState::kSearch);
  EXPECT_EQ(feed(m, seen(t, 800, 20, -10)).state, DockingState::kSearch);
  const DockingCommand c = feed(m, seen(t, 800, 20, -10));
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  EXPECT_EQ(c.track, TrackUpdate::kAccepted);
  EXPECT_NEAR(c.measured.x, 800, 1e-6);
}

TEST_F(DockingStateMachineTest, TrackerRejectsAFlippedYawAndControlsOnThePrediction) {
  thresholds.tracker.enabled = true;
  controller.derivative_gains = DerivativeGains{};  // pure P: the command is the pose error
  DockingStateMachine m(thresholds, controller);
  for (int k = 0; k < 6; ++k) feed(m, seen(t, 700, 15, -20, 0.02));
  ASSERT_EQ(m.state(), DockingState::kVisualServoing);
  const DockingCommand c = feed(m, seen(t, 700, 15, -20, 183 * M_PI / 180));
  EXPECT_EQ(c.track, TrackUpdate::kRejected);
  EXPECT_TRUE(c.gated);
  EXPECT_TRUE(c.coasting);
  EXPECT_FALSE(c.has_measurement);
  EXPECT_EQ(c.state, DockingState::kVisualServoing);
  // The yaw command is the one for the tracked 0.02 rad, not a full-scale turn.
  EXPECT_NEAR(c.voltages_v[kYawChannel], 2.5 + controller.gains.yaw_v * (0 - std::sin(0.01)), 0.01);
  EXPECT_NEAR(c.voltages_v[kSurgeChannel], 2.5 + controller.gains.x_v_per_mm * (600 - 700), 0.01);
  // Coasting still counts toward losing the target: neutral thrust once lost.
  DockingCommand last;
  for (int k = 1; k < thresholds.missed_periods_to_lose; ++k) last = feed(m, unseen(t));
  EXPECT_EQ(last.state, DockingState::kLostTarget);
  for (double v : last.voltages_v) EXPECT_DOUBLE_EQ(v, 2.5);
  // The track restarted: re-acquisition needs fresh consistent detections.
  EXPECT_EQ(feed(m, seen(t, 650, 15, -20)).state, DockingState::kLostTarget);
  feed(m, seen(t, 650, 15, -20));
  EXPECT_EQ(feed(m, seen(t, 650, 15, -20)).state, DockingState::kVisualServoing);
}

TEST_F(DockingStateMachineTest, DepthHoldKeepsTheLastSeenDepthWhileSearching) {
  thresholds.depth_hold_v_per_mm = 0.01;
  DockingStateMachine m(thresholds, controller);
  NavigationReading depth;
  depth.has_depth = true;
  depth.depth_mm = 1000;
  // Searching from the start: holds the first reading.
  DockingCommand c = m.update(unseen(t), &depth);
  EXPECT_DOUBLE_EQ(c.voltages_v[kHeaveChannel], 2.5);
  t += kPeriod;
  depth.depth_mm = 1030;  // sank 30 mm: push up (heave below neutral)
  c = m.update(unseen(t), &depth);
  EXPECT_NEAR(c.voltages_v[kHeaveChannel], 2.5 - 0.3, 1e-9);
  t += kPeriod;
  // Seen at 1010 mm, then lost: holds 1010 mm.
  depth.depth_mm = 1010;
  c = m.update(seen(t, 700, 15, -20), &depth);
  ASSERT_EQ(c.state, DockingState::kVisualServoing);
  t += kPeriod;
  depth.depth_mm = 990;
  for (int k = 0; k < thresholds.missed_periods_to_lose; ++k) {
    c = m.update(unseen(t), &depth);
    t += kPeriod;
  }
  ASSERT_EQ(c.state, DockingState::kLostTarget);
  c = m.update(unseen(t), &depth);
  EXPECT_NEAR(c.voltages_v[kHeaveChannel], 2.5 + 0.2, 1e-9);
  // Without a depth reading the heave channel stays neutral.
  t += kPeriod;
  c = m.update(unseen(t));
  EXPECT_DOUBLE_EQ(c.voltages_v[kHeaveChannel], 2.5);
}

TEST(DockingStateName, NamesEveryState) {
  EXPECT_STREQ(dockingStateName(DockingState::kSearch), "Search");
  EXPECT_STREQ(dockingStateName(DockingState::kVisualServoing), "VisualServoing");
  EXPECT_STREQ(dockingStateName(DockingState::kDockingApproach), "DockingApproach");
  EXPECT_STREQ(dockingStateName(DockingState::kDocked), "Docked");
  EXPECT_STREQ(dockingStateName(DockingState::kLostTarget), "LostTarget");
  EXPECT_STREQ(dockingStateName(DockingState::kAborted), "Aborted");
}

}  // namespace
}  // namespace vdock
