#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "core/error.h"
#include "core/testing.h"
#include "estimate/hand_eye_motions.h"
#include "estimate/hand_eye_park_martin.h"
#include "estimate/hand_eye_pose_list.h"
#include "estimate/hand_eye_tcp_touch.h"
#include "estimate/hand_eye_tsai.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

Eigen::Isometry3d randomPose(std::mt19937_64& rng, double angle, double dist) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(angle * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
          .toRotationMatrix();
  T.translation() << dist * u(rng), dist * u(rng), dist * u(rng);
  return T;
}

// Stations of an eye-in-hand session: the flange moves around a target fixed in the
// base; the camera sees it as T_camera_target = X^-1 T_base_flange^-1 T_base_target,
// measured with noise (rotation sigma_rad, translation sigma_mm).
struct Session {
  Eigen::Isometry3d X;  // T_flange_camera, the answer
  std::vector<Eigen::Isometry3d> T_base_flange, T_camera_target;
};

Session makeSession(std::mt19937_64& rng, int stations, double spread, double sigma_rad,
                    double sigma_mm) {
  std::normal_distribution<double> g(0.0, 1.0);
  Session s;
  s.X = randomPose(rng, M_PI, 80.0);
  Eigen::Isometry3d T_base_target = Eigen::Isometry3d::Identity();
  T_base_target.translation() << 700, 100, 0;
  for (int i = 0; i < stations; ++i) {
    Eigen::Isometry3d T_bf = randomPose(rng, spread, 150.0);
    T_bf.translation() += Eigen::Vector3d(700, 100, 500);
    Eigen::Isometry3d T_ct = s.X.inverse() * T_bf.inverse() * T_base_target;
    Vector6d d;
    for (int k = 0; k < 6; ++k) d[k] = (k < 3 ? sigma_mm : sigma_rad) * g(rng);
    s.T_base_flange.push_back(T_bf);
    s.T_camera_target.push_back(perturbLeft(T_ct, d));
  }
  return s;
}

double handEyeTranslationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

// cv::calibrateHandEye on the same stations; X = T_flange_camera (OpenCV's cam2gripper).
Eigen::Isometry3d openCvHandEye(const std::vector<Eigen::Isometry3d>& T_base_flange,
                                const std::vector<Eigen::Isometry3d>& T_camera_target,
                                cv::HandEyeCalibrationMethod method) {
  std::vector<cv::Mat> R_g2b, t_g2b, R_t2c, t_t2c;
  for (size_t i = 0; i < T_base_flange.size(); ++i) {
    // Separate Mats: eigen2cv writes into an allocated Mat in place.
    cv::Mat Rg, tg, Rc, tc;
    cv::eigen2cv(Eigen::Matrix3d(T_base_flange[i].linear()), Rg);
    cv::eigen2cv(Eigen::Vector3d(T_base_flange[i].translation()), tg);
    cv::eigen2cv(Eigen::Matrix3d(T_camera_target[i].linear()), Rc);
    cv::eigen2cv(Eigen::Vector3d(T_camera_target[i].translation()), tc);
    R_g2b.push_back(Rg);
    t_g2b.push_back(tg);
    R_t2c.push_back(Rc);
    t_t2c.push_back(tc);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R, t, method);
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(t, te);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Re;
  X.translation() = te;
  return X;
}

TEST(HandEyeTcpTouch, RecoversRigidTransformUnderNoise) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = randomPose(rng, M_PI, 500.0);
    std::vector<Eigen::Vector3d> pc, pb, pb_noisy;
    for (int i = 0; i < 10; ++i) {  // seed 003 touched 10 points
      pc.emplace_back(150 * u(rng), 150 * u(rng), 500 + 150 * u(rng));
      pb.push_back(T * pc.back());
      pb_noisy.push_back(pb.back() + 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    Eigen::Isometry3d est;
    double rms = 0;
    ASSERT_EQ(handEyeTcpTouch(pc, pb, &est, &rms), 1);
    EXPECT_LT(handEyeTranslationError(est, T), 1e-9);
    EXPECT_LT(rotationAngleBetween(est, T), 1e-12);
    EXPECT_LT(rms, 1e-9);
    ASSERT_EQ(handEyeTcpTouch(pc, pb_noisy, &est, &rms), 1);
    EXPECT_LT(handEyeTranslationError(est, T), 0.5);
    EXPECT_LT(rotationAngleBetween(est, T), 0.1 * kRadPerDeg);
    EXPECT_GT(rms, 0.05);
    EXPECT_GT(est.linear().determinant(), 0.0);
  }
}

TEST(HandEyeTcpTouch, FixesReflectionForPlanarPointsAndRefusesCollinear) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Isometry3d T = randomPose(rng, M_PI, 500.0);
  std::vector<Eigen::Vector3d> pc, pb, line_c, line_b;
  for (int i = 0; i < 6; ++i) {
    pc.emplace_back(100 * u(rng), 100 * u(rng), 400.0);  // coplanar: SVD sees a reflection too
    pb.push_back(T * pc.back());
    line_c.emplace_back(10.0 * i, 0, 400);
    line_b.push_back(T * line_c.back());
  }
  Eigen::Isometry3d est;
  ASSERT_EQ(handEyeTcpTouch(pc, pb, &est), 1);
  EXPECT_NEAR(est.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT(rotationAngleBetween(est, T), 1e-10);
  EXPECT_EQ(handEyeTcpTouch(line_c, line_b, &est), 0);
}

TEST(HandEyeMotions, ExactStationsSatisfyAXEqualsXB) {
  std::mt19937_64 rng(testing::seedFromTestName());
  const Session s = makeSession(rng, 8, 0.6, 0.0, 0.0);
  std::vector<HandEyeMotion> motions;
  ASSERT_GT(handEyeMotionPairs(s.T_base_flange, s.T_camera_target, &motions), 10);
  for (const auto& m : motions) EXPECT_TRUE((m.A * s.X).isApprox(s.X * m.B, 1e-9));
}

TEST(HandEyeParkMartinAndTsai, RecoverKnownAnswerExactlyAndUnderNoise) {
  std::mt19937_64 rng(testing::seedFromTestName());
  for (int trial = 0; trial < 20; ++trial) {
    for (double sigma : {0.0, 1.0}) {
      // Noise: 0.05 deg and 0.3 mm per camera pose at sigma = 1; station orientations
      // spread over +-0.9 rad.
      const Session s = makeSession(rng, 12, 0.9, sigma * 0.05 * kRadPerDeg, sigma * 0.3);
      std::vector<HandEyeMotion> motions;
      ASSERT_GT(handEyeMotionPairs(s.T_base_flange, s.T_camera_target, &motions), 20);
      Eigen::Isometry3d X_park, X_tsai;
      ASSERT_EQ(handEyeParkMartin(motions, &X_park), 1);
      ASSERT_EQ(handEyeTsai(motions, &X_tsai), 1);
      const double rot_tol = sigma == 0.0 ? 1e-9 : 0.2 * kRadPerDeg;
      const double t_tol = sigma == 0.0 ? 1e-6 : 2.0;
      EXPECT_LT(rotationAngleBetween(X_park, s.X), rot_tol);
      EXPECT_LT(handEyeTranslationError(X_park, s.X), t_tol);
      EXPECT_LT(rotationAngleBetween(X_tsai, s.X), rot_tol);
      EXPECT_LT(handEyeTranslationError(X_tsai, s.X), t_tol);
    }
  }
}

TEST(HandEyeMotions, FilteringSmallRotationPairsKeepsAccuracy) {
  // Stations in clusters of near-identical orientation (0.2 deg apart), as when an
  // operator jogs the arm in translation only: pairs within a cluster carry noise only.
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> g(0.0, 1.0);
  Session s = makeSession(rng, 4, 0.6, 0.0, 0.0);
  Session clustered{s.X, {}, {}};
  Eigen::Isometry3d T_base_target = s.T_base_flange[0] * s.X * s.T_camera_target[0];
  for (const auto& T_bf : s.T_base_flange) {
    for (int k = 0; k < 4; ++k) {
      Eigen::Isometry3d T = perturbLeft(T_bf, (Vector6d() << 30 * g(rng), 30 * g(rng), 30 * g(rng),
                                               0.002 * g(rng), 0.002 * g(rng), 0.002 * g(rng))
                                                  .finished());
      Vector6d d;
      for (int i = 0; i < 6; ++i) d[i] = (i < 3 ? 0.5 : 0.1 * kRadPerDeg) * g(rng);
      clustered.T_base_flange.push_back(T);
      clustered.T_camera_target.push_back(
          perturbLeft(s.X.inverse() * T.inverse() * T_base_target, d));
    }
  }
  std::vector<HandEyeMotion> filtered;
  HandEyeMotionOptions options;
  ASSERT_GE(
      handEyeMotionPairs(clustered.T_base_flange, clustered.T_camera_target, &filtered, options),
      20);
  Eigen::Isometry3d X;
  ASSERT_EQ(handEyeParkMartin(filtered, &X), 1);
  ::testing::Test::RecordProperty("park_rotation_error_deg",
                                  std::to_string(rotationAngleBetween(X, s.X) / kRadPerDeg));
  EXPECT_LT(rotationAngleBetween(X, s.X), 0.15 * kRadPerDeg);
  EXPECT_LT(handEyeTranslationError(X, s.X), 2.0);
  ASSERT_EQ(handEyeTsai(filtered, &X), 1);
  EXPECT_LT(rotationAngleBetween(X, s.X), 0.15 * kRadPerDeg);
  EXPECT_LT(handEyeTranslationError(X, s.X), 2.0);
  // For the record: OpenCV 4.6 on the same stations (consecutive pairs, unfiltered).
  for (auto method : {cv::CALIB_HAND_EYE_TSAI, cv::CALIB_HAND_EYE_PARK}) {
    const Eigen::Isometry3d X_cv =
        openCvHandEye(clustered.T_base_flange, clustered.T_camera_target, method);
    ::testing::Test::RecordProperty(
        "opencv_method_" + std::to_string(method) + "_rotation_error_deg",
        std::to_string(rotationAngleBetween(X_cv, s.X) / kRadPerDeg));
    ::testing::Test::RecordProperty(
        "opencv_method_" + std::to_string(method) + "_translation_error_mm",
        std::to_string(handEyeTranslationError(X_cv, s.X)));
  }
}

// Ours against cv::calibrateHandEye (PARK, TSAI, HORAUD, DANIILIDIS) on the same
// well-spread stations, where OpenCV 4.6 behaves: the answers must agree. ANDREFF is
// left out: in 4.6 it can return NaN (reference.md).
TEST(HandEyeParkMartinAndTsai, AgreeWithOpenCvCalibrateHandEyeOnWellSpreadStations) {
  std::mt19937_64 rng(testing::seedFromTestName());
  for (int trial = 0; trial < 10; ++trial) {
    const Session s = makeSession(rng, 12, 0.8, 0.05 * kRadPerDeg, 0.2);
    std::vector<HandEyeMotion> motions;
    handEyeMotionPairs(s.T_base_flange, s.T_camera_target, &motions);
    Eigen::Isometry3d X_park, X_tsai;
    ASSERT_EQ(handEyeParkMartin(motions, &X_park), 1);
    ASSERT_EQ(handEyeTsai(motions, &X_tsai), 1);
    for (auto method : {cv::CALIB_HAND_EYE_PARK, cv::CALIB_HAND_EYE_TSAI, cv::CALIB_HAND_EYE_HORAUD,
                        cv::CALIB_HAND_EYE_DANIILIDIS}) {
      const Eigen::Isometry3d X_cv = openCvHandEye(s.T_base_flange, s.T_camera_target, method);
      ASSERT_TRUE(X_cv.matrix().allFinite()) << method;
      EXPECT_LT(rotationAngleBetween(X_cv, s.X), 0.2 * kRadPerDeg) << method;
      EXPECT_LT(rotationAngleBetween(X_cv, X_park), 0.2 * kRadPerDeg) << method;
      EXPECT_LT(handEyeTranslationError(X_cv, X_park), 3.0) << method;
      EXPECT_LT(handEyeTranslationError(X_cv, X_tsai), 3.0) << method;
    }
  }
}

TEST(HandEyePoseList, RoundTripsAndNamesTheMalformedField) {
  const auto dir = testing::scratchDir();
  std::mt19937_64 rng(testing::seedFromTestName());
  const Session s = makeSession(rng, 3, 0.6, 0.0, 0.0);
  HandEyePoseList list;
  list.T_base_flange = s.T_base_flange;
  list.T_camera_target = s.T_camera_target;
  list.p_camera_touch = {{1, 2, 3}, {4, 5, 6}};
  list.p_base_touch = {{7, 8, 9}, {10, 11, 12}};
  writeHandEyePoseList(dir / "poses.json", list);
  const HandEyePoseList back = readHandEyePoseList(dir / "poses.json");
  ASSERT_EQ(back.T_base_flange.size(), 3u);
  EXPECT_TRUE(back.T_camera_target[2].isApprox(s.T_camera_target[2], 1e-12));
  EXPECT_EQ(back.p_base_touch[1], Eigen::Vector3d(10, 11, 12));

  const auto expectField = [&](const std::string& text, const std::string& field) {
    std::ofstream(dir / "bad.json") << text;
    try {
      readHandEyePoseList(dir / "bad.json");
      ADD_FAILURE() << "expected InputError for " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  const std::string good = R"({"position_mm": [0, 0, 0], "quaternion_wxyz": [1, 0, 0, 0]})";
  expectField(
      R"({"stations": [{"T_base_flange": )" + good + R"(, "T_camera_target": )" + good +
          R"(}, {"T_base_flange": {"position_mm": [0, 0], "quaternion_wxyz": [1, 0, 0, 0]}}]})",
      "stations[1].T_base_flange.position_mm");
  expectField(R"({"stations": [{"T_base_flange": )" + good + "}]}", "stations[0].T_camera_target");
  expectField(R"({"touches": [{"p_camera_mm": [1, 2, 3], "p_base_mm": [1, "x", 3]}]})",
              "touches[0].p_base_mm");
  expectField(R"({"units": "m", "touches": []})", "units");
  expectField(R"({})", "stations");
}

}  // namespace
}  // namespace vdock
