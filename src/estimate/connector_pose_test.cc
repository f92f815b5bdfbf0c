#include "estimate/connector_pose.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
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
// depth in whole millimetres: the plane's, bore_depth_mm deeper inside the bore,
// times depth_scale; rim pixels keep their depth only every rim_depth_every-th pixel.
struct DepthDrawing {
  double bore_depth_mm = 40.0;
  double depth_scale = 1.0;
  int rim_depth_every = 1;
  double plate_behind_mm = 0.0;  // the plate round the rim this much behind the face
  bool uniform_grey = false;     // every pixel the same grey: no colour edge at all
};

void drawPlanarConnector(const PinholeCamera& cam, const ConnectorModel& m,
                         const Eigen::Isometry3d& T, cv::Mat* gray, cv::Mat* depth,
                         const DepthDrawing& how = {}) {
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
      gray->at<uint8_t>(v, u) = static_cast<uint8_t>(how.uniform_grey ? 120 : sum / (s * s));
      const Eigen::Vector3d r = cam.pixelToRay(Eigen::Vector2d(u, v));
      const Eigen::Vector3d n = T.linear().col(2);
      const double z = n.dot(T.translation()) / n.dot(r);
      const Eigen::Vector3d p = Ti * (z * r);
      const double rr = std::hypot(p.x(), p.y());
      double d = (z + (rr < m.boreRadiusMm()     ? how.bore_depth_mm
                       : rr >= m.outerRadiusMm() ? how.plate_behind_mm
                                                 : 0.0)) *
                 how.depth_scale;
      const bool on_rim = rr >= m.boreRadiusMm() && rr < m.outerRadiusMm();
      if (on_rim && (u + v * cam.width()) % how.rim_depth_every != 0) d = 0;
      depth->at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(d));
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
  EXPECT_TRUE(p.detected) << p.reason;
  EXPECT_EQ(p.depth_mode, "plane");
  EXPECT_NEAR(p.bore_depth_mm, 40.0, 2.0);
  // Its uncertainty: finite, small, and the true error within 3 sigma.
  ASSERT_TRUE(std::isfinite(p.position_sigma_mm));
  EXPECT_LT(p.position_sigma_mm, 1.0);
  EXPECT_LT(p.rotation_sigma_deg, 1.0);
  EXPECT_LT((p.T_camera_connector.translation() - truth.translation()).norm(),
            3 * p.position_sigma_mm);
  // Without depth the same detection still gives a pose, only less precise.
  const ConnectorPose c = estimateConnectorPose(d, gray, cv::Mat(), cam, m);
  ASSERT_TRUE(c.valid);
  EXPECT_TRUE(c.detected) << c.reason;
  EXPECT_FALSE(c.depth_used);
  EXPECT_EQ(c.depth_reason, "no depth image");
  EXPECT_GT(c.position_sigma_mm, p.position_sigma_mm);
  EXPECT_LT((c.T_camera_connector.translation() - truth.translation()).norm(), 10.0);
}

TEST(ConnectorPose, AColourPoseWhoseScaleDisagreesWithTheDepthIsNotDetected) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(-12, 3, 2, Eigen::Vector3d(-20, 15, 410));
  cv::Mat gray, depth;
  DepthDrawing how;
  how.depth_scale = 1.25;  // the depth says 512 mm where the colour says 410 mm
  drawPlanarConnector(cam, m, T, &gray, &depth, how);
  const ConnectorDetection d = detectConnectorClassic(gray, m);
  ASSERT_TRUE(d.detected);
  const ConnectorPose p = estimateConnectorPose(d, gray, depth, cam, m);
  EXPECT_TRUE(p.valid);      // the colour-only pose exists ...
  EXPECT_FALSE(p.detected);  // ... but is not reported
  EXPECT_NE(p.reason.find("colour-only pose at z 41"), std::string::npos) << p.reason;
  EXPECT_NE(p.depth_reason.find("rim radius"), std::string::npos) << p.depth_reason;
  EXPECT_NEAR(p.depth_minus_pose_mm, 0.25 * 410, 10.0);
  EXPECT_TRUE(std::isnan(p.position_sigma_mm));
}

TEST(ConnectorPose, AFlatRingWithoutABoreHoleIsNotAConnector) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(20, -2, 4, Eigen::Vector3d(10, -30, 380));
  cv::Mat gray, depth;
  DepthDrawing how;
  how.bore_depth_mm = 0;  // a ring printed on a flat plate
  drawPlanarConnector(cam, m, T, &gray, &depth, how);
  const ConnectorDetection d = detectConnectorClassic(gray, m);
  ASSERT_TRUE(d.detected);
  const ConnectorPose p = estimateConnectorPose(d, gray, depth, cam, m);
  EXPECT_FALSE(p.detected);
  EXPECT_NE(p.reason.find("bore"), std::string::npos) << p.reason;
}

TEST(ConnectorPose, SparseRimDepthThatAgreesSetsTheColourPosesDistance) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(70, 4, -3, Eigen::Vector3d(25, 10, 450));
  cv::Mat gray, depth;
  DepthDrawing how;
  how.rim_depth_every = 37;  // too few rim pixels for the plane, enough for the scale
  drawPlanarConnector(cam, m, T, &gray, &depth, how);
  const ConnectorDetection d = detectConnectorClassic(gray, m);
  ASSERT_TRUE(d.detected);
  const ConnectorPose p = estimateConnectorPose(d, gray, depth, cam, m);
  ASSERT_TRUE(p.detected) << p.reason;
  EXPECT_EQ(p.depth_mode, "scale");
  EXPECT_NE(p.depth_reason.find("rim plane"), std::string::npos) << p.depth_reason;
  EXPECT_GE(p.scale_pixels, 30);
  const Eigen::Isometry3d truth = canonicalConnectorPose(T, m);
  const double err = (p.T_camera_connector.translation() - truth.translation()).norm();
  EXPECT_LT(err, 3 * p.position_sigma_mm);
  EXPECT_LT(err, 2.0);
  EXPECT_LT(rotationAngleBetween(p.T_camera_connector, truth), 3 * p.rotation_sigma_deg * kDeg);
}

// A coarse detection (a learned detector's own ellipse) whose size is 25 % off: the
// colour-only pose's scale disagrees with the depth.
ConnectorDetection coarseDetection(const PinholeCamera& cam, const ConnectorModel& m,
                                   const Eigen::Isometry3d& T, double size_factor) {
  ConnectorDetection d = exactDetection(cam, m, T);
  std::vector<cv::Point2f> ring;
  for (int k = 0; k < 72; ++k) {
    const double t = 2 * M_PI * k / 72;
    const Eigen::Vector2d uv = cam.project(
        T * Eigen::Vector3d(m.outerRadiusMm() * std::cos(t), m.outerRadiusMm() * std::sin(t), 0));
    ring.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  d.rim_ellipse = cv::fitEllipse(ring);
  d.rim_ellipse.size.width *= static_cast<float>(size_factor);
  d.rim_ellipse.size.height *= static_cast<float>(size_factor);
  d.bore_ellipse = d.rim_ellipse;
  const float ratio = static_cast<float>(m.boreRadiusMm() / m.outerRadiusMm());
  d.bore_ellipse.size.width *= ratio;
  d.bore_ellipse.size.height *= ratio;
  d.center_px = Eigen::Vector2d(d.rim_ellipse.center.x, d.rim_ellipse.center.y);
  // The slot points on the scaled ellipses (the scale error the colour-only pose takes).
  for (size_t k = 0; k < d.slot_px.size(); ++k) {
    d.slot_px[k] = d.center_px + size_factor * (d.slot_px[k] - d.center_px);
    d.slot_inner_px[k] = d.center_px + size_factor * (d.slot_inner_px[k] - d.center_px);
  }
  for (int k = 0; k < 90; ++k) {
    const double phi = 2 * M_PI * k / 90;
    const double a = 0.5 * d.rim_ellipse.size.width;
    d.rim_edge_px.push_back(d.center_px + a * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    d.bore_edge_px.push_back(d.center_px +
                             ratio * a * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
  }
  d.edge_sigma_px = 3.0;
  return d;
}

TEST(ConnectorPose, ACoarseDetectionOfTheWrongSizeIsReseededAtTheDepthsRimSize) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(25, 3, -4, Eigen::Vector3d(30, -15, 420));
  cv::Mat gray, depth;
  DepthDrawing how;
  how.plate_behind_mm = 30;
  drawPlanarConnector(cam, m, T, &gray, &depth, how);
  const ConnectorDetection coarse = coarseDetection(cam, m, T, 1.25);
  ConnectorPoseOptions off;
  off.reseed_coarse_with_depth = false;
  const ConnectorPose before = estimateConnectorPose(coarse, gray, depth, cam, m, off);
  EXPECT_FALSE(before.detected);  // the coarse ellipse's scale: refused by the depth
  EXPECT_EQ(before.edges, "coarse");
  const ConnectorPose p = estimateConnectorPose(coarse, gray, depth, cam, m);
  ASSERT_TRUE(p.detected) << p.reason;
  EXPECT_EQ(p.edges, "reseeded");
  EXPECT_EQ(p.depth_mode, "plane");
  const Eigen::Isometry3d truth = canonicalConnectorPose(T, m);
  const double err = (p.T_camera_connector.translation() - truth.translation()).norm();
  EXPECT_LT(err, 0.3);
  EXPECT_LT(err, 3 * p.position_sigma_mm);
  EXPECT_LT(rotationAngleBetween(p.T_camera_connector, truth) / kDeg, 0.5);
}

TEST(ConnectorPose, WithoutColourEdgesTheRimIsFoundInTheDepthAlone) {
  const PinholeCamera cam = d435iColour();
  const ConnectorModel m = seedConnector();
  const Eigen::Isometry3d T = pose(-40, -4, 3, Eigen::Vector3d(-25, 20, 380));
  cv::Mat gray, depth;
  DepthDrawing how;
  how.plate_behind_mm = 30;
  how.uniform_grey = true;
  drawPlanarConnector(cam, m, T, &gray, &depth, how);
  const ConnectorDetection coarse = coarseDetection(cam, m, T, 0.8);
  const ConnectorPose p = estimateConnectorPose(coarse, gray, depth, cam, m);
  ASSERT_TRUE(p.detected) << p.reason;
  EXPECT_EQ(p.edges, "depth");
  EXPECT_EQ(p.depth_mode, "circle");
  const Eigen::Isometry3d truth = canonicalConnectorPose(T, m);
  const double err = (p.T_camera_connector.translation() - truth.translation()).norm();
  // Whole-pixel depth boundaries at 380 mm (0.62 mm a pixel): about half a pixel.
  EXPECT_LT(err, 0.6);
  EXPECT_LT(err, 3 * p.position_sigma_mm);
  EXPECT_LT(p.position_sigma_mm, 1.0);
  EXPECT_LT(std::acos(std::clamp(p.T_camera_connector.linear().col(2).dot(truth.linear().col(2)),
                                 -1.0, 1.0)) /
                kDeg,
            1.0);
  // No slots in a uniform grey image: the turn is reported unknown within the symmetry.
  EXPECT_GT(p.rotation_sigma_deg, 30.0);
  // Depth that shows no ring (a plain plate) gives no rim.
  cv::Mat flat(depth.size(), CV_16UC1, cv::Scalar(400));
  EXPECT_FALSE(estimateConnectorPose(coarse, gray, flat, cam, m).detected);
}

TEST(ConnectorPose, RejectsOptionsOutOfRangeNamingTheField) {
  ConnectorPoseOptions o;
  EXPECT_EQ(o.validate(), "");
  o.scale_tolerance = -1;
  EXPECT_NE(o.validate().find("scale_tolerance"), std::string::npos);
  const ConnectorDetection none;
  EXPECT_THROW(estimateConnectorPose(none, cv::Mat(), cv::Mat(), d435iColour(), seedConnector(), o),
               InputError);
}

}  // namespace
}  // namespace vdock
