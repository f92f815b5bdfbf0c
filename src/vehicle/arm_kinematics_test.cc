#include "vehicle/arm_kinematics.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "vehicle/aubo_i10.h"

namespace vdock {
namespace {

constexpr double kPi = std::numbers::pi;

JointVector randomJoints(std::mt19937_64& rng, double limit = 3.04) {
  std::uniform_real_distribution<double> u(-limit, limit);
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = u(rng);
  return q;
}

// URDF joint: T = Trans(xyz) * Rz(yaw) * Ry(pitch) * Rx(roll) * Rz(q) (axis 0 0 1).
Eigen::Isometry3d urdfJoint(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = xyz_m * 1000.0;
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  return T;
}

// The joint origins of AuboRobot/aubo_robot aubo_description/urdf/aubo_i10.urdf,
// with the file's rounded 1.5708 / 3.1416 read as pi/2 / pi and its 1e-16 terms as 0.
// A second source, independent of the DH table: base_link -> wrist3_Link.
Eigen::Isometry3d urdfForwardKinematics(const JointVector& q) {
  const double h = kPi / 2;
  return urdfJoint({0, 0, 0.1632}, {0, 0, kPi}, q[0]) *
         urdfJoint({0, 0.2013, 0}, {-h, -h, 0}, q[1]) *
         urdfJoint({0.647, 0, 0}, {kPi, 0, 0}, q[2]) *
         urdfJoint({0.6005, 0, 0}, {-kPi, 0, h}, q[3]) *
         urdfJoint({0, 0.1025, 0}, {-h, 0, 0}, q[4]) * urdfJoint({0, -0.094, 0}, {h, 0, 0}, q[5]);
}

TEST(AuboI10Kinematics, DhTableMatchesOfficialUrdfChain) {
  const ArmModel arm = auboI10();
  std::mt19937_64 rng(testing::seedFromTestName());
  // The two chains may name the flange frame differently: a constant rotation about
  // the flange, found at q = 0 and then required to hold everywhere, with the flange
  // origins coinciding.
  const Eigen::Isometry3d T_dh_urdf = forwardKinematics(arm.dh, JointVector::Zero()).inverse() *
                                      urdfForwardKinematics(JointVector::Zero());
  EXPECT_LT(T_dh_urdf.translation().norm(), 1e-9);
  for (int trial = 0; trial < 200; ++trial) {
    const JointVector q = randomJoints(rng);
    const Eigen::Isometry3d T_dh = forwardKinematics(arm.dh, q);
    const Eigen::Isometry3d T_urdf = urdfForwardKinematics(q);
    EXPECT_LT((T_dh.translation() - T_urdf.translation()).norm(), 1e-9) << q.transpose();
    EXPECT_LT(((T_dh * T_dh_urdf).linear() - T_urdf.linear()).norm(), 1e-12);
  }
}

TEST(AuboI10Kinematics, ZeroPoseStandsTheArmUpright) {
  // At q = 0 the DH offsets stand the upper arm and forearm straight up: the flange is
  // at height d1 + a2 + a3 + d5, offset sideways by d4 + d6, its z axis along -y.
  const ArmModel arm = auboI10();
  const Eigen::Isometry3d T = forwardKinematics(arm.dh, JointVector::Zero());
  EXPECT_LT(
      (T.translation() - Eigen::Vector3d(0, -(201.3 + 94.0), 163.2 + 647 + 600.5 + 102.5)).norm(),
      1e-9);
  EXPECT_LT((T.linear().col(2) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(AuboI10Kinematics, GeometricJacobianMatchesFiniteDifferences) {
  const ArmModel arm = auboI10();
  std::mt19937_64 rng(testing::seedFromTestName());
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q = randomJoints(rng);
    const Matrix6d J = geometricJacobian(arm.dh, q);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Tp = forwardKinematics(arm.dh, qp);
      const Eigen::Isometry3d Tm = forwardKinematics(arm.dh, qm);
      const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::AngleAxisd aa(Eigen::Matrix3d(Tp.linear() * Tm.linear().transpose()));
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (2 * h);
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-5 * (1 + v.norm()));
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-7);
    }
  }
}

TEST(AuboI10Model, ReadsTheExampleArmFile) {
  const ArmModel arm =
      readArmModel(std::string(VDOCK_SOURCE_DIR) + "/data/arm/aubo_i10_example.json");
  EXPECT_NEAR(arm.T_flange_tool.translation().z(), 150.0, 1e-12);
  EXPECT_NEAR(arm.max_speed[3], 180.0 * kPi / 180.0, 1e-12);
}

TEST(AuboI10Model, ArmFileRoundTripsAndNamesBadField) {
  const auto dir = testing::scratchDir();
  ArmModel arm = auboI10();
  arm.T_flange_tool.translation() << 0, 0, 180;
  arm.T_flange_camera.linear() =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  arm.T_flange_camera.translation() << 60, -20, 40;
  writeArmModel(dir / "arm.json", arm);
  const ArmModel back = readArmModel(dir / "arm.json");
  EXPECT_TRUE(back.T_flange_tool.isApprox(arm.T_flange_tool, 1e-12));
  EXPECT_TRUE(back.T_flange_camera.isApprox(arm.T_flange_camera, 1e-12));
  EXPECT_TRUE(back.max_speed.isApprox(arm.max_speed, 1e-12));

  std::ofstream(dir / "bad.json") << R"({"model": "aubo_i10", "T_flange_tool":
      {"position_mm": [0, 0, 1], "quaternion_wxyz": [1, 0, 0]}, "T_flange_camera": {}})";
  try {
    readArmModel(dir / "bad.json");
    FAIL() << "expected InputError";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("T_flange_tool.quaternion_wxyz"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vdock
