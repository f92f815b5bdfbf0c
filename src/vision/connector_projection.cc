#include "vision/connector_projection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace vdock {
namespace {

cv::RotatedRect fitProjected(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<cv::Point2f> cv_pts;
  for (const auto& p : pts)
    cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return cv::fitEllipse(cv_pts);
}

}  // namespace

ConnectorDetection projectConnector(const ConnectorModel& model,
                                    const Eigen::Isometry3d& T_camera_connector,
                                    const PinholeCamera& camera) {
  ConnectorDetection d;
  const Eigen::Vector3d origin = T_camera_connector.translation();
  if (origin.z() <= 1.0) return d;
  constexpr int kPoints = 180;
  int inside = 0;
  for (int k = 0; k < kPoints; ++k) {
    const double a_deg = 360.0 * k / kPoints;
    const Eigen::Vector3d po =
        T_camera_connector * model.frontFacePoint(model.outerRadiusMm(), a_deg);
    const Eigen::Vector3d pi =
        T_camera_connector * model.frontFacePoint(model.boreRadiusMm(), a_deg);
    if (po.z() <= 1.0 || pi.z() <= 1.0) return d;
    d.rim_edge_px.push_back(camera.project(po));
    d.bore_edge_px.push_back(camera.project(pi));
    inside += camera.inImage(d.rim_edge_px.back());
  }
  d.rim_ellipse = fitProjected(d.rim_edge_px);
  d.bore_ellipse = fitProjected(d.bore_edge_px);
  d.center_px = Eigen::Vector2d(d.rim_ellipse.center.x, d.rim_ellipse.center.y);
  struct Slot {
    double angle;
    Eigen::Vector2d outer, inner;
  };
  std::vector<Slot> slots;
  for (const double a_deg : model.slot_angles_deg) {
    Slot s;
    s.outer =
        camera.project(T_camera_connector * model.frontFacePoint(model.outerRadiusMm(), a_deg));
    s.inner =
        camera.project(T_camera_connector * model.frontFacePoint(model.boreRadiusMm(), a_deg));
    s.angle = std::atan2(s.outer.y() - d.center_px.y(), s.outer.x() - d.center_px.x());
    slots.push_back(s);
  }
  std::sort(slots.begin(), slots.end(),
            [](const Slot& a, const Slot& b) { return a.angle < b.angle; });
  for (const auto& s : slots) {
    d.slot_px.push_back(s.outer);
    d.slot_inner_px.push_back(s.inner);
    d.slot_angle_rad.push_back(s.angle);
  }
  d.score = static_cast<double>(inside) / kPoints;
  d.detected = camera.inImage(camera.project(origin));
  return d;
}

}  // namespace vdock
