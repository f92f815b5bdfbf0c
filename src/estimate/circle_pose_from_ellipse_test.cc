#include "estimate/circle_pose_from_ellipse.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/testing.h"

namespace vdock {
namespace {

Eigen::Matrix3d d435K() {
  Eigen::Matrix3d K;
  K << 613.8, 0, 317.1, 0, 613.8, 248.8, 0, 0, 1;
  return K;
}

struct Circle {
  Eigen::Vector3d center, normal;
};

Circle randomCircle(std::mt19937_64& rng, double max_tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Circle c;
  c.center << 60 * u(rng), 60 * u(rng), 400 + 150 * u(rng);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0).normalized();
  c.normal =
      Eigen::AngleAxisd(max_tilt * (0.2 + 0.8 * std::abs(u(rng))), axis) * Eigen::Vector3d::UnitZ();
  return c;
}

// Exact image conic of the circle: C = H^-T diag(1, 1, -r^2) H^-1 with H = K [e1 e2 c].
Eigen::Matrix3d exactConic(const Circle& c, double r, const Eigen::Matrix3d& K) {
  const Eigen::Vector3d z = c.normal;
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - z.x() * z).normalized();
  Eigen::Matrix3d H;
  H << x, z.cross(x), c.center;
  H = K * H;
  const Eigen::Matrix3d Hi = H.inverse();
  return Hi.transpose() * Eigen::Vector3d(1, 1, -r * r).asDiagonal() * Hi;
}

// The better of the two candidates: distance of centres (mm) and normal angle (rad).
std::pair<double, double> bestMatch(const std::array<CirclePose, 2>& poses, const Circle& c) {
  std::pair<double, double> best{1e9, 1e9};
  for (const auto& p : poses) {
    const double dc = (p.center_cam - c.center).norm();
    const double dn = std::atan2(p.normal_cam.cross(c.normal).norm(), p.normal_cam.dot(c.normal));
    if (dc + 100 * dn < best.first + 100 * best.second) best = {dc, dn};
  }
  return best;
}

TEST(CirclePoseFromEllipse, OneOfTwoCandidatesIsExactForAnExactConic) {
  const Eigen::Matrix3d K = d435K();
  std::mt19937_64 rng(testing::seedFromTestName());
  const double r = 30.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Circle c = randomCircle(rng, 0.6);
    std::array<CirclePose, 2> poses;
    ASSERT_EQ(circlePoseFromEllipse(normalizeConic(exactConic(c, r, K), K), r, &poses), 2);
    const auto [dc, dn] = bestMatch(poses, c);
    EXPECT_LT(dc, 1e-6);
    EXPECT_LT(dn, 1e-8);
    // Both candidates explain the image: their circles project onto the same conic.
    for (const auto& p : poses) {
      const Eigen::Matrix3d C1 = exactConic({p.center_cam, p.normal_cam}, r, K);
      const Eigen::Matrix3d C0 = exactConic(c, r, K);
      EXPECT_LT((C1 / C1.norm() - C0 / C0.norm()).norm(), 1e-8);
      EXPECT_GT(p.normal_cam.dot(p.center_cam), 0.0);
    }
  }
}

TEST(CirclePoseFromEllipse, WorksFromFitEllipseOnProjectedRimPoints) {
  const Eigen::Matrix3d K = d435K();
  std::mt19937_64 rng(testing::seedFromTestName());
  const double r = 30.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Circle c = randomCircle(rng, 0.3);
    const Eigen::Vector3d z = c.normal;
    const Eigen::Vector3d x = (Eigen::Vector3d::UnitX() - z.x() * z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    std::vector<cv::Point2f> rim;
    for (int i = 0; i < 90; ++i) {
      const double a = 2 * M_PI * i / 90;
      const Eigen::Vector3d p = K * (c.center + r * (std::cos(a) * x + std::sin(a) * y));
      rim.emplace_back(p.x() / p.z(), p.y() / p.z());
    }
    const cv::RotatedRect e = cv::fitEllipse(rim);
    const Eigen::Matrix3d C = conicFromEllipse({e.center.x, e.center.y}, e.size.width / 2,
                                               e.size.height / 2, e.angle * M_PI / 180.0);
    std::array<CirclePose, 2> poses;
    ASSERT_EQ(circlePoseFromEllipse(normalizeConic(C, K), r, &poses), 2);
    const auto [dc, dn] = bestMatch(poses, c);
    EXPECT_LT(dc, 0.5);   // mm; fitEllipse works in float
    EXPECT_LT(dn, 0.01);  // rad
  }
}

TEST(CirclePoseFromEllipse, FrontoParallelCircleGivesTwoEqualCandidates) {
  const Eigen::Matrix3d K = d435K();
  const Circle c{{0, 0, 500}, {0, 0, 1}};
  std::array<CirclePose, 2> poses;
  ASSERT_EQ(circlePoseFromEllipse(normalizeConic(exactConic(c, 30, K), K), 30, &poses), 2);
  for (const auto& p : poses) {
    EXPECT_LT((p.center_cam - c.center).norm(), 1e-6);
    EXPECT_LT((p.normal_cam - c.normal).norm(), 1e-6);
  }
}

TEST(CirclePoseFromEllipse, RejectsAConicThatIsNotAnEllipse) {
  Eigen::Matrix3d hyperbola = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Eigen::Matrix3d imaginary = Eigen::Vector3d(1, 1, 1).asDiagonal();
  std::array<CirclePose, 2> poses;
  EXPECT_EQ(circlePoseFromEllipse(hyperbola, 30, &poses), 0);
  EXPECT_EQ(circlePoseFromEllipse(imaginary, 30, &poses), 0);
}

}  // namespace
}  // namespace vdock
