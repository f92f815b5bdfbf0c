#include "camera/pinhole_camera.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/testing.h"

namespace vdock {
namespace {

PinholeCamera randomCamera(std::mt19937_64& rng, int n_coeffs) {
  std::uniform_real_distribution<double> f(400, 1200), c(-20, 20), k(-0.3, 0.3), p(-0.01, 0.01);
  Eigen::Matrix3d K;
  K << f(rng), 0.0, 320 + c(rng), 0, 0, 240 + c(rng), 0, 0, 1;
  K(1, 1) = K(0, 0) * (1.0 + 0.01 * c(rng) / 20);
  Distortion D;
  D.coeffs[0] = k(rng);
  D.coeffs[1] = k(rng) * 0.5;
  D.coeffs[2] = p(rng);
  D.coeffs[3] = p(rng);
  if (n_coeffs >= 5) D.coeffs[4] = k(rng) * 0.2;
  if (n_coeffs >= 8) {
    D.coeffs[5] = k(rng) * 0.1;
    D.coeffs[6] = k(rng) * 0.05;
    D.coeffs[7] = k(rng) * 0.02;
  }
  return PinholeCamera(640, 480, K, D);
}

cv::Mat cvK(const PinholeCamera& cam) {
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K()(r, c);
  return K;
}

class ProjectionAgainstOpenCV : public ::testing::TestWithParam<int> {};

TEST_P(ProjectionAgainstOpenCV, MatchesProjectPointsToMicroPixel) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> xy(-0.55, 0.55), z(200, 3000);
  for (int trial = 0; trial < 20; ++trial) {
    const PinholeCamera cam = randomCamera(rng, GetParam());
    std::vector<cv::Point3d> pts;
    for (int i = 0; i < 200; ++i) {
      const double zz = z(rng);
      pts.emplace_back(xy(rng) * zz, xy(rng) * zz, zz);
    }
    cv::Mat D(1, GetParam(), CV_64F);
    for (int i = 0; i < GetParam(); ++i) D.at<double>(i) = cam.distortion().coeffs[i];
    std::vector<cv::Point2d> uv;
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cvK(cam), D, uv);
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d ours = cam.project(Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
      ASSERT_NEAR(ours.x(), uv[i].x, 1e-6);
      ASSERT_NEAR(ours.y(), uv[i].y, 1e-6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DistortionModels, ProjectionAgainstOpenCV, ::testing::Values(4, 5, 8));

TEST(PinholeCamera, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> xy(-0.5, 0.5), z(300, 2000);
  for (int trial = 0; trial < 50; ++trial) {
    const PinholeCamera cam = randomCamera(rng, 8);
    const double zz = z(rng);
    const Eigen::Vector3d p(xy(rng) * zz, xy(rng) * zz, zz);
    Eigen::Matrix<double, 2, 3> J;
    const Eigen::Vector2d uv = cam.project(p, &J);
    EXPECT_NEAR((uv - cam.project(p)).norm(), 0.0, 1e-12);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-4;
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[k] = h;
      const Eigen::Vector2d num = (cam.project(p + dp) - cam.project(p - dp)) / (2 * h);
      EXPECT_NEAR((num - J.col(k)).norm(), 0.0, 1e-6 * std::max(1.0, J.col(k).norm()));
    }
  }
}

TEST(PinholeCamera, PixelToNormalizedInvertsProjection) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> xy(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    const PinholeCamera cam = randomCamera(rng, 5);
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d n(xy(rng), xy(rng) * 0.8);
      const Eigen::Vector2d uv = cam.normalizedToPixel(n);
      EXPECT_NEAR((cam.pixelToNormalized(uv) - n).norm(), 0.0, 1e-9);
    }
  }
}

TEST(PinholeCamera, InImageUsesPixelCentreConvention) {
  const PinholeCamera cam(640, 480, Eigen::Matrix3d::Identity());
  EXPECT_TRUE(cam.inImage({0, 0}));
  EXPECT_TRUE(cam.inImage({639.4, 479.4}));
  EXPECT_FALSE(cam.inImage({639.6, 10}));
  EXPECT_FALSE(cam.inImage({-0.6, 10}));
}

}  // namespace
}  // namespace vdock
