#include "control/relative_pose_tracker.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

constexpr double kTrackerPeriod = 1.0 / 30;
constexpr double kDeg = M_PI / 180;

RelativePoseTrackerConfig enabledConfig() {
  RelativePoseTrackerConfig c;
  c.enabled = true;
  return c;
}

RelativePose poseAt(double x, double y, double z, double yaw) {
  RelativePose p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.yaw = yaw;
  return p;
}

TEST(RelativePoseTracker, ConfirmsOnlyAfterConsecutiveConsistentMeasurements) {
  RelativePoseTracker tracker(enabledConfig());  // confirm_updates = 3
  const RelativePose m = poseAt(800, 10, -20, 0.05);
  EXPECT_EQ(tracker.update(0 * kTrackerPeriod, &m, 0), TrackUpdate::kTentative);
  EXPECT_EQ(tracker.update(1 * kTrackerPeriod, &m, 0), TrackUpdate::kTentative);
  EXPECT_FALSE(tracker.confirmed());
  EXPECT_EQ(tracker.update(2 * kTrackerPeriod, &m, 0), TrackUpdate::kAccepted);
  EXPECT_TRUE(tracker.confirmed());
  EXPECT_NEAR(tracker.pose().x, 800, 1e-6);
  EXPECT_NEAR(tracker.pose().eps3, std::sin(0.025), 1e-9);
}

TEST(RelativePoseTracker, AMissedPeriodRestartsATentativeTrack) {
  RelativePoseTracker tracker(enabledConfig());
  const RelativePose m = poseAt(800, 10, -20, 0.05);
  tracker.update(0, &m, 0);
  tracker.update(kTrackerPeriod, &m, 0);
  EXPECT_EQ(tracker.update(2 * kTrackerPeriod, nullptr, 0), TrackUpdate::kNone);
  EXPECT_EQ(tracker.update(3 * kTrackerPeriod, &m, 0), TrackUpdate::kTentative);
  EXPECT_FALSE(tracker.confirmed());
}

TEST(RelativePoseTracker, RejectsAFlippedYawAndCoastsOnTheTrack) {
  RelativePoseTracker tracker(enabledConfig());
  int k = 0;
  for (; k < 10; ++k) {
    const RelativePose m = poseAt(850 - 5.0 * k, 12, -18, -5 * kDeg);
    tracker.update(k * kTrackerPeriod, &m, 0);
  }
  ASSERT_TRUE(tracker.confirmed());
  // The flipped solutions seen in the 40 FTU logs: position right, yaw 126 or 183 deg.
  for (double yaw_deg : {126.0, 183.0}) {
    const RelativePose flipped = poseAt(850 - 5.0 * k, 12, -18, yaw_deg * kDeg);
    EXPECT_EQ(tracker.update(k * kTrackerPeriod, &flipped, 0), TrackUpdate::kRejected) << yaw_deg;
    ++k;
  }
  // A 120 mm jump in depth at 800 mm is as far outside the gate.
  const RelativePose jump = poseAt(680, 12, -18, -5 * kDeg);
  EXPECT_EQ(tracker.update(k * kTrackerPeriod, &jump, 0), TrackUpdate::kRejected);
  // The track kept moving at the measured approach speed (-150 mm/s) and yaw.
  EXPECT_NEAR(tracker.pose().x, 850 - 5.0 * k, 3.0);
  EXPECT_NEAR(tracker.rate().x, -150, 20);
  EXPECT_NEAR(tracker.pose().yaw, -5 * kDeg, 1 * kDeg);
}

TEST(RelativePoseTracker, ConsistentRejectedMeasurementsReplaceTheTrack) {
  RelativePoseTrackerConfig config = enabledConfig();
  config.reinit_after_rejects = 4;
  RelativePoseTracker tracker(config);
  int k = 0;
  for (; k < 8; ++k) {
    const RelativePose stale = poseAt(700, 0, 0, 0);
    tracker.update(k * kTrackerPeriod, &stale, 0);
  }
  // The target is really 150 mm to the side, seen consistently from now on.
  const RelativePose real = poseAt(700, 150, 0, 0);
  for (int i = 0; i < 3; ++i, ++k)
    EXPECT_EQ(tracker.update(k * kTrackerPeriod, &real, 0), TrackUpdate::kRejected) << i;
  EXPECT_EQ(tracker.update(k * kTrackerPeriod, &real, 0), TrackUpdate::kReplaced);
  EXPECT_NEAR(tracker.pose().y, 150, 1e-6);
  ++k;
  EXPECT_EQ(tracker.update(k * kTrackerPeriod, &real, 0), TrackUpdate::kAccepted);
}

TEST(RelativePoseTracker, TiltedPosesAreRejectedWhenATiltLimitIsSet) {
  RelativePoseTrackerConfig config = enabledConfig();
  config.max_tilt = 20 * kDeg;
  RelativePoseTracker tracker(config);
  const RelativePose m = poseAt(600, 0, 0, 0);
  EXPECT_EQ(tracker.update(0, &m, 35 * kDeg), TrackUpdate::kNone);
  for (int k = 0; k < 3; ++k) tracker.update(k * kTrackerPeriod, &m, 5 * kDeg);
  ASSERT_TRUE(tracker.confirmed());
  EXPECT_EQ(tracker.update(3 * kTrackerPeriod, &m, 35 * kDeg), TrackUpdate::kRejected);
}

TEST(RelativePoseTracker, TiltedPosesUpdateOnlyThePositionWhenAsked) {
  RelativePoseTrackerConfig config = enabledConfig();
  config.max_tilt = 20 * kDeg;
  config.tilted_position_only = true;
  RelativePoseTracker tracker(config);
  const RelativePose m = poseAt(600, 0, 0, 0);
  // Never starts or confirms a track.
  EXPECT_EQ(tracker.update(0, &m, 35 * kDeg), TrackUpdate::kNone);
  for (int k = 0; k < 3; ++k) tracker.update(k * kTrackerPeriod, &m, 5 * kDeg);
  ASSERT_TRUE(tracker.confirmed());
  // A tilted pose 10 mm nearer with a yaw 40 deg off: its position is taken, its yaw not.
  int k = 3;
  const RelativePose tilted = poseAt(590, 0, 0, 40 * kDeg);
  for (; k < 33; ++k)
    ASSERT_EQ(tracker.update(k * kTrackerPeriod, &tilted, 65 * kDeg), TrackUpdate::kPosition) << k;
  EXPECT_NEAR(tracker.pose().x, 590, 2.0);
  EXPECT_NEAR(tracker.pose().yaw, 0, 1e-6);
  // A tilted pose whose position jumped is still rejected.
  const RelativePose far = poseAt(800, 0, 0, 0);
  EXPECT_EQ(tracker.update(k * kTrackerPeriod, &far, 65 * kDeg), TrackUpdate::kRejected);
}

TEST(RelativePoseTracker, FilteringReducesNoiseAndFollowsAConstantVelocity) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> noise(0.0, 1.0);
  const RelativePoseTrackerConfig config = enabledConfig();
  RelativePoseTracker tracker(config);
  double sum_raw2 = 0, sum_filtered2 = 0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * kTrackerPeriod;
    const double x_true = 900 - 60 * t;  // 60 mm/s toward the marker
    const double y_true = 20 + 10 * std::sin(0.5 * t);
    const double s = x_true / config.reference_range_mm;
    RelativePose m;
    m.x = x_true + config.sigma_x_mm * s * s * noise(rng);
    m.y = y_true + config.sigma_y_mm * s * noise(rng);
    m.z = -20 + config.sigma_z_mm * s * noise(rng);
    m.yaw = 0.02 + config.sigma_yaw * s * noise(rng);
    ASSERT_NE(tracker.update(t, &m, 0), TrackUpdate::kRejected) << k;
    if (k >= 60) {
      sum_raw2 += (m.x - x_true) * (m.x - x_true);
      sum_filtered2 += (tracker.pose().x - x_true) * (tracker.pose().x - x_true);
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(sum_filtered2 / n), 0.75 * std::sqrt(sum_raw2 / n))
      << "raw " << std::sqrt(sum_raw2 / n);
  EXPECT_NEAR(tracker.rate().x, -60, 15);
}

// The vehicle turns in place at 40 deg/s, 700 mm from a marker with the camera 250 mm
// ahead of its origin: the marker sweeps sideways at ~0.7 m/s in the camera's axes.
TEST(RelativePoseTracker, AHeadingStabilisesTheTrackDuringATurn) {
  RelativePoseTrackerConfig config = enabledConfig();
  config.camera_x_mm = 250;
  config.sigma_y_mm = 2;  // clear water
  config.sigma_yaw = 2 * kDeg;
  const double rate = 40 * kDeg;
  const Eigen::Vector2d p_world_marker(950, 0);  // from the vehicle origin at heading 0
  auto measured = [&](double heading) {
    const double c = std::cos(heading), s = std::sin(heading);
    // Marker in vehicle axes from the origin, then from the camera.
    const double hx = c * p_world_marker.x() + s * p_world_marker.y();
    const double hy = -s * p_world_marker.x() + c * p_world_marker.y();
    return poseAt(hx - 250, hy, -20, 0.1 - heading);
  };
  RelativePoseTracker with_heading(config), without(config);
  int rejected_with = 0, rejected_without = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = k * kTrackerPeriod;
    // Still for 10 periods, then turning.
    const double heading = k < 10 ? 0.0 : rate * (t - 10 * kTrackerPeriod);
    NavigationReading nav;
    nav.has_heading = true;
    nav.heading = heading;
    nav.yaw_rate_radps = k < 10 ? 0.0 : rate;
    const RelativePose m = measured(heading);
    rejected_with += with_heading.update(t, &m, 0, &nav) == TrackUpdate::kRejected;
    rejected_without += without.update(t, &m, 0) == TrackUpdate::kRejected;
    if (k == 19) {
      EXPECT_NEAR(with_heading.pose().y, m.y, 0.5);
      EXPECT_NEAR(with_heading.pose().yaw, m.yaw, 1e-3);
      // The translation rate is zero (the vehicle only turns); the yaw rate is the gyro's.
      EXPECT_NEAR(with_heading.rate().y, 0, 5);
      EXPECT_NEAR(with_heading.rate().yaw, -rate, 0.02);
    }
  }
  EXPECT_EQ(rejected_with, 0);
  // Without the heading the same sweep is an acceleration far beyond the process noise.
  EXPECT_GT(rejected_without, 0);
}

}  // namespace
}  // namespace vdock
