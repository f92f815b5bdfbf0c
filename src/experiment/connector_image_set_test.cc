// Scoring of connector views against ground truth: the recall and false-detection
// counts, the percentiles, the seed-range split, and the set reader on the committed
// three-view fixture.

#include "experiment/connector_image_set.h"

#include <numbers>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/se3.h"

namespace vdock::experiment {
namespace {

ConnectorViewScore detectedAt(double position_error_mm, bool inside = true) {
  ConnectorViewScore s;
  s.detected = true;
  s.in_seed_range = inside;
  s.position_error_mm = position_error_mm;
  return s;
}

TEST(ConnectorScores, RecallCountsOnlyDetectionsWithin10mmAndFalseOnesCountAgainstAllViews) {
  std::vector<ConnectorViewScore> scores = {detectedAt(0.5), detectedAt(9.99), detectedAt(10.0),
                                            detectedAt(250.0), ConnectorViewScore{}};
  const nlohmann::json s = summarizeConnectorScores(scores);
  EXPECT_EQ(s["views"], 5);
  EXPECT_EQ(s["detected"], 4);
  EXPECT_EQ(s["within_10mm"], 2);
  EXPECT_DOUBLE_EQ(s["recall"].get<double>(), 0.4);
  EXPECT_EQ(s["false_detections"], 2);
  EXPECT_DOUBLE_EQ(s["false_detection_rate"].get<double>(), 0.4);
  // Median of the four detected errors (even count: mean of the middle two), p95 by
  // nearest rank is the largest of four.
  EXPECT_DOUBLE_EQ(s["position_error_mm"]["median"].get<double>(), 0.5 * (9.99 + 10.0));
  EXPECT_DOUBLE_EQ(s["position_error_mm"]["p95"].get<double>(), 250.0);
  EXPECT_TRUE(summarizeConnectorScores({})["recall"].is_null());
}

TEST(ConnectorScores, WithinThreeSigmaCountsDetectedViewsWhosePositionAndAttitudeBothFit) {
  std::vector<ConnectorViewScore> scores = {detectedAt(0.5), detectedAt(0.5), detectedAt(2.0),
                                            ConnectorViewScore{}};
  for (ConnectorViewScore& s : scores) {
    s.position_sigma_mm = 0.5;  // 3 sigma = 1.5 mm: the third is outside
    s.rotation_sigma_deg = 1.0;
    s.attitude_error_deg = 1.0;
  }
  scores[1].attitude_error_deg = 3.5;  // outside 3 sigma in rotation only
  const nlohmann::json s = summarizeConnectorScores(scores);
  EXPECT_DOUBLE_EQ(s["within_3_sigma_rate"].get<double>(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(s["position_within_3_sigma_rate"].get<double>(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s["rotation_within_3_sigma_rate"].get<double>(), 2.0 / 3.0);
  EXPECT_TRUE(summarizeConnectorScores({ConnectorViewScore{}})["within_3_sigma_rate"].is_null());
}

TEST(ConnectorScores, SplitsByTheSeedRangeFlag) {
  const nlohmann::json s = summarizeConnectorScoresByRange(
      {detectedAt(1, true), detectedAt(20, false), detectedAt(2, true)});
  EXPECT_EQ(s["all"]["views"], 3);
  EXPECT_EQ(s["inside_seed_range"]["within_10mm"], 2);
  EXPECT_EQ(s["outside_seed_range"]["false_detections"], 1);
}

TEST(ConnectorScores, SeedRangeIsTenCentimetresAndFiveDegreesOfAxisTilt) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(99, -99, 499);
  T.linear() = (Eigen::AngleAxisd(4.9 * kDeg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(-4.9 * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(170 * kDeg, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  EXPECT_TRUE(inSeed003Range(T));  // the slot yaw is free
  T.translation().z() = 501;
  EXPECT_FALSE(inSeed003Range(T));
  T.translation().z() = 400;
  T.linear() = Eigen::AngleAxisd(5.1 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_FALSE(inSeed003Range(T));
}

TEST(ConnectorImageSet, ReadsTheFixtureInIdOrderAndScoresTheTruthAsPerfect) {
  const ConnectorImageSet set =
      readConnectorImageSet(std::string(VDOCK_SOURCE_DIR) + "/tests/fixtures/cycles_rgbd_3views");
  ASSERT_EQ(set.views.size(), 3u);
  EXPECT_EQ(set.views[0].id, "v0000");
  EXPECT_EQ(set.views[2].id, "v0002");
  EXPECT_FALSE(set.views[2].in_seed_range);
  EXPECT_EQ(set.camera.width(), 640);
  EXPECT_DOUBLE_EQ(set.model.outer_diameter_mm, 60.0);
  for (const ConnectorImageView& v : set.views) {
    EXPECT_EQ(inSeed003Range(v.T_camera_connector), v.in_seed_range) << v.id;
    const RgbdImagePair images = readConnectorViewImages(set, v);
    EXPECT_EQ(images.depth.type(), CV_16UC1);
  }
  // A pose one slot step round the axis is the same connector pose.
  ConnectorDetection d;
  d.detected = true;
  ConnectorPose p;
  p.valid = true;
  p.detected = true;
  const Eigen::Isometry3d T = set.views[0].T_camera_connector;
  p.T_camera_connector = T * Eigen::AngleAxisd(2 * std::numbers::pi / 3, Eigen::Vector3d::UnitZ());
  const ConnectorViewScore s = scoreConnectorPose(d, p, set.model, T);
  EXPECT_NEAR(s.position_error_mm, 0.0, 1e-9);
  EXPECT_NEAR(s.attitude_error_deg, 0.0, 1e-6);
}

TEST(ConnectorImageSet, NamesTheFileOfAMissingSet) {
  try {
    readConnectorImageSet("/nonexistent/set");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/set"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vdock::experiment
