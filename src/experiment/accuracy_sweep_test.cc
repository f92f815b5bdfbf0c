#include "experiment/accuracy_sweep.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vdock::experiment {
namespace {

TEST(AccuracySweep, PosesAreSeededAndInsideTheRanges) {
  AccuracySweepOptions o;
  o.poses = 50;
  const auto a = sweepPoses(o), b = sweepPoses(o);
  ASSERT_EQ(a.size(), 50u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].isApprox(b[i]));
    const Eigen::Vector3d t = a[i].translation();
    EXPECT_GE(t.z(), 400);
    EXPECT_LE(t.z(), 900);
    EXPECT_LE(std::abs(t.x() - 60), 100);
    EXPECT_LE(std::abs(t.y()), 50);
  }
  o.seed = 2;
  EXPECT_FALSE(sweepPoses(o)[0].isApprox(a[0]));
}

TEST(AccuracySweep, SummaryCountsOnlyDetectionsWithinTheLimit) {
  std::vector<AccuracyRow> rows;
  for (int i = 0; i < 4; ++i) {
    AccuracyRow r;
    r.method = "rmga";
    r.lighting = "day";
    r.ftu = 20;
    r.leds = true;
    r.reported = true;
    r.position_error_mm = i == 3 ? 50.0 : 1.0 + i;  // the last is a wrong pose
    r.detected = r.position_error_mm < 20.0;
    r.rotation_error_deg = 0.5;
    rows.push_back(r);
  }
  const auto s = summarise(rows);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].frames, 4);
  EXPECT_DOUBLE_EQ(s[0].detection_rate, 0.75);
  EXPECT_DOUBLE_EQ(s[0].position_error_mm_median, 2.0);
  EXPECT_NEAR(s[0].position_error_mm_p95, 2.9, 1e-9);
  const auto none = summarise(rows, [](const AccuracyRow& r) { return r.ftu > 30; });
  EXPECT_TRUE(none.empty());
}

TEST(AccuracySweep, ScoreEstimateDetectsOnlyReportedPosesWithinTheLimit) {
  const Eigen::Isometry3d truth =
      Eigen::Translation3d(40, -10, 600) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY());
  PoseEstimate e;
  e.T_left_marker = truth;
  e.T_left_marker.translation() += Eigen::Vector3d(3, 4, 0);  // 5 mm off
  e.detected = true;
  AccuracyRow r;
  scoreEstimate(e, truth, 20.0, &r);
  EXPECT_TRUE(r.reported);
  EXPECT_TRUE(r.detected);
  EXPECT_NEAR(r.position_error_mm, 5.0, 1e-9);
  EXPECT_NEAR(r.rotation_error_deg, 0.0, 1e-9);
  e.T_left_marker.translation() = truth.translation() + Eigen::Vector3d(0, 0, 25);
  scoreEstimate(e, truth, 20.0, &r);
  EXPECT_TRUE(r.reported);
  EXPECT_FALSE(r.detected);  // a wrong report: counted by false_detection_rate, not detected
  e.T_left_marker = truth;
  e.detected = false;
  e.reason = "test";
  scoreEstimate(e, truth, 20.0, &r);
  EXPECT_FALSE(r.reported);
  EXPECT_FALSE(r.detected);  // right but not reported
  EXPECT_EQ(r.reason, "test");
}

// A tiny real sweep (10 FTU by day, LEDs on, two poses): the rows come from the renderer
// and the estimators, the gate from the true poses.
TEST(AccuracySweep, TinySweepScoresEveryMethodAgainstTheTruePoses) {
  AccuracySweepOptions o;
  o.ftu = {10};
  o.lux = {1280};
  o.leds = {true};
  o.poses = 2;
  const std::vector<AccuracyRow> rows = runAccuracySweep(o);
  const auto poses = sweepPoses(o);
  int rmga = 0;
  for (const AccuracyRow& r : rows) {
    EXPECT_EQ(r.detected, r.reported && r.position_error_mm < o.detection_limit_mm) << r.method;
    const Eigen::Isometry3d& t = poses[static_cast<size_t>(r.pose_index)];
    EXPECT_TRUE(r.T_left_marker_truth.isApprox(t)) << r.method << " pose " << r.pose_index;
    EXPECT_NEAR(r.position_error_mm,
                (r.T_left_marker_estimate.translation() - t.translation()).norm(), 1e-9);
    if (r.method == "rmga") rmga += r.detected;
  }
  EXPECT_EQ(rmga, 2);  // vdock's own renders at 10 FTU: the sweep detects every pose
  const auto s = summarise(rows);
  ASSERT_FALSE(s.empty());
  for (const auto& row : s) EXPECT_EQ(row.frames, 2) << row.method;
}

}  // namespace
}  // namespace vdock::experiment
