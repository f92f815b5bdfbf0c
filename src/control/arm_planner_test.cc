#include "control/arm_planner.h"

#include <random>

#include <gtest/gtest.h>

#include "control/quintic_time_scaling.h"
#include "core/testing.h"
#include "geometry/se3.h"
#include "vehicle/aubo_i10_inverse_kinematics.h"

namespace vdock {
namespace {

ArmModel armWithTool() {
  ArmModel arm = auboI10();
  arm.T_flange_tool.translation() << 0, 0, 150;  // a 150 mm docking tool along the flange z
  return arm;
}

// A tank face ahead of the arm (along +x), connector axis into the tank, tilted.
Eigen::Isometry3d connectorPose(const Eigen::Vector3d& p, double yaw, double pitch) {
  Eigen::Matrix3d R0;
  R0 << 0, 0, 1,  //
      1, 0, 0,    //
      0, 1, 0;    // columns: x_c = +y, y_c = +z, z_c = +x
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(yaw, pitch, 0.0) * R0;
  T.translation() = p;
  return T;
}

JointVector homeJoints(const ArmModel& arm) {
  JointVector q;
  const Eigen::Isometry3d T_tool = connectorPose({500, 0, 400}, 0, 0);
  EXPECT_TRUE(nearestInverseKinematics(arm, T_tool * arm.T_flange_tool.inverse(),
                                       (JointVector() << 0, 0.3, 1.8, 0, 1.57, 0).finished(), &q));
  return q;
}

TEST(QuinticTimeScaling, RestToRestWithKnownPeakRate) {
  const QuinticTimeScaling timing{2.0};
  EXPECT_DOUBLE_EQ(timing.s(0.0), 0.0);
  EXPECT_DOUBLE_EQ(timing.s(2.0), 1.0);
  EXPECT_DOUBLE_EQ(timing.ds(0.0), 0.0);
  EXPECT_DOUBLE_EQ(timing.ds(2.0), 0.0);
  EXPECT_NEAR(timing.dds(0.0), 0.0, 1e-15);
  EXPECT_NEAR(timing.dds(2.0), 0.0, 1e-12);
  EXPECT_NEAR(timing.ds(1.0), QuinticTimeScaling::kPeakRate / 2.0, 1e-12);
  for (double t = 0.1; t < 1.95; t += 0.1) {
    const double h = 1e-6;
    EXPECT_NEAR(timing.ds(t), (timing.s(t + h) - timing.s(t - h)) / (2 * h), 1e-8);
    EXPECT_NEAR(timing.dds(t), (timing.ds(t + h) - timing.ds(t - h)) / (2 * h), 1e-7);
    EXPECT_LE(timing.ds(t), QuinticTimeScaling::kPeakRate / 2.0 + 1e-12);
  }
}

TEST(ArmPlanner, ApproachAndInsertionRespectLimitsAndAreStraight) {
  const ArmModel arm = armWithTool();
  const JointVector q_home = homeJoints(arm);
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ArmPlannerOptions options;
  options.equivalent_rolls = {0.0, 2 * M_PI / 3, 4 * M_PI / 3};
  int planned = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Isometry3d T_bc = connectorPose(
        {850 + 100 * u(rng), 200 * u(rng), 350 + 100 * u(rng)}, 0.26 * u(rng), 0.26 * u(rng));
    const ArmPlan approach = planApproach(arm, q_home, T_bc, options);
    if (!approach.ok()) continue;
    ++planned;
    const TrajectoryCheck a = checkTrajectory(arm, approach.trajectory);
    EXPECT_TRUE(a.within_limits);
    EXPECT_LE(a.max_speed_ratio, 1.0);
    EXPECT_LT((approach.trajectory.samples.front().q - q_home).norm(), 1e-12);

    const JointVector q_standoff = approach.trajectory.samples.back().q;
    const Eigen::Isometry3d T_standoff = forwardKinematics(arm.dh, q_standoff) * arm.T_flange_tool;
    // The stand-off lies on the connector axis, options.standoff_mm in front of the face.
    const Eigen::Vector3d p_c = T_bc.inverse() * T_standoff.translation();
    EXPECT_LT(p_c.head<2>().norm(), 1e-6);
    EXPECT_NEAR(p_c.z(), -options.standoff_mm, 1e-6);
    EXPECT_LT((T_standoff.linear().col(2) - T_bc.linear().col(2)).norm(), 1e-8);

    const ArmPlan insertion = planInsertion(arm, q_standoff, T_bc, options);
    ASSERT_TRUE(insertion.ok()) << insertion.message;
    const TrajectoryCheck c = checkTrajectory(arm, insertion.trajectory);
    EXPECT_TRUE(c.within_limits);
    EXPECT_LE(c.max_speed_ratio, 1.0);
    const Eigen::Vector3d p0 = T_standoff.translation();
    const Eigen::Vector3d axis = T_bc.linear().col(2);
    double max_off_line = 0.0, max_tilt = 0.0;
    for (const auto& sample : insertion.trajectory.samples) {
      const Eigen::Isometry3d T = forwardKinematics(arm.dh, sample.q) * arm.T_flange_tool;
      const Eigen::Vector3d d = T.translation() - p0;
      max_off_line = std::max(max_off_line, (d - d.dot(axis) * axis).norm());
      max_tilt = std::max(max_tilt, rotationAngleBetween(T, T_standoff));
    }
    EXPECT_LT(max_off_line, 1e-5);  // mm
    EXPECT_LT(max_tilt, 1e-8);      // rad
    const Eigen::Isometry3d T_end =
        forwardKinematics(arm.dh, insertion.trajectory.samples.back().q) * arm.T_flange_tool;
    EXPECT_NEAR((T_bc.inverse() * T_end.translation()).z(), options.insertion_depth_mm, 1e-6);
  }
  EXPECT_GE(planned, trials * 3 / 4) << "most targets in front of the arm are reachable";
}

TEST(ArmPlanner, InsertionFollowsTheReDetectedConnector) {
  const ArmModel arm = armWithTool();
  ArmPlannerOptions options;
  const Eigen::Isometry3d T_bc = connectorPose({900, 50, 400}, 0.1, -0.05);
  const ArmPlan approach = planApproach(arm, homeJoints(arm), T_bc, options);
  ASSERT_TRUE(approach.ok()) << approach.message;
  // Re-detection finds the connector 3 mm and 0.5 deg off the first estimate.
  Eigen::Isometry3d T_bc2 = T_bc;
  T_bc2.translation() += Eigen::Vector3d(0, 3, -2);
  T_bc2.linear() = Eigen::AngleAxisd(0.0087, Eigen::Vector3d::UnitZ()) * T_bc2.linear();
  const ArmPlan insertion =
      planInsertion(arm, approach.trajectory.samples.back().q, T_bc2, options);
  ASSERT_TRUE(insertion.ok()) << insertion.message;
  const Eigen::Isometry3d T_end =
      forwardKinematics(arm.dh, insertion.trajectory.samples.back().q) * arm.T_flange_tool;
  EXPECT_TRUE(T_end.isApprox(dockedToolPose(T_bc2, 0.0, options), 1e-8));
}

TEST(ArmPlanner, SlowJointsStretchTheTrajectory) {
  ArmModel arm = armWithTool();
  ArmPlannerOptions options;
  const Eigen::Isometry3d T_bc = connectorPose({900, 50, 400}, 0.1, -0.05);
  const ArmPlan fast = planApproach(arm, homeJoints(arm), T_bc, options);
  arm.max_speed /= 10.0;
  const ArmPlan slow = planApproach(arm, homeJoints(arm), T_bc, options);
  ASSERT_TRUE(fast.ok() && slow.ok());
  EXPECT_GT(slow.trajectory.durationS(), 5.0 * fast.trajectory.durationS());
  EXPECT_LE(checkTrajectory(arm, slow.trajectory).max_speed_ratio, 1.0);
  const ArmPlan insertion = planInsertion(arm, slow.trajectory.samples.back().q, T_bc, options);
  ASSERT_TRUE(insertion.ok());
  EXPECT_LE(checkTrajectory(arm, insertion.trajectory).max_speed_ratio, 1.0);
}

TEST(ArmPlanner, RefusesUnreachableTargetBeforeAnyMotion) {
  const ArmModel arm = armWithTool();
  const JointVector q_home = homeJoints(arm);
  const ArmPlan far = planApproach(arm, q_home, connectorPose({2000, 0, 400}, 0, 0));
  EXPECT_EQ(far.status, PlanStatus::kUnreachableStandoff);
  EXPECT_TRUE(far.trajectory.samples.empty());
  EXPECT_NE(far.message.find("stand-off"), std::string::npos) << far.message;

  // The stand-off is reachable (as in the tests above) but the docked pose, 700 mm
  // further along the axis, is not: refused before the approach too.
  ArmPlannerOptions options;
  options.standoff_mm = 100;
  options.insertion_depth_mm = 600;
  const ArmPlan deep = planApproach(arm, q_home, connectorPose({900, 50, 400}, 0, 0), options);
  EXPECT_EQ(deep.status, PlanStatus::kUnreachableDock);
  EXPECT_TRUE(deep.trajectory.samples.empty());
  EXPECT_FALSE(deep.message.empty());
}

TEST(ArmPlanner, RefusesApproachWhenNoBranchAllowsTheInsertion) {
  // Joint steps over 1e-5 rad per 1 mm of path count as leaving the IK branch, so no
  // straight insertion passes: the approach itself must be refused.
  const ArmModel arm = armWithTool();
  ArmPlannerOptions options;
  options.max_joint_step = 1e-5;
  const ArmPlan plan =
      planApproach(arm, homeJoints(arm), connectorPose({900, 50, 400}, 0, 0), options);
  EXPECT_EQ(plan.status, PlanStatus::kInsertionBlocked);
  EXPECT_TRUE(plan.trajectory.samples.empty());
  EXPECT_NE(plan.message.find("IK branch"), std::string::npos) << plan.message;
}

}  // namespace
}  // namespace vdock
