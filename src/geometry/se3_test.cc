#include "geometry/se3.h"

#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

TEST(Se3, YawPitchRollRoundTrips) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> a(-1.4, 1.4);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d ypr(a(rng) * 2, a(rng), a(rng) * 2);
    const Eigen::Vector3d back = yawPitchRoll(rotationFromYawPitchRoll(ypr[0], ypr[1], ypr[2]));
    EXPECT_NEAR((back - ypr).norm(), 0.0, 1e-9);
  }
}

TEST(Se3, RotationAngleBetweenMatchesAxisAngle) {
  const Eigen::Isometry3d a = makePose(Eigen::Quaterniond::Identity(), {1, 2, 3});
  for (double angle : {0.0, 1e-7, 0.3, 2.0, 3.14159}) {
    Eigen::Isometry3d b = a;
    b.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    EXPECT_NEAR(rotationAngleBetween(a, b), angle, 1e-9);
  }
}

TEST(Se3, PerturbLeftWithZeroIsIdentityAndComposesSmallSteps) {
  const Eigen::Isometry3d T =
      makePose(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())), {5, 6, 7});
  EXPECT_TRUE(perturbLeft(T, Vector6d::Zero()).isApprox(T, 1e-15));
  Vector6d d;
  d << 1, 2, 3, 0, 0, 0.1;
  const Eigen::Isometry3d P = perturbLeft(T, d);
  EXPECT_NEAR(rotationAngleBetween(T, P), 0.1, 1e-12);
  EXPECT_TRUE(isValidPose(P));
}

TEST(Se3, IsValidPoseRejectsNanAndNonOrthonormal) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(isValidPose(T));
  T.linear()(0, 0) = 1.1;
  EXPECT_FALSE(isValidPose(T));
  T.setIdentity();
  T.translation().x() = std::nan("");
  EXPECT_FALSE(isValidPose(T));
}

}  // namespace
}  // namespace vdock
