// The rim locator (sphere_rim.h) against the contrast locator on a drawn passive sphere
// half before a bright box, half before dark water: the rim fit finds the centre to a
// fraction of a pixel where the contrast maximum is pulled towards the dark side.

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "estimate/rmga/sphere_contrast.h"
#include "estimate/rmga/sphere_rim.h"
#include "target/marker_model.h"

namespace vdock {
namespace {

struct Drawn {
  cv::Mat bgr;
  Eigen::Vector2d centre;
  double radius;
};

// A red sphere (BGR 40, 40, 150) of radius r at a sub-pixel centre, its lower half over
// a bright box (200, 200, 200), on water (90, 100, 60); blurred by sigma 1 px, noise 3.
Drawn drawSphereBeforeBox(double r, uint64_t seed) {
  Drawn d;
  d.centre = Eigen::Vector2d(160.3, 120.6);
  d.radius = r;
  constexpr int kUp = 8;  // drawn 8x larger, then shrunk: sub-pixel edges
  cv::Mat big(240 * kUp, 320 * kUp, CV_8UC3, cv::Scalar(90, 100, 60));
  cv::rectangle(big, cv::Point(100 * kUp, static_cast<int>(d.centre.y() * kUp)),
                cv::Point(230 * kUp, 230 * kUp), cv::Scalar(200, 200, 200), cv::FILLED);
  cv::circle(big,
             cv::Point(static_cast<int>(d.centre.x() * kUp), static_cast<int>(d.centre.y() * kUp)),
             static_cast<int>(r * kUp), cv::Scalar(40, 40, 150), cv::FILLED);
  // Big pixel j's centre is at j + 0.5; small pixel i (centre i) averages big 8i..8i+7,
  // whose middle is at 8i + 4.
  cv::resize(big, d.bgr, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  const auto small = [](double v) { return (static_cast<int>(v * kUp) + 0.5 - 4.0) / kUp; };
  d.centre = Eigen::Vector2d(small(d.centre.x()), small(d.centre.y()));
  cv::GaussianBlur(d.bgr, d.bgr, cv::Size(0, 0), 1.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int y = 0; y < d.bgr.rows; ++y)
    for (int x = 0; x < d.bgr.cols; ++x)
      for (int c = 0; c < 3; ++c) {
        uint8_t& p = d.bgr.at<cv::Vec3b>(y, x)[c];
        p = cv::saturate_cast<uint8_t>(p + noise(rng));
      }
  return d;
}

TEST(SphereRim, CircleFitFindsASphereBeforeTheBoxWhereTheContrastIsPulledOff) {
  const MarkerModel model = seedMarker();
  const ColorClass& red = model.colors[0];
  ASSERT_EQ(red.name, "red");
  for (const double r : {10.0, 18.0}) {
    const Drawn d = drawSphereBeforeBox(r, static_cast<uint64_t>(r));
    // Started 0.25 radii off, as a roughly right pose predicts it.
    const Eigen::Vector2d start = d.centre + Eigen::Vector2d(0.15 * r, -0.2 * r);
    RimCircle rim;
    ASSERT_TRUE(fitRimCircle(d.bgr, start, r, {}, &rim)) << "radius " << r;
    // Measured 0.39 px (r 10) and 0.41 px (r 18), towards the box: within the
    // verification's error model for a rim centre (0.4 px floor + 0.03 radii).
    EXPECT_LT((rim.centre - d.centre).norm(), 0.5)
        << "radius " << r << " found " << rim.centre.transpose();
    EXPECT_NEAR(rim.radius_px, r, 1.0);
    EXPECT_GE(rim.spokes, 24);
    EXPECT_GT(rim.sigma_px, 0.0);
    EXPECT_LT(rim.sigma_px, 0.3);
    Eigen::Vector2d by_contrast;
    SphereContrast c;
    ASSERT_TRUE(locateSphereByContrast(d.bgr, start, r, red, r, &by_contrast, &c));
    EXPECT_GT((by_contrast - d.centre).norm(), 1.0) << "the contrast is no longer pulled off";
    // At the true centre the sphere is darker than its ring (the box), yet its
    // chromaticity is red's.
    ASSERT_TRUE(measureSphereContrast(d.bgr, rim.centre, r, red, &c));
    EXPECT_GT(c.chromaSignificance(), 5.0);
    EXPECT_GT(contrastColourMembership(red, c.chromaticity_bgr), 0.5);
    EXPECT_EQ(contrastColourMembership(model.colors[1], c.chromaticity_bgr), 0.0);
  }
}

// A sphere of colour `inside` (BGR) on water (140, 120, 70), the marker box (95, 90, 90)
// beside it from 1.4 radii on (a clear-water night frame: no halo), and optionally a
// glow of colour `glow` round it to 2 radii.
cv::Mat drawClippedSphere(const cv::Vec3b& inside, const cv::Vec3b* glow) {
  cv::Mat bgr(200, 200, CV_8UC3, cv::Scalar(140, 120, 70));
  cv::rectangle(bgr, cv::Point(0, 0), cv::Point(100 - 21, 199), cv::Scalar(95, 90, 90), cv::FILLED);
  if (glow)
    cv::circle(bgr, cv::Point(100, 100), 30, cv::Scalar((*glow)[0], (*glow)[1], (*glow)[2]),
               cv::FILLED);
  cv::circle(bgr, cv::Point(100, 100), 15, cv::Scalar(inside[0], inside[1], inside[2]), cv::FILLED);
  return bgr;
}

TEST(SphereContrast, ClippedInOneChannelKeepsItsHueAWhiteCoreTakesTheHalos) {
  const MarkerModel model = seedMarker();
  const ColorClass& red = model.colors[0];
  const ColorClass& green = model.colors[1];
  ASSERT_EQ(green.name, "green");
  SphereContrast c;
  // A green LED clipped in green only (as vdock's renderer draws one at night in clear
  // water): its inside keeps green's hue, whatever the box beside it makes of the ring.
  ASSERT_TRUE(
      measureSphereContrast(drawClippedSphere({110, 255, 40}, nullptr), {100, 100}, 15, green, &c));
  EXPECT_TRUE(c.clipped);
  EXPECT_FALSE(c.hue_lost);
  EXPECT_GT(c.colour, 0.5);
  EXPECT_EQ(contrastColourMembership(red, c.evidence), 0.0);
  // A white core has lost its hue: inside minus ring is the ring's complement, and the
  // colour is read from its green glow.
  const cv::Vec3b glow(60, 170, 50);
  ASSERT_TRUE(
      measureSphereContrast(drawClippedSphere({255, 255, 255}, &glow), {100, 100}, 15, green, &c));
  EXPECT_TRUE(c.hue_lost);
  ASSERT_TRUE(c.has_halo);
  EXPECT_EQ(c.evidence, c.halo_bgr);
  EXPECT_GT(c.colour, 0.5);
  // Without a glow a white core has no colour of any class.
  ASSERT_TRUE(measureSphereContrast(drawClippedSphere({255, 255, 255}, nullptr), {100, 100}, 15,
                                    green, &c));
  EXPECT_TRUE(c.hue_lost);
  EXPECT_LT(c.colour, 0.25);
}

TEST(SphereRim, NoSphereNoCircle) {
  cv::Mat flat(240, 320, CV_8UC3, cv::Scalar(90, 100, 60));
  RimCircle rim;
  EXPECT_FALSE(fitRimCircle(flat, {160, 120}, 15, {}, &rim));
  // Nor one whose spokes would all leave the image.
  const Drawn d = drawSphereBeforeBox(15, 1);
  EXPECT_FALSE(fitRimCircle(d.bgr, {2, 2}, 15, {}, &rim));
  // Nor a sphere twice the predicted size (not the sphere the pose predicts).
  EXPECT_FALSE(fitRimCircle(d.bgr, d.centre, 7.0, {}, &rim));
}

}  // namespace
}  // namespace vdock
