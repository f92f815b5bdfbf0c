// The frozen seed-faithful fitness (seed_fitness.h) against values counted by hand: the
// sample pattern has 37 inner points (rings at 0, 0.3, 0.6, 0.85 r: 1 + 6 + 12 + 18) and
// 36 outer ones (1.25 and 1.5 r), and F_hue, F_Bd average six sphere-view terms.

#include "sim/seed_fitness.h"

#include <functional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace vdock::sim {
namespace {

// An undistorted 640x480 rig, 120 mm baseline, and the seed marker 700 mm ahead.
struct Bench {
  StereoRig rig;
  MarkerModel marker = seedMarker();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Bench() {
    Eigen::Matrix3d K;
    K << 700, 0, 320, 0, 700, 240, 0, 0, 1;
    rig.left = PinholeCamera(640, 480, K, Distortion{});
    rig.right = PinholeCamera(640, 480, K, Distortion{});
    rig.T_right_left.translation() = Eigen::Vector3d(-120, 0, 0);
    T.translation() = Eigen::Vector3d(60, 0, 700);
  }
  // Both views with every sphere's projected disc painted out to `fill` radii; colour(i)
  // gives sphere i's BGR colour. The background is black.
  std::pair<cv::Mat, cv::Mat> paint(double fill, const std::function<cv::Scalar(int)>& colour,
                                    bool right_too = true) const {
    cv::Mat img[2] = {cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)),
                      cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0))};
    for (int e = 0; e < (right_too ? 2 : 1); ++e) {
      const PinholeCamera& cam = e ? rig.right : rig.left;
      const Eigen::Isometry3d Tc = e ? rig.T_right_left * T : T;
      for (size_t i = 0; i < marker.spheres.size(); ++i) {
        const Eigen::Vector3d c = Tc * marker.spheres[i].center_mm;
        const Eigen::Vector2d uv = cam.project(c);
        const double r_px = 700.0 * marker.spheres[i].radius_mm / c.z();
        cv::circle(
            img[e],
            cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))),
            static_cast<int>(std::lround(fill * r_px)), colour(static_cast<int>(i)), cv::FILLED);
      }
    }
    return {img[0], img[1]};
  }
  cv::Scalar primary(int i) const {
    const std::string& n = marker.colors[marker.spheres[i].color].name;
    return n == "red"     ? cv::Scalar(0, 0, 255)
           : n == "green" ? cv::Scalar(0, 255, 0)
                          : cv::Scalar(255, 0, 0);
  }
};

TEST(SeedFitness, DiscsOfTheirOwnColourScoreOneInHue) {
  const Bench s;
  const auto [l, r] = s.paint(1.1, [&](int i) { return s.primary(i); });
  const SeedFitness f = seedFitness(l, r, s.rig, s.marker, s.T);
  // Pure primaries: hue matches; luma 0.299 / 0.587 / 0.114 < 0.55 except green.
  EXPECT_DOUBLE_EQ(f.hue, 1.0);
  EXPECT_NEAR(f.brightness, 2.0 / 6.0, 1e-12);  // the green sphere in both views
  EXPECT_NEAR(f.combined, 1.0, 1e-12);
}

TEST(SeedFitness, WhiteDiscsAreBrightWithoutHue) {
  const Bench s;
  const auto [l, r] = s.paint(1.1, [](int) { return cv::Scalar(255, 255, 255); });
  const SeedFitness f = seedFitness(l, r, s.rig, s.marker, s.T);
  EXPECT_DOUBLE_EQ(f.hue, 0.0);
  EXPECT_DOUBLE_EQ(f.brightness, 1.0);
  EXPECT_DOUBLE_EQ(f.combined, 1.0);
}

TEST(SeedFitness, PartlyFilledDiscsAndMissingViewsCountByHand) {
  const Bench s;
  // Discs filled to 0.7 r: the points at 0, 0.3, 0.6 r match (19 of 37), 0.85 r not.
  {
    const auto [l, r] = s.paint(0.7, [&](int i) { return s.primary(i); });
    EXPECT_NEAR(seedFitness(l, r, s.rig, s.marker, s.T).hue, 19.0 / 37.0, 1e-12);
  }
  // Only the left view painted: three of the six terms.
  {
    const auto [l, r] = s.paint(
        1.1, [&](int i) { return s.primary(i); }, false);
    EXPECT_NEAR(seedFitness(l, r, s.rig, s.marker, s.T).hue, 0.5, 1e-12);
  }
  // Red and green swapped: only the blue sphere's two terms match.
  {
    const auto swap = [&](int i) {
      const std::string& n = s.marker.colors[s.marker.spheres[i].color].name;
      return n == "red"     ? cv::Scalar(0, 255, 0)
             : n == "green" ? cv::Scalar(0, 0, 255)
                            : cv::Scalar(255, 0, 0);
    };
    const auto [l, r] = s.paint(1.1, swap);
    const SeedFitness f = seedFitness(l, r, s.rig, s.marker, s.T);
    EXPECT_NEAR(f.hue, 2.0 / 6.0, 1e-12);
    EXPECT_NEAR(f.combined, f.hue + f.brightness - f.hue * f.brightness, 1e-12);
  }
  // A colour ring around each disc (out to 1.6 r) cancels the inside: 1 - 1 = 0.
  {
    const auto [l, r] = s.paint(1.6, [&](int i) { return s.primary(i); });
    EXPECT_DOUBLE_EQ(seedFitness(l, r, s.rig, s.marker, s.T).hue, 0.0);
  }
}

TEST(SeedFitness, MarkerBehindTheCamerasScoresZero) {
  const Bench s;
  const auto [l, r] = s.paint(1.1, [&](int i) { return s.primary(i); });
  Eigen::Isometry3d behind = s.T;
  behind.translation().z() = -700;
  const SeedFitness f = seedFitness(l, r, s.rig, s.marker, behind);
  EXPECT_DOUBLE_EQ(f.combined, 0.0);
}

}  // namespace
}  // namespace vdock::sim
