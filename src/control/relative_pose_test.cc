#include "control/relative_pose.h"

#include <cmath>

#include <gtest/gtest.h>

#include "control/seed_p_controller.h"

namespace vdock {
namespace {

TEST(RelativePose, SquareViewMapsCameraAxesToDepthHorizontalVertical) {
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  T_left_marker.translation() = Eigen::Vector3d(12.0, -30.0, 610.0);  // right, up, ahead
  const RelativePose p = relativePoseFromMarker(T_left_marker);
  EXPECT_DOUBLE_EQ(p.x, 610.0);
  EXPECT_DOUBLE_EQ(p.y, 12.0);
  EXPECT_DOUBLE_EQ(p.z, -30.0);
  EXPECT_NEAR(p.yaw, 0.0, 1e-12);
  EXPECT_NEAR(p.eps3, 0.0, 1e-12);
}

TEST(RelativePose, MarkerTurnedRightAboutCameraYGivesPositiveYawAndEps3) {
  // The marker's z axis (into the box) turned toward camera +x (right), about camera y (down).
  const double angle = 0.2;
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  T_left_marker.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_GT((T_left_marker.linear() * Eigen::Vector3d::UnitZ()).x(), 0.0);
  T_left_marker.translation() = Eigen::Vector3d(0, 0, 600);
  const RelativePose p = relativePoseFromMarker(T_left_marker);
  EXPECT_NEAR(p.yaw, angle, 1e-12);
  EXPECT_NEAR(p.eps3, std::sin(angle / 2), 1e-12);
}

TEST(RelativePose, CameraMountingIsConfiguration) {
  // A camera mounted looking along vehicle x but rolled upside down (image x = vehicle -y).
  RelativePoseAxes axes;
  axes.R_vehicle_left << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  T_left_marker.linear() = axes.R_vehicle_left.transpose() * axes.R_marker_dock.transpose();
  T_left_marker.translation() = Eigen::Vector3d(10, 20, 500);
  const RelativePose p = relativePoseFromMarker(T_left_marker, axes);
  EXPECT_DOUBLE_EQ(p.x, 500);
  EXPECT_DOUBLE_EQ(p.y, -10);
  EXPECT_DOUBLE_EQ(p.z, -20);
  EXPECT_NEAR(p.yaw, 0.0, 1e-12);
}

TEST(SeedPController, VoltagesFollowSeedEquationsOneToFour) {
  SeedPControllerConfig config;
  config.gains = {-0.004, -3.0, -0.01, -0.02};
  RelativePose measured;
  measured.x = 700;
  measured.y = 45;
  measured.z = -60;
  measured.eps3 = 0.05;
  const ServoSetpoint desired{600, 15, -20, 0};
  const ThrusterVoltages v = seedPControl(measured, desired, config);
  EXPECT_NEAR(v[kSurgeChannel], -0.004 * (600 - 700) + 2.5, 1e-12);  // (1) 2.9 V
  EXPECT_NEAR(v[kYawChannel], -3.0 * (0 - 0.05) + 2.5, 1e-12);       // (2) 2.65 V
  EXPECT_NEAR(v[kHeaveChannel], -0.01 * (-20 - -60) + 2.5, 1e-12);   // (3) 2.1 V
  EXPECT_NEAR(v[kSwayChannel], -0.02 * (15 - 45) + 2.5, 1e-12);      // (4) 3.1 V
}

TEST(SeedPController, YawAngleMeasureUsesRadiansAndDesiredYaw) {
  SeedPControllerConfig config;
  config.yaw_measure = YawMeasure::kYawAngle;
  config.gains.yaw_v = -2.0;
  RelativePose measured;
  measured.yaw = 0.1;
  measured.eps3 = 99;  // must be ignored
  ServoSetpoint desired;
  desired.yaw = 0.3;
  EXPECT_NEAR(seedPControl(measured, desired, config)[kYawChannel], -2.0 * 0.2 + 2.5, 1e-12);
  // eps3 measure with a non-zero desired yaw: eps3_d = sin(yaw_d / 2).
  config.yaw_measure = YawMeasure::kEps3;
  measured.eps3 = 0.05;
  EXPECT_NEAR(seedPControl(measured, desired, config)[kYawChannel],
              -2.0 * (std::sin(0.15) - 0.05) + 2.5, 1e-12);
}

TEST(SeedPController, DerivativeTermIsOffByDefaultAndOpposesTheEstimateRate) {
  SeedPControllerConfig config;
  RelativePose measured;
  measured.x = 600;
  measured.y = 15;
  measured.z = -20;
  RelativePoseRate rate;
  rate.x = -50;  // closing in at 50 mm/s
  rate.y = 20;
  rate.eps3 = 0.1;
  const ThrusterVoltages p_only = seedPControl(measured, ServoSetpoint{}, config, &rate);
  for (double v : p_only) EXPECT_DOUBLE_EQ(v, 2.5);
  config.derivative_gains = {-0.002, -1.0, -0.004, -0.003};
  const ThrusterVoltages pd = seedPControl(measured, ServoSetpoint{}, config, &rate);
  // v = kp e + kd de/dt + 2.5 with de/dt = -rate: closing in -> brake (v1 < 2.5).
  EXPECT_NEAR(pd[kSurgeChannel], 2.5 + -0.002 * 50, 1e-12);
  EXPECT_NEAR(pd[kSwayChannel], 2.5 + -0.003 * -20, 1e-12);
  EXPECT_NEAR(pd[kYawChannel], 2.5 + -1.0 * -0.1, 1e-12);
  EXPECT_NEAR(pd[kHeaveChannel], 2.5, 1e-12);
}

TEST(SeedPController, ClampsToZeroAndFiveVolts) {
  SeedPControllerConfig config;
  RelativePose measured;
  measured.x = 5000;   // far: full forward
  measured.y = -5000;  // far left: full left
  const ThrusterVoltages v = seedPControl(measured, ServoSetpoint{}, config);
  EXPECT_DOUBLE_EQ(v[kSurgeChannel], 5.0);
  EXPECT_DOUBLE_EQ(v[kSwayChannel], 0.0);
}

}  // namespace
}  // namespace vdock
