#include "vehicle/aubo_i10_inverse_kinematics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "vehicle/damped_least_squares_ik.h"

namespace vdock {
namespace {

JointVector randomIkJoints(std::mt19937_64& rng, double limit = 3.04) {
  std::uniform_real_distribution<double> u(-limit, limit);
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = u(rng);
  return q;
}

TEST(AuboI10InverseKinematics, RoundTripsRandomJointSets) {
  const ArmModel arm = auboI10();
  std::mt19937_64 rng(testing::seedFromTestName());
  std::vector<JointVector> solutions;
  int total = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVector q = randomIkJoints(rng);
    const Eigen::Isometry3d T = forwardKinematics(arm.dh, q);
    const int n = solveAuboI10InverseKinematics(arm, T, &solutions);
    ASSERT_GE(n, 1);
    ASSERT_LE(n, 8);
    total += n;
    double nearest = 1e9;
    for (const auto& s : solutions) {
      EXPECT_TRUE(arm.withinLimits(s));
      const auto e = flangePoseError(arm.dh, T, s);
      EXPECT_LT(e.head<3>().norm(), 1e-6);
      EXPECT_LT(e.tail<3>().norm(), 1e-9);
      nearest = std::min(nearest, (s - q).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(nearest, 1e-7) << "the generating joint set is among the solutions: "
                             << q.transpose();
  }
  // Random joint sets in +-3.04 rad keep on average well over half of the 8 branches.
  EXPECT_GT(total / 1000.0, 4.0);
}

TEST(AuboI10InverseKinematics, FindsEightDistinctSolutionsForAGenericPose) {
  ArmModel arm = auboI10();
  // One of the eight has q4 = -3.09, beyond the real +-3.04 limit; open the limits.
  arm.q_min.setConstant(-M_PI);
  arm.q_max.setConstant(M_PI);
  JointVector q;
  q << 0.3, -0.4, 1.2, 0.5, 1.1, -0.7;
  std::vector<JointVector> solutions;
  EXPECT_EQ(solveAuboI10InverseKinematics(arm, forwardKinematics(arm.dh, q), &solutions), 8);
  for (size_t i = 0; i < solutions.size(); ++i)
    for (size_t j = i + 1; j < solutions.size(); ++j)
      EXPECT_GT((solutions[i] - solutions[j]).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_EQ(solveAuboI10InverseKinematics(auboI10(), forwardKinematics(arm.dh, q), &solutions), 7);
}

TEST(AuboI10InverseKinematics, RefusesPoseOutOfReach) {
  const ArmModel arm = auboI10();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << 1600, 0, 300;
  std::vector<JointVector> solutions;
  EXPECT_EQ(solveAuboI10InverseKinematics(arm, T, &solutions), 0);
  T.translation() << 0, 0, 0;  // inside the base column: |d4| > radius of p5
  EXPECT_EQ(solveAuboI10InverseKinematics(arm, T, &solutions), 0);
}

TEST(AuboI10InverseKinematics, DropsSolutionsBeyondJointLimits) {
  ArmModel arm = auboI10();
  JointVector q;
  q << 0.3, -0.4, 1.2, 0.5, 1.1, -0.7;
  arm.q_max[2] = 1.5;
  arm.q_min[2] = 0.5;  // only elbow-up solutions with q3 in [0.5, 1.5] remain
  std::vector<JointVector> solutions;
  const int n = solveAuboI10InverseKinematics(arm, forwardKinematics(arm.dh, q), &solutions);
  EXPECT_GE(n, 1);
  EXPECT_LT(n, 8);
  for (const auto& s : solutions) EXPECT_TRUE(s[2] >= 0.5 && s[2] <= 1.5);
}

TEST(DampedLeastSquaresIk, ConvergesFromNearbyJointSet) {
  const ArmModel arm = auboI10();
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = randomIkJoints(rng, 2.5);
    const Eigen::Isometry3d T = forwardKinematics(arm.dh, q);
    JointVector q0 = q;
    for (int i = 0; i < 6; ++i) q0[i] += noise(rng);
    const int it = refineInverseKinematics(arm.dh, T, &q0);
    // Near a wrist singularity the step is damped; all else converges in a few steps.
    if (std::abs(std::sin(q[4])) < 0.1) continue;
    EXPECT_GE(it, 0);
    EXPECT_LT(flangePoseError(arm.dh, T, q0).head<3>().norm(), 1e-8);
  }
}

}  // namespace
}  // namespace vdock

namespace vdock {
namespace {

// Seed 003, Table A1: the docking poses its Aubo-i10 reached (x, y, z in m; rx, ry, rz
// in deg, read as R = Rz(rz) Ry(ry) Rx(rx)), all with the same orientation.
TEST(AuboI10InverseKinematics, ReachesTheSeedTableA1DockingPoses) {
  const ArmModel arm = auboI10();
  const double positions[10][3] = {
      {-0.998406, -0.411761, 0.129670}, {-0.948406, -0.411761, 0.129670},
      {-0.998406, -0.461761, 0.129670}, {-0.998406, -0.411761, 0.134670},
      {-0.948406, -0.461761, 0.129670}, {-0.948406, -0.411761, 0.134670},
      {-0.998406, -0.461761, 0.134670}, {-1.048406, -0.366761, 0.124670},
      {-1.048406, -0.366761, 0.134670}, {-0.948406, -0.461761, 0.134670}};
  const double deg = M_PI / 180.0;
  std::vector<JointVector> solutions;
  for (const auto& p : positions) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(-44.923798 * deg, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(36.066860 * deg, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(151.82193 * deg, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = 1000.0 * Eigen::Vector3d(p[0], p[1], p[2]);
    EXPECT_GE(solveAuboI10InverseKinematics(arm, T, &solutions), 4);
  }
}

}  // namespace
}  // namespace vdock
