// The verification of several pose hypotheses (pose_hypotheses.h) on synthetic pairs
// with known truth: a true hypothesis behind a wrong one is found and reported; copies
// of one pose count once; no true hypothesis, nothing verified.

#include <gtest/gtest.h>

#include "core/testing.h"
#include "estimate/rmga/pose_hypotheses.h"
#include "geometry/se3.h"
#include "support/synthetic_stereo.h"

namespace vdock {
namespace {

struct Frame {
  StereoRig rig = testing::exampleRig();
  MarkerModel model = seedMarker();
  Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {60, 0, 700});
  cv::Mat left, right;
  Frame() {
    testing::SyntheticOptions o;
    o.seed = 21;
    std::tie(left, right) = testing::synthesizeStereoPair(rig, model, truth, o);
  }
};

TEST(PoseHypotheses, TrueHypothesisBehindAWrongOneIsReported) {
  const Frame f;
  Eigen::Isometry3d wrong = f.truth;
  wrong.translation().x() += 80;
  const HypothesesVerdict h =
      verifyHypotheses(f.rig, f.model, {wrong, f.truth}, f.left, f.right, {});
  ASSERT_TRUE(h.verified) << h.reason;
  EXPECT_EQ(h.chosen, 1);
  EXPECT_EQ(h.verified_count, 1);
  EXPECT_GT(h.result.position_sigma_mm, 0.0);
}

TEST(PoseHypotheses, CopiesOfOnePoseCountOnce) {
  const Frame f;
  Eigen::Isometry3d near = f.truth;
  near.translation() += Eigen::Vector3d(1, -1, 2);  // under a radius (20 mm) from the truth
  const HypothesesVerdict h =
      verifyHypotheses(f.rig, f.model, {f.truth, near}, f.left, f.right, {});
  ASSERT_TRUE(h.verified) << h.reason;
  EXPECT_EQ(h.chosen, 0);
  EXPECT_EQ(h.verified_count, 1);
}

TEST(PoseHypotheses, NoTrueHypothesisVerifiesNothingAndSaysWhy) {
  const Frame f;
  Eigen::Isometry3d wrong = f.truth, wronger = f.truth;
  wrong.translation().x() += 80;
  wronger.translation().y() -= 90;
  const HypothesesVerdict h =
      verifyHypotheses(f.rig, f.model, {wrong, wronger}, f.left, f.right, {});
  EXPECT_FALSE(h.verified);
  EXPECT_EQ(h.chosen, -1);
  EXPECT_NE(h.reason.find("not where the pose puts it"), std::string::npos) << h.reason;
  EXPECT_FALSE(verifyHypotheses(f.rig, f.model, {}, f.left, f.right, {}).verified);
}

TEST(PoseHypotheses, SphereShiftIsMeasuredInRadii) {
  const MarkerModel m = seedMarker();  // radii 20 mm
  const Eigen::Isometry3d A = makePose(Eigen::Quaterniond::Identity(), {0, 0, 700});
  Eigen::Isometry3d B = A;
  B.translation().z() += 30;
  EXPECT_NEAR(largestSphereShiftRadii(m, A, B), 1.5, 1e-9);
  EXPECT_NEAR(largestSphereShiftRadii(m, A, A), 0.0, 1e-12);
}

}  // namespace
}  // namespace vdock
