#pragma once
// Draws a posed marker model over a camera image: each sphere's projected silhouette
// (circle) in its colour, and the marker axes; for overlays, videos and debugging.

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "target/marker_model.h"

namespace vdock {

void drawMarkerOverlay(const PinholeCamera& camera, const Eigen::Isometry3d& T_cam_marker,
                       const MarkerModel& model, bool detected, cv::Mat* bgr);

// Left and right side by side with a caption line.
cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right, const std::string& caption);

}  // namespace vdock
