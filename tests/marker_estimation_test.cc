// The stereo marker estimators on pairs synthesised with known truth.

#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "estimate/blob_estimator.h"
#include "estimate/rmga/rmga_estimator.h"
#include "geometry/se3.h"
#include "support/synthetic_stereo.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d randomPose(std::mt19937_64& rng, double depth, double lateral, double tilt_deg) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Matrix3d R = rotationFromYawPitchRoll(
      u(rng) * tilt_deg * kDeg, u(rng) * tilt_deg * kDeg, u(rng) * tilt_deg * kDeg);
  return makePose(Eigen::Quaterniond(R), {u(rng) * lateral, u(rng) * lateral * 0.6, depth});
}

struct Errors {
  double position_mm;
  double rotation_deg;
};

Errors errors(const Eigen::Isometry3d& truth, const PoseEstimate& e) {
  return {(truth.translation() - e.T_left_marker.translation()).norm(),
          rotationAngleBetween(truth, e.T_left_marker) / kDeg};
}

TEST(MarkerFitness, PerfectMatchScoresNearOneAndFallsOffWithOffset) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {10, -5, 600});
  testing::SyntheticOptions o;
  o.noise_sigma = 0;
  const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
  const ColorClassifier cls(model.colors);
  LabelMap L, R;
  computeLabelMap(left, cls, {}, &L);
  computeLabelMap(right, cls, {}, &R);
  MarkerFitness fitness(rig, model);
  fitness.setFrame(&L, &R);
  const FitnessValue at_truth = fitness.evaluate(truth);
  EXPECT_GT(at_truth.hue, 0.85);
  EXPECT_LE(at_truth.total, 1.0);
  Eigen::Isometry3d off = truth;
  off.translation().x() += 15;  // most of a sphere radius
  EXPECT_LT(fitness.evaluate(off).hue, at_truth.hue - 0.3);
  off = truth;
  off.translation().z() += 150;  // wrong depth: wrong disparity in both images
  EXPECT_LT(fitness.evaluate(off).total, 0.3);
}

TEST(RmgaEstimator, ColdStartWithRefinementIsWithinTwoMillimetresAndOneDegreeAt600mm) {
  std::mt19937_64 rng(testing::seedFromTestName());
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::Isometry3d truth = randomPose(rng, 600, 80, 20);
    testing::SyntheticOptions o;
    o.seed = rng();
    const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
    RmgaOptions opt;
    opt.search.seed = rng();
    RmgaEstimator estimator(rig, model, opt);
    const PoseEstimate e = estimator.estimate(left, right);
    const Errors err = errors(truth, e);
    EXPECT_TRUE(e.detected) << "trial " << trial << " F=" << e.fitness;
    EXPECT_LE(err.position_mm, 2.0) << "trial " << trial;
    EXPECT_LE(err.rotation_deg, 1.0) << "trial " << trial;
    EXPECT_EQ(e.generations, 9);
  }
}

TEST(RmgaEstimator, RefinementBeatsTheGaGridAlone) {
  std::mt19937_64 rng(testing::seedFromTestName());
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  double sum_refined = 0, sum_raw = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Isometry3d truth = randomPose(rng, 650, 60, 15);
    testing::SyntheticOptions o;
    o.seed = rng();
    const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
    RmgaOptions opt;
    opt.search.seed = 7 + trial;
    RmgaEstimator refined(rig, model, opt);
    opt.refinement.enabled = false;
    RmgaEstimator raw(rig, model, opt);
    // Three frames on the same images so that the GA alone has a fair chance.
    PoseEstimate er, en;
    for (int f = 0; f < 3; ++f) {
      er = refined.estimate(left, right);
      en = raw.estimate(left, right);
    }
    sum_refined += errors(truth, er).position_mm;
    sum_raw += errors(truth, en).position_mm;
  }
  EXPECT_LT(sum_refined, 0.6 * sum_raw);
}

TEST(RmgaEstimator, StaysLockedOnAMovingMarkerAcrossASequence) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  RmgaOptions opt;
  opt.search.seed = testing::seedFromTestName();
  opt.search.smart_start = true;
  RmgaEstimator estimator(rig, model, opt);
  for (int frame = 0; frame < 30; ++frame) {
    const double t = frame / 30.0;
    // 150 mm/s across, 100 mm/s closer, yawing 20 deg/s: a docking approach.
    const Eigen::Matrix3d R = rotationFromYawPitchRoll(0.1, 0.35 * t, 0.05);
    const Eigen::Isometry3d truth =
        makePose(Eigen::Quaterniond(R), {-60 + 150 * t, 20 - 30 * t, 700 - 100 * t});
    testing::SyntheticOptions o;
    o.seed = 100 + frame;
    const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
    const PoseEstimate e = estimator.estimate(left, right);
    const Errors err = errors(truth, e);
    EXPECT_TRUE(e.detected) << "frame " << frame;
    EXPECT_LE(err.position_mm, 3.0) << "frame " << frame;
    EXPECT_LE(err.rotation_deg, 1.5) << "frame " << frame;
  }
}

TEST(RmgaEstimator, ReacquiresAfterTheTargetLeavesAndReturns) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  RmgaOptions opt;
  opt.search.seed = testing::seedFromTestName();
  RmgaEstimator estimator(rig, model, opt);
  const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {0, 0, 600});
  testing::SyntheticOptions o;
  auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
  EXPECT_TRUE(estimator.estimate(left, right).detected);
  const cv::Mat empty(480, 640, CV_8UC3, cv::Scalar(95, 105, 70));
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(estimator.estimate(empty, empty).detected);
  EXPECT_FALSE(estimator.missingFrame().detected);
  const Eigen::Isometry3d moved = makePose(Eigen::Quaterniond::Identity(), {120, 40, 800});
  std::tie(left, right) = testing::synthesizeStereoPair(rig, model, moved, o);
  const PoseEstimate e = estimator.estimate(left, right);
  EXPECT_TRUE(e.detected);
  EXPECT_LE(errors(moved, e).position_mm, 3.0);
}

TEST(RmgaEstimator, FindsAMarkerThatJumpedWhileTrackingInsteadOfKeepingTheOldPose) {
  // The example scenes' second frame: 110 mm and 15 degrees away from the tracked pose,
  // beyond the region of interest; the stale pose must not be reported.
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  RmgaOptions opt;
  opt.search.seed = testing::seedFromTestName();
  RmgaEstimator estimator(rig, model, opt);
  const Eigen::Isometry3d start = makePose(Eigen::Quaterniond::Identity(), {60, 0, 600});
  testing::SyntheticOptions o;
  auto [left, right] = testing::synthesizeStereoPair(rig, model, start, o);
  ASSERT_TRUE(estimator.estimate(left, right).detected);
  ASSERT_TRUE(estimator.estimate(left, right).detected);
  const Eigen::Isometry3d jumped = makePose(
      Eigen::Quaterniond(rotationFromYawPitchRoll(15 * kDeg, -10 * kDeg, 5 * kDeg)), {20, 30, 700});
  std::tie(left, right) = testing::synthesizeStereoPair(rig, model, jumped, o);
  const PoseEstimate e = estimator.estimate(left, right);
  EXPECT_TRUE(e.detected);
  EXPECT_LE(errors(jumped, e).position_mm, 5.0);
}

TEST(RmgaEstimator, SameSeedSameResult) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {30, 10, 700});
  const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, {});
  RmgaOptions opt;
  opt.search.seed = 42;
  opt.search.smart_start = false;  // the GA alone, from random genes
  RmgaEstimator a(rig, model, opt), b(rig, model, opt);
  for (int i = 0; i < 3; ++i) {
    const PoseEstimate ea = a.estimate(left, right), eb = b.estimate(left, right);
    EXPECT_TRUE(ea.T_left_marker.isApprox(eb.T_left_marker, 0.0));
    EXPECT_EQ(ea.fitness, eb.fitness);
  }
}

TEST(RmgaEstimator, RejectsADistractorOfTheSameHue) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {-80, 0, 650});
  testing::SyntheticOptions o;
  o.distractor = true;
  const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
  RmgaOptions opt;
  opt.search.seed = testing::seedFromTestName();
  RmgaEstimator estimator(rig, model, opt);
  const PoseEstimate e = estimator.estimate(left, right);
  EXPECT_TRUE(e.detected);
  // On the marker, not the distractor (tens of mm off): the rim fit's standard error is
  // 3.5 mm here and its re-centring rounds wander by up to 0.9 mm in depth.
  EXPECT_LE(errors(truth, e).position_mm, 2.5);
}

TEST(BlobEstimator, TriangulatesTheMarkerWithinAFewMillimetres) {
  std::mt19937_64 rng(testing::seedFromTestName());
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  BlobEstimator blobs(rig, model);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d truth = randomPose(rng, 600, 80, 20);
    testing::SyntheticOptions o;
    o.seed = rng();
    const auto [left, right] = testing::synthesizeStereoPair(rig, model, truth, o);
    const PoseEstimate e = blobs.estimate(left, right);
    EXPECT_TRUE(e.detected);
    EXPECT_LE(errors(truth, e).position_mm, 5.0);
    EXPECT_LE(errors(truth, e).rotation_deg, 3.0);
  }
}

TEST(BlobEstimator, ReportsNothingOnAnEmptyScene) {
  const StereoRig rig = testing::exampleRig();
  BlobEstimator blobs(rig, seedMarker());
  const cv::Mat empty(480, 640, CV_8UC3, cv::Scalar(95, 105, 70));
  EXPECT_FALSE(blobs.estimate(empty, empty).detected);
}

}  // namespace
}  // namespace vdock
