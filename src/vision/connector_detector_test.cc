#include "vision/connector_detector.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/testing.h"

namespace vdock {
namespace {

// A fronto-parallel connector drawn with OpenCV (8x supersampled): bright rim, dark
// bore, dark slots, on a mid-grey plate with noise.
cv::Mat drawConnector(const ConnectorModel& m, cv::Point2d c, double px_per_mm, double yaw_deg,
                      uint64_t seed) {
  const int s = 8;
  cv::Mat big(480 * s, 640 * s, CV_8UC1, cv::Scalar(100));
  const cv::Point2d cs = c * s + cv::Point2d(s / 2.0 - 0.5, s / 2.0 - 0.5);
  const double k = px_per_mm * s;
  cv::circle(big, cs, cvRound(m.outerRadiusMm() * k), cv::Scalar(210), -1, cv::LINE_8);
  cv::circle(big, cs, cvRound(m.boreRadiusMm() * k), cv::Scalar(25), -1, cv::LINE_8);
  for (double a_deg : m.slot_angles_deg) {
    const double a = (a_deg + yaw_deg) * M_PI / 180.0;
    const cv::Point2d dir(std::cos(a), std::sin(a));
    const cv::Point2d mid = cs + dir * (0.5 * (m.outerRadiusMm() + m.boreRadiusMm()) * k);
    const cv::RotatedRect slot(
        mid,
        cv::Size2f(static_cast<float>((m.outerRadiusMm() - m.boreRadiusMm() + 2) * k),
                   static_cast<float>(m.slot_width_mm * k)),
        static_cast<float>(a * 180.0 / M_PI));
    cv::Point2f corners[4];
    slot.points(corners);
    std::vector<cv::Point> poly;
    for (const auto& p : corners) poly.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillConvexPoly(big, poly, cv::Scalar(30));
  }
  cv::Mat img;
  cv::resize(big, img, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  cv::Mat noise(img.size(), CV_16S);
  cv::theRNG().state = seed;
  cv::randn(noise, 0, 3);
  cv::Mat out;
  img.convertTo(out, CV_16S);
  out += noise;
  out.convertTo(img, CV_8U);
  return img;
}

TEST(ConnectorDetector, FindsRimCentreAndSlotsOfADrawnConnector) {
  const ConnectorModel m = seedConnector();
  const cv::Point2d c(301.3, 247.6);
  const double yaw_deg = 17.0;
  const cv::Mat img = drawConnector(m, c, 1.5, yaw_deg, testing::seedFromTestName());
  const ConnectorDetection d = detectConnectorClassic(img, m);
  ASSERT_TRUE(d.detected);
  EXPECT_NEAR(d.center_px.x(), c.x, 0.15);
  EXPECT_NEAR(d.center_px.y(), c.y, 0.15);
  EXPECT_NEAR(0.25 * (d.rim_ellipse.size.width + d.rim_ellipse.size.height), 45.0, 0.8);
  EXPECT_NEAR(0.25 * (d.bore_ellipse.size.width + d.bore_ellipse.size.height), 30.0, 0.8);
  ASSERT_EQ(d.slot_px.size(), 3u);
  // Slots in increasing image angle: 137, -103 and 17 degrees sort as -103, 17, 137.
  const double expected[3] = {-103.0, 17.0, 137.0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d.slot_angle_rad[k] * 180.0 / M_PI, expected[k], 0.5) << k;
    EXPECT_NEAR((d.slot_px[k] - Eigen::Vector2d(c.x, c.y)).norm(), 45.0, 1.0);
  }
  EXPECT_GT(d.score, 0.5);
}

TEST(ConnectorDetector, FindsAConnectorOfInvertedContrastDarkRimBrightBoreBrightSlots) {
  const ConnectorModel m = seedConnector();
  const cv::Point2d c(333.7, 221.2);
  const double yaw_deg = -41.0;
  const cv::Mat img = 255 - drawConnector(m, c, 1.5, yaw_deg, testing::seedFromTestName());
  const ConnectorDetection d = detectConnectorClassic(img, m);
  ASSERT_TRUE(d.detected);
  EXPECT_TRUE(d.slots_found);
  EXPECT_EQ(d.slot_polarity, -1);  // the slots are brighter than the rim
  EXPECT_NEAR(d.center_px.x(), c.x, 0.15);
  EXPECT_NEAR(d.center_px.y(), c.y, 0.15);
  ASSERT_EQ(d.slot_angle_rad.size(), 3u);
  // Slots at -41, 79 and 199 (= -161) degrees, in increasing image angle.
  const double expected[3] = {-161.0, -41.0, 79.0};
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(d.slot_angle_rad[k] * 180.0 / M_PI, expected[k], 0.5) << k;
}

TEST(ConnectorDetector, ReportsNothingOnAPlainPlate) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(100));
  cv::Mat noise(img.size(), CV_8UC1);
  cv::randu(noise, 0, 10);
  img += noise;
  EXPECT_FALSE(detectConnectorClassic(img, seedConnector()).detected);
}

TEST(ConnectorDetector, ReportsNothingForARingWithoutSlots) {
  ConnectorModel none = seedConnector();
  cv::Mat img = drawConnector(none, cv::Point2d(320, 240), 1.5, 0, 3);
  // The same ring but a model whose bore is much smaller: no pair has the ratio.
  ConnectorModel other = none;
  other.bore_diameter_mm = 20;
  EXPECT_FALSE(detectConnectorClassic(img, other).detected);
}

}  // namespace
}  // namespace vdock
