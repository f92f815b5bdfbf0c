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

}  // namespace
}  // namespace vdock::experiment
