// The verification stage (pose_verification.h) on synthetic pairs with known truth:
// it accepts the true pose with an uncertainty that covers the error, and refuses poses
// that do not explain the images, naming why.

#include <iostream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "estimate/rmga/pose_verification.h"
#include "estimate/rmga/rmga_estimator.h"
#include "geometry/se3.h"
#include "support/synthetic_stereo.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Pair {
  StereoRig rig = testing::exampleRig();
  MarkerModel model = seedMarker();
  Eigen::Isometry3d truth;
  cv::Mat left, right;
};

Pair makePair(const Eigen::Isometry3d& truth, uint64_t seed) {
  Pair p;
  p.truth = truth;
  testing::SyntheticOptions o;
  o.seed = seed;
  std::tie(p.left, p.right) = testing::synthesizeStereoPair(p.rig, p.model, truth, o);
  return p;
}

TEST(PoseVerification, TruePoseIsVerifiedAndItsErrorIsWithinThreeSigma) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> u(-1, 1);
  int within = 0, refused = 0;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d truth = makePose(
        Eigen::Quaterniond(rotationFromYawPitchRoll(20 * kDeg * u(rng), 20 * kDeg * u(rng), 0)),
        {60 + 60 * u(rng), 30 * u(rng), 650 + 200 * u(rng)});
    const Pair p = makePair(truth, 100 + i);
    // Start 3 mm off: the given pose is tested against the refit to the located centres.
    Eigen::Isometry3d start = truth;
    start.translation() += Eigen::Vector3d(2, -2, 1);
    const VerificationResult v = verifyMarkerPose(p.rig, p.model, start, p.left, p.right, {});
    std::ostringstream views;
    for (const auto& w : v.views)
      views << "\n  sphere " << w.sphere << (w.right ? " R" : " L") << " expected " << w.expected
            << " located " << w.located << " predicted " << w.predicted.transpose() << " found "
            << w.found.transpose() << " radius " << w.radius_px << " z " << w.significance
            << " colour " << w.colour;
    if (!v.verified) {
      ++refused;
      std::cout << "refused pose " << i << ": " << v.reason << views.str() << "\n";
      continue;
    }
    EXPECT_GT(v.position_sigma_mm, 0.0);
    EXPECT_LE(v.position_sigma_mm, 10.0);
    // The given pose is reported, never replaced by the refit.
    EXPECT_TRUE(v.T_left_marker.isApprox(start)) << "pose " << i;
    const double pe = (v.T_left_marker.translation() - truth.translation()).norm();
    const double re = rotationAngleBetween(v.T_left_marker, truth) / kDeg;
    EXPECT_LT(pe, 8.0) << "pose " << i;
    within += pe <= 3 * v.position_sigma_mm && re <= 3 * v.rotation_sigma_deg;
  }
  // Located on their rims, every true pose of this draw is verified (before the rim
  // locator, on the contrast maximum alone, two were refused: clutter in the ring
  // pulled it 37 px off the green sphere at pose 0, and the blue sphere's contrast had
  // no hue at pose 2).
  EXPECT_EQ(refused, 0);
  EXPECT_GE(within, n - 1 - refused);
}

TEST(PoseVerification, PoseTheImagesLeaveUncertainIsRefused) {
  const Pair p = makePair(makePose(Eigen::Quaterniond::Identity(), {60, 0, 700}), 7);
  VerificationOptions o;
  ASSERT_TRUE(verifyMarkerPose(p.rig, p.model, p.truth, p.left, p.right, o).verified);
  o.max_position_sigma_mm = 0.05;  // below what three located centres can give at 700 mm
  const VerificationResult v = verifyMarkerPose(p.rig, p.model, p.truth, p.left, p.right, o);
  EXPECT_FALSE(v.verified);
  EXPECT_NE(v.reason.find("determine the position only to"), std::string::npos) << v.reason;
}

TEST(PoseVerification, PoseOffBySeveralRadiiIsRefusedWithAReason) {
  const Pair p = makePair(makePose(Eigen::Quaterniond::Identity(), {60, 0, 700}), 7);
  Eigen::Isometry3d wrong = p.truth;
  wrong.translation().x() += 80;  // four radii: every sphere's disc on background
  const VerificationResult v = verifyMarkerPose(p.rig, p.model, wrong, p.left, p.right, {});
  EXPECT_FALSE(v.verified);
  EXPECT_NE(v.reason.find("not where the pose puts it"), std::string::npos) << v.reason;
}

TEST(PoseVerification, RotationThatMovesOneSphereOffItsImageIsRefused) {
  const Pair p = makePair(makePose(Eigen::Quaterniond::Identity(), {60, 0, 650}), 8);
  // Turned 60 degrees about the red-green axis: red and green stay, blue moves away.
  const Eigen::Vector3d a = p.truth * p.model.spheres[0].center_mm;
  const Eigen::Vector3d b = p.truth * p.model.spheres[1].center_mm;
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(60 * kDeg, (b - a).normalized()).toRotationMatrix();
  turn.translation() = 0.5 * (a + b) - turn.linear() * (0.5 * (a + b));
  const VerificationResult v =
      verifyMarkerPose(p.rig, p.model, turn * p.truth, p.left, p.right, {});
  EXPECT_FALSE(v.verified);
  EXPECT_NE(v.reason.find("blue"), std::string::npos) << v.reason;
}

TEST(PoseVerification, EstimateTurnedAwayFromTheLocatedCentresIsRefused) {
  const Pair p = makePair(makePose(Eigen::Quaterniond::Identity(), {60, 0, 650}), 8);
  // Turned 1 degree about the optical axis through the marker origin: every sphere
  // moves under a pixel, so all are located, and the refit to them comes back.
  Eigen::Isometry3d turned = p.truth;
  turned.linear() = Eigen::AngleAxisd(1.0 * kDeg, Eigen::Vector3d::UnitZ()) * p.truth.linear();
  VerificationOptions o;
  ASSERT_TRUE(verifyMarkerPose(p.rig, p.model, turned, p.left, p.right, o).verified);
  o.max_correction_deg = 0.2;
  const VerificationResult v = verifyMarkerPose(p.rig, p.model, turned, p.left, p.right, o);
  EXPECT_FALSE(v.verified);
  EXPECT_NE(v.reason.find("turned"), std::string::npos) << v.reason;
}

TEST(PoseVerification, EmptyFramesVerifyNothing) {
  const Pair p = makePair(makePose(Eigen::Quaterniond::Identity(), {60, 0, 650}), 9);
  cv::Mat blank_l(p.left.size(), p.left.type(), cv::Scalar(95, 105, 70));
  cv::Mat blank_r = blank_l.clone();
  const VerificationResult v = verifyMarkerPose(p.rig, p.model, p.truth, blank_l, blank_r, {});
  EXPECT_FALSE(v.verified);
  EXPECT_FALSE(v.reason.empty());
}

TEST(PoseVerification, SphereCutByTheBorderIsNotRequired) {
  // The marker left of the rig: the red sphere (x = -50) is in the left view only.
  const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {-80, 0, 600});
  const Pair p = makePair(truth, 10);
  const VerificationResult v = verifyMarkerPose(p.rig, p.model, truth, p.left, p.right, {});
  int unexpected = 0;
  for (const auto& view : v.views) unexpected += !view.expected;
  EXPECT_GE(unexpected, 1);
  EXPECT_TRUE(v.verified) << v.reason;
}

TEST(PoseVerification, SphereCutByTheBorderIsLocatedOnItsVisibleRim) {
  // The marker moved left until a sphere's disc crosses the left image's border with
  // its centre still 0.7 radii inside: that view is partial, located on its rim where
  // the truth puts it; with partial views off it is not used.
  for (double x = -100; x >= -400; x -= 5) {
    const Eigen::Isometry3d truth = makePose(Eigen::Quaterniond::Identity(), {x, 0, 600});
    const Pair p = makePair(truth, 11);
    const VerificationResult v = verifyMarkerPose(p.rig, p.model, truth, p.left, p.right, {});
    const SphereViewEvidence* cut = nullptr;
    for (const auto& w : v.views)
      if (w.partial && w.predicted.x() > 0.9 * w.radius_px) cut = &w;
    if (!cut) continue;
    ASSERT_TRUE(cut->located) << "x " << x << ": " << v.reason;
    EXPECT_TRUE(cut->by_rim);
    EXPECT_LT((cut->found - cut->predicted).norm(), 0.15 * cut->radius_px) << "x " << x;
    VerificationOptions off;
    off.partial_views = false;
    const VerificationResult w = verifyMarkerPose(p.rig, p.model, truth, p.left, p.right, off);
    for (const auto& view : w.views) EXPECT_FALSE(view.partial || (!view.expected && view.located));
    return;
  }
  FAIL() << "no pose put a sphere across the border";
}

TEST(PoseVerification, LayoutIdentifiesSpheresByPlaceOnlyWhenNoSwapFitsIt) {
  // The seed marker is isosceles about its blue sphere and red-green is 100 mm against
  // red-blue 114.5 mm: with red known, green and blue swap within two radii.
  const MarkerModel seed = seedMarker();
  EXPECT_FALSE(layoutIdentifiesByPlace(seed, {true, false, false}));
  EXPECT_FALSE(layoutIdentifiesByPlace(seed, {false, false, true}));
  EXPECT_TRUE(layoutIdentifiesByPlace(seed, {true, true, true}));
  // Sides 240, 120 and 180 mm, radii 10 mm: no swap fits within two radii.
  MarkerModel scalene = seed;
  scalene.spheres[0].center_mm = {0, 0, 0};
  scalene.spheres[1].center_mm = {240, 0, 0};
  scalene.spheres[2].center_mm = {82.5, 87.1, 0};
  for (auto& sp : scalene.spheres) sp.radius_mm = 10;
  EXPECT_TRUE(layoutIdentifiesByPlace(scalene, {true, false, false}));
  EXPECT_TRUE(layoutIdentifiesByPlace(scalene, {false, false, false}));
}

TEST(PoseVerification, InvalidOptionsNameTheField) {
  VerificationOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.min_spheres = 2;
  EXPECT_NE(o.validate().find("min_spheres"), std::string::npos);
  o = {};
  o.chi2_false_alarm = 0.7;
  EXPECT_NE(o.validate().find("chi2_false_alarm"), std::string::npos);
  o = {};
  o.max_correction_deg = 0;
  EXPECT_NE(o.validate().find("max_correction_deg"), std::string::npos);
  o = {};
  o.rim_sigma_per_radius = -1;
  EXPECT_NE(o.validate().find("rim_sigma_per_radius"), std::string::npos);
  o = {};
  o.partial_margin_radii = 0.5;
  EXPECT_NE(o.validate().find("partial_margin_radii"), std::string::npos);
  RmgaOptions ro;
  ro.verification.reach_radii = 0;
  EXPECT_THROW(RmgaEstimator(testing::exampleRig(), seedMarker(), ro), std::exception);
}

}  // namespace
}  // namespace vdock
