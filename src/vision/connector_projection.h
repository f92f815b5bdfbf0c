#pragma once
// The detection a perfect detector would return for a connector at a known pose: the
// model's rim and bore circles and slot points projected into the image. Training
// labels for the learned detector and the reference of detector tests; estimation
// never calls it.

#include <Eigen/Geometry>

#include "camera/pinhole_camera.h"
#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock {

// Rim and bore ellipses fitted (cv::fitEllipse) to 180 projected points of each circle
// (also returned as the edge points), center_px the rim ellipse's centre, slot_px and
// slot_inner_px the projected slot centre lines at the outer and bore radius, ordered
// by image angle as the detector orders them. detected is true when the connector is
// in front of the camera and the projected centre of its front face lies in the image;
// score is the fraction of rim points inside the image.
ConnectorDetection projectConnector(const ConnectorModel& model,
                                    const Eigen::Isometry3d& T_camera_connector,
                                    const PinholeCamera& camera);

}  // namespace vdock
