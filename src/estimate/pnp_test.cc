#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/testing.h"
#include "estimate/camera_pose_from_points.h"
#include "estimate/pnp_dlt.h"
#include "estimate/pnp_refine.h"
#include "estimate/pnp_sqpnp.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

// The D435 colour camera at 640 x 480 (reference.md), with mild distortion.
PinholeCamera d435Colour(bool distorted) {
  Eigen::Matrix3d K;
  K << 613.8, 0, 317.1, 0, 613.8, 248.8, 0, 0, 1;
  Distortion D;
  if (distorted) D.coeffs = {0.08, -0.15, 0.001, -0.0005, 0.05, 0, 0, 0};
  return PinholeCamera(640, 480, K, D);
}

struct Problem {
  Eigen::Isometry3d T_cam_obj;
  std::vector<Eigen::Vector3d> p_obj;
  std::vector<Eigen::Vector2d> uv;
};

// n points in a 120 mm box (non-coplanar) or on a plane, seen from 300-600 mm.
Problem randomProblem(std::mt19937_64& rng, const PinholeCamera& cam, int n, double noise_px,
                      bool planar = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Problem pr;
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  pr.T_cam_obj = Eigen::Isometry3d::Identity();
  pr.T_cam_obj.linear() = Eigen::AngleAxisd(0.5 * u(rng), axis).toRotationMatrix();
  pr.T_cam_obj.translation() << 40 * u(rng), 40 * u(rng), 450 + 150 * u(rng);
  while (static_cast<int>(pr.p_obj.size()) < n) {
    const Eigen::Vector3d p(60 * u(rng), 60 * u(rng), planar ? 0.0 : 60 * u(rng));
    const Eigen::Vector2d uv = cam.project(pr.T_cam_obj * p);
    if (!cam.inImage(uv)) continue;
    pr.p_obj.push_back(p);
    pr.uv.push_back(uv + noise_px * Eigen::Vector2d(g(rng), g(rng)));
  }
  return pr;
}

std::vector<Eigen::Vector2d> normalized(const PinholeCamera& cam,
                                        const std::vector<Eigen::Vector2d>& uv) {
  std::vector<Eigen::Vector2d> x(uv.size());
  for (size_t i = 0; i < uv.size(); ++i) x[i] = cam.pixelToNormalized(uv[i]);
  return x;
}

double translationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

TEST(PnpDlt, RecoversExactPoseFromSixOrMorePoints) {
  const PinholeCamera cam = d435Colour(false);
  std::mt19937_64 rng(testing::seedFromTestName());
  for (int n : {6, 7, 10, 30}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Problem pr = randomProblem(rng, cam, n, 0.0);
      Eigen::Isometry3d T;
      ASSERT_EQ(pnpDlt(normalized(cam, pr.uv), pr.p_obj, &T), 1);
      EXPECT_LT(translationError(T, pr.T_cam_obj), 1e-6) << n;
      EXPECT_LT(rotationAngleBetween(T, pr.T_cam_obj), 1e-8) << n;
    }
  }
}

TEST(PnpDlt, RefusesFewerThanSixOrCoplanarPoints) {
  const PinholeCamera cam = d435Colour(false);
  std::mt19937_64 rng(testing::seedFromTestName());
  Eigen::Isometry3d T;
  const Problem five = randomProblem(rng, cam, 5, 0.0);
  EXPECT_EQ(pnpDlt(normalized(cam, five.uv), five.p_obj, &T), 0);
  const Problem planar = randomProblem(rng, cam, 12, 0.0, true);
  EXPECT_EQ(pnpDlt(normalized(cam, planar.uv), planar.p_obj, &T), 0);
}

TEST(PnpSqpnp, RecoversExactPoseFromPlanarAndNonPlanarPoints) {
  const PinholeCamera cam = d435Colour(false);
  std::mt19937_64 rng(testing::seedFromTestName());
  for (bool planar : {false, true}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Problem pr = randomProblem(rng, cam, 8, 0.0, planar);
      Eigen::Isometry3d T;
      ASSERT_EQ(pnpSqpnp(normalized(cam, pr.uv), pr.p_obj, &T), 1);
      // OpenCV's SQPnP stops at its own tolerance, about 1e-7 rad.
      EXPECT_LT(translationError(T, pr.T_cam_obj), 1e-4);
      EXPECT_LT(rotationAngleBetween(T, pr.T_cam_obj), 1e-6);
      // The LM refinement then reaches the exact pose.
      CameraPoseEstimate est;
      ASSERT_EQ(estimateCameraPose(cam, pr.uv, pr.p_obj, PnpSolver::kSqpnp, &est), 1);
      EXPECT_LT(translationError(est.T_cam_obj, pr.T_cam_obj), 1e-6);
      EXPECT_LT(rotationAngleBetween(est.T_cam_obj, pr.T_cam_obj), 1e-8);
    }
  }
}

TEST(PnpRefine, ReprojectionJacobianMatchesFiniteDifferences) {
  const PinholeCamera cam = d435Colour(true);
  std::mt19937_64 rng(testing::seedFromTestName());
  const Problem pr = randomProblem(rng, cam, 8, 1.0);
  Eigen::VectorXd r0, rp, rm;
  Eigen::MatrixXd J;
  pnpReprojectionResiduals(cam, pr.uv, pr.p_obj, pr.T_cam_obj, &r0, &J);
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    pnpReprojectionResiduals(cam, pr.uv, pr.p_obj, perturbLeft(pr.T_cam_obj, d), &rp);
    pnpReprojectionResiduals(cam, pr.uv, pr.p_obj, perturbLeft(pr.T_cam_obj, -d), &rm);
    const Eigen::VectorXd fd = (rp - rm) / (2 * h);
    EXPECT_LT((J.col(k) - fd).norm(), 1e-5 * (1.0 + fd.norm())) << "column " << k;
  }
}

TEST(PnpRefine, ConvergesFromPerturbedPoseWithDistortion) {
  const PinholeCamera cam = d435Colour(true);
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const Problem pr = randomProblem(rng, cam, 8, 0.0);
    Vector6d d;
    for (int k = 0; k < 6; ++k) d[k] = (k < 3 ? 5.0 : 0.03) * g(rng);
    Eigen::Isometry3d T = perturbLeft(pr.T_cam_obj, d);
    double rms = 1e9;
    refinePnp(cam, pr.uv, pr.p_obj, &T, &rms);
    EXPECT_LT(rms, 1e-8);
    EXPECT_LT(translationError(T, pr.T_cam_obj), 1e-6);
  }
}

// Our pipelines against cv::solvePnP (SQPNP followed by cv::solvePnPRefineLM, the same
// objective) on the same noisy points: the minima must coincide, and ours must not
// leave a larger reprojection error.
TEST(CameraPoseFromPoints, MatchesOpenCvSolvePnpOnNoisyPoints) {
  const PinholeCamera cam = d435Colour(true);
  std::mt19937_64 rng(testing::seedFromTestName());
  cv::Mat K_cv = (cv::Mat_<double>(3, 3) << cam.fx(), 0, cam.cx(), 0, cam.fy(), cam.cy(), 0, 0, 1);
  cv::Mat D_cv(1, 8, CV_64F);
  for (int k = 0; k < 8; ++k) D_cv.at<double>(k) = cam.distortion().coeffs[k];
  double err_ours = 0.0, err_cv = 0.0;
  const int trials = 100;
  for (int trial = 0; trial < trials; ++trial) {
    const Problem pr = randomProblem(rng, cam, 10, 0.5);
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    for (size_t i = 0; i < pr.p_obj.size(); ++i) {
      obj.emplace_back(pr.p_obj[i].x(), pr.p_obj[i].y(), pr.p_obj[i].z());
      img.emplace_back(pr.uv[i].x(), pr.uv[i].y());
    }
    cv::Mat rvec, tvec;
    ASSERT_TRUE(cv::solvePnP(obj, img, K_cv, D_cv, rvec, tvec, false, cv::SOLVEPNP_SQPNP));
    cv::solvePnPRefineLM(obj, img, K_cv, D_cv, rvec, tvec);
    cv::Matx33d R_cv;
    cv::Rodrigues(rvec, R_cv);
    Eigen::Isometry3d T_cv = Eigen::Isometry3d::Identity();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) T_cv.linear()(a, b) = R_cv(a, b);
      T_cv.translation()[a] = tvec.at<double>(a);
    }
    Eigen::VectorXd r_cv;
    pnpReprojectionResiduals(cam, pr.uv, pr.p_obj, T_cv, &r_cv);
    const double rms_cv = std::sqrt(r_cv.squaredNorm() / pr.uv.size());

    for (PnpSolver solver : {PnpSolver::kDlt, PnpSolver::kSqpnp}) {
      CameraPoseEstimate est;
      ASSERT_EQ(estimateCameraPose(cam, pr.uv, pr.p_obj, solver, &est), 1);
      EXPECT_LE(est.rms_px, rms_cv + 1e-7);
      EXPECT_LT(translationError(est.T_cam_obj, T_cv), 1e-3);
      EXPECT_LT(rotationAngleBetween(est.T_cam_obj, T_cv), 1e-5);
      if (solver == PnpSolver::kSqpnp) err_ours += translationError(est.T_cam_obj, pr.T_cam_obj);
    }
    err_cv += translationError(T_cv, pr.T_cam_obj);
  }
  EXPECT_NEAR(err_ours / trials, err_cv / trials, 1e-3);
  EXPECT_LT(err_ours / trials, 5.0);  // mm at 300-600 mm with 0.5 px noise
}

TEST(CameraPoseFromPoints, RefinementLowersDltErrorUnderNoise) {
  const PinholeCamera cam = d435Colour(false);
  std::mt19937_64 rng(testing::seedFromTestName());
  double raw = 0.0, refined = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Problem pr = randomProblem(rng, cam, 8, 1.0);
    CameraPoseEstimate a, b;
    ASSERT_EQ(estimateCameraPose(cam, pr.uv, pr.p_obj, PnpSolver::kDlt, &a, false), 1);
    ASSERT_EQ(estimateCameraPose(cam, pr.uv, pr.p_obj, PnpSolver::kDlt, &b, true), 1);
    EXPECT_LE(b.rms_px, a.rms_px + 1e-12);
    raw += a.rms_px;
    refined += b.rms_px;
  }
  EXPECT_LT(refined, 0.95 * raw);
}

}  // namespace
}  // namespace vdock
