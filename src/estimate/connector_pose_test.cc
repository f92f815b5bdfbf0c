#include "estimate/connector_pose.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

PinholeCamera d435iColour() {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = K(1, 1) = 613.8;
  K(0, 2) = 317.1;
  K(1, 2) = 248.8;
  return PinholeCamera(640, 480, K);
}

Eigen::Isometry3d pose(double yaw_deg, double pitch_deg, double roll_deg, Eigen::Vector3d t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(yaw_deg * kDeg, pitch_deg * kDeg, roll_deg * kDeg);
  T.translation() = t;
  return T;
}

// The detection a perfect detector would report: slot points projected exactly, in
// increasing image angle.
ConnectorDetection exactDetection(const PinholeCamera& cam, const ConnectorModel& m,
                                  const Eigen::Isometry3d& T) {
  ConnectorDetection d;
  d.detected = true;
  const Eigen::Vector2d c = cam.project(T.translation());
  d.center_px = c;
  struct Slot {
    double angle;
    Eigen::Vector2d outer, inner;
  };
  std::vector<Slot> slots;
  for (double a : m.slot_angles_deg) {
    const Eigen::Vector2d o = cam.project(T * m.frontFacePoint(m.outerRadiusMm(), a));
    const Eigen::Vector2d i = cam.project(T * m.frontFacePoint(m.boreRadiusMm(), a));
    slots.push_back({std::atan2(o.y() - c.y(), o.x() - c.x()), o, i});
  }
  std::sort(slots.begin(), slots.end(),
            [](const Slot& a, const Slot& b) { return a.angle < b.angle; });
  for (const auto& s : slots) {
    d.slot_px.push_back(s.outer);
    d.slot_inner_px.push_back(s.inner);
    d.slot_angle_rad.push_back(s.angle);
  }
  return d;
}

TEST(ConnectorPose, PnpOnExactSlotPointsRecoversTheCanonicalPose) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  for (double yaw : {-170.0, -65.0, 0.0, 40.0, 59.0, 61.0, 100.0, 179.0}) {
    const Eigen::Isometry3d T = pose(yaw, 4, -3, Eigen::Vector3d(40, -25, 380));
    const ConnectorPose p =
        estimateConnectorPose(exactDetection(cam, m, T), cv::Mat(), cv::Mat(), cam, m);
    ASSERT_TRUE(p.valid) << yaw;
    EXPECT_FALSE(p.depth_used);
    const Eigen::Isometry3d truth = canonicalConnectorPose(T, m);
    EXPECT_LT((p.T_camera_connector.translation() - truth.translation()).norm(), 1e-6) << yaw;
    EXPECT_LT(rotationAngleBetween(p.T_camera_connector, truth), 1e-8) << yaw;
    EXPECT_LT(p.reprojection_rms_px, 1e-6);
  }
}

TEST(ConnectorPose, UnequalSlotsFixTheYawWithoutSymmetry) {
  const PinholeCamera cam = d435iColour();
  ConnectorModel m = seedConnector();
  m.slot_angles_deg = {0, 100, 230};
  ASSERT_EQ(m.slotSymmetryDeg(), 360.0);
  for (double yaw : {-150.0, 10.0, 135.0}) {
    const Eigen::Isometry3d T = pose(yaw, -2, 5, Eigen::Vector3d(-30, 20, 420));
    const ConnectorPose p =
        estimateConnectorPose(exactDetection(cam, m, T), cv::Mat(), cv::Mat(), cam, m);
    ASSERT_TRUE(p.valid);
    EXPECT_LT(rotationAngleBetween(p.T_camera_connector, T), 1e-8) << yaw;
  }
}

TEST(ConnectorPose, CanonicalPoseHasTheXAxisNearestTheCameraX) {
  const ConnectorModel m = seedConnector();
  for (double yaw : {-179.0, -61.0, -59.0, 0.0, 59.0, 61.0, 119.0, 121.0}) {
    const Eigen::Isometry3d T = pose(yaw, 0, 0, Eigen::Vector3d(0, 0, 400));
    const Eigen::Isometry3d c = canonicalConnectorPose(T, m);
    const double yaw_c = std::atan2(c.linear()(1, 0), c.linear()(0, 0)) / kDeg;
    EXPECT_LE(std::fabs(yaw_c), 60.0 + 1e-9) << yaw;
    EXPECT_NEAR(std::remainder(yaw_c - yaw, 120.0), 0.0, 1e-9) << yaw;
    EXPECT_LT(rotationAngleBetween(canonicalConnectorPose(c, m), c), 1e-12);
    EXPECT_LT((c.linear().col(2) - T.linear().col(2)).norm(), 1e-12);
  }
}

TEST(ConnectorPose, NoDetectionGivesNoPose) {
  const ConnectorDetection none;
  EXPECT_FALSE(
      estimateConnectorPose(none, cv::Mat(), cv::Mat(), d435iColour(), seedConnector()).valid);
}

// A frame drawn without the renderer: every pixel's ray meets the front-face plane;
// grey from where it lands (bright rim, dark slots and bore, mid-grey plate) and
// depth in whole millimetres.
void drawPlanarConnector(const PinholeCamera& cam, const ConnectorModel& m,
                         const Eigen::Isometry3d& T, cv::Mat* gray, cv::Mat* depth) {
  *gray = cv::Mat(cam.height(), cam.width(), CV_8UC1);
  *depth = cv::Mat(cam.height(), cam.width(), CV_16UC1);
  const Eigen::Isometry3d Ti = T.inverse();
  const int s = 4;  // supersampling of the grey image
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      double sum = 0;
      for (int k = 0; k < s * s; ++k) {
        const Eigen::Vector2d uv(u + (k % s + 0.5) / s - 0.5, v + (k / s + 0.5) / s - 0.5);
        const Eigen::Vector3d r = Ti.linear() * cam.pixelToRay(uv), o = Ti.translation();
        const Eigen::Vector3d p = o - o.z() / r.z() * r;
        const double rr = std::hypot(p.x(), p.y());
        bool slot = false;
        for (double a : m.slot_angles_deg) {
          const double along = p.x() * std::cos(a * kDeg) + p.y() * std::sin(a * kDeg);
          const double across = -p.x() * std::sin(a * kDeg) + p.y() * std::cos(a * kDeg);
          slot |= along > 0 && std::fabs(across) < 0.5 * m.slot_width_mm;
        }
        sum += rr < m.boreRadiusMm() ? 20 : rr < m.outerRadiusMm() ? (slot ? 35 : 210) : 90;
      }
      gray->at<uint8_t>(v, u) = static_cast<uint8_t>(sum / (s * s));
      const Eigen::Vector3d r = cam.pixelToRay(Eigen::Vector2d(u, v));
      const Eigen::Vector3d n = T.linear().col(2);
      const double z = n.dot(T.translation()) / n.dot(r);
      depth->at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(z));
    }
}

TEST(ConnectorPose, DepthPlaneFixesTiltAndDistanceOfADrawnConnector) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(33, 4, -3, Eigen::Vector3d(35, -20, 390));
  cv::Mat gray, depth;
  drawPlanarConnector(cam, m, T, &gray, &depth);
  const ConnectorDetection d = detectConnectorClassic(gray, m);
  ASSERT_TRUE(d.detected);
  const ConnectorPose p = estimateConnectorPose(d, gray, depth, cam, m);
  ASSERT_TRUE(p.valid);
  ASSERT_TRUE(p.depth_used);
  const Eigen::Isometry3d truth = canonicalConnectorPose(T, m);
  // 1 mm depth steps over a few thousand rim pixels: far better than a millimetre.
  EXPECT_LT((p.T_camera_connector.translation() - truth.translation()).norm(), 0.2);
  EXPECT_LT(rotationAngleBetween(p.T_camera_connector, truth) / kDeg, 0.2);
  EXPECT_NEAR(p.rim_radius_mm, m.outerRadiusMm(), 0.5);
  EXPECT_LT(p.plane_rms_mm, 0.5);
  // Without depth the same detection still gives a pose, only less precise.
  const ConnectorPose c = estimateConnectorPose(d, gray, cv::Mat(), cam, m);
  ASSERT_TRUE(c.valid);
  EXPECT_FALSE(c.depth_used);
  EXPECT_LT((c.T_camera_connector.translation() - truth.translation()).norm(), 10.0);
}

}  // namespace
}  // namespace vdock
