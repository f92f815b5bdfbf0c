#pragma once
// A folder of RGB-D views of the refuelling connector with ground truth (camera.yaml,
// connector.json, truth.json: per view the colour and depth files, T_camera_connector as a
// pose object, in_seed_range, optional conditions; depth 16-bit PNG in mm, 0 = no data, the
// colour image's size), and the scores of a connector detector on it (`vdock
// evaluate-connector --images DIR`). Per view, cold: the detector, then estimateConnectorPose
// with the depth; detected (found and not refused by the depth), within_10mm, or a
// false_detection (detected, 10 mm or more off); attitude error up to the slots' symmetry.
// Failure: InputError naming the file and field. In full: docs/arm_design_notes.md.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "estimate/connector_pose.h"
#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock::experiment {

struct ConnectorImageView {
  std::string id;
  std::filesystem::path color_path, depth_path;
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();
  bool in_seed_range = true;
  nlohmann::json conditions = nlohmann::json::object();
};

struct ConnectorImageSet {
  std::filesystem::path dir;
  PinholeCamera camera;
  ConnectorModel model;
  std::vector<ConnectorImageView> views;  // sorted by id
};

// Reads the folder's camera, model and truth, and checks that every image file named
// in truth.json exists. Throws InputError naming the file and the field (e.g.
// "DIR/truth.json: field 'v0003.T_camera_connector.quaternion_wxyz': ...") on a
// missing file, a malformed or missing field, or an empty truth.json.
ConnectorImageSet readConnectorImageSet(const std::filesystem::path& dir);

struct RgbdImagePair {
  cv::Mat color;  // CV_8UC3 BGR or CV_8UC1
  cv::Mat depth;  // CV_16UC1, mm
};

// Reads one view's images. Throws InputError naming the image file when it cannot be
// read, has the wrong type, or its size differs from the camera's or the colour's.
RgbdImagePair readConnectorViewImages(const ConnectorImageSet& set, const ConnectorImageView& view);

// Seed 003's platform range around its origin pose (the connector face-parallel on the
// optical axis, nominal_z_mm ahead): |dx|, |dy|, |dz| <= 100 mm and both tilts of the
// connector axis a = R e_z within 5 deg, rx = atan2(-a_y, a_z), ry = asin(a_x) (the
// angles of R = Rx(rx) Ry(ry) Rz(slot yaw), the slot yaw being free), as the
// in_seed_range flag of tools/cycles/rgbd sets is defined.
bool inSeed003Range(const Eigen::Isometry3d& T_camera_connector, double nominal_z_mm = 400.0);

using ConnectorDetectFn = std::function<ConnectorDetection(const cv::Mat& image)>;

struct ConnectorViewScore {
  std::string view_id;
  bool in_seed_range = true;
  bool detected = false;
  bool depth_used = false;
  std::string depth_mode;         // ConnectorPose::depth_mode
  std::string reason;             // why not detected ("" when detected)
  double position_error_mm = 0;   // when detected
  double attitude_error_deg = 0;  // when detected; full attitude modulo the slot symmetry
  double axis_error_deg = 0;      // when detected; connector z axis only
  double position_sigma_mm = 0;   // when detected: the pose's own 1-sigma uncertainty
  double rotation_sigma_deg = 0;
  double slot_ambiguity = 1;  // when detected: ConnectorPose::slot_ambiguity
  double time_ms = 0;         // detection + pose, wall clock
  double cpu_ms = 0;          // detection + pose, process CPU time
  Eigen::Isometry3d T_estimate = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_truth = Eigen::Isometry3d::Identity();

  bool withinTolerance(double mm = 10.0) const { return detected && position_error_mm < mm; }
  bool falseDetection(double mm = 10.0) const { return detected && position_error_mm >= mm; }
  // Detected, and the true position and attitude errors within k of their sigmas.
  bool positionWithinSigmas(double k = 3.0) const {
    return detected && position_error_mm <= k * position_sigma_mm;
  }
  bool rotationWithinSigmas(double k = 3.0) const {
    return detected && attitude_error_deg <= k * rotation_sigma_deg;
  }
  bool withinSigmas(double k = 3.0) const {
    return positionWithinSigmas(k) && rotationWithinSigmas(k);
  }
};

// The score of a detection and the pose estimated from it (no timing).
ConnectorViewScore scoreConnectorPose(const ConnectorDetection& detection,
                                      const ConnectorPose& pose, const ConnectorModel& model,
                                      const Eigen::Isometry3d& T_camera_connector_truth);

// Runs `detect` and estimateConnectorPose on the view and scores them, with timing.
ConnectorViewScore scoreConnectorView(const ConnectorDetectFn& detect, const RgbdImagePair& images,
                                      const PinholeCamera& camera, const ConnectorModel& model,
                                      const Eigen::Isometry3d& T_camera_connector_truth);

// Headline figures of a group of scored views:
//   {"views", "detected", "within_10mm", "recall" (within_10mm / views),
//    "false_detections", "false_detection_rate" (false_detections / views), "depth_used",
//    "depth_modes": {"plane": n, "scale": n, "none": n} over the detected views,
//    "within_3_sigma_rate" (withinSigmas / detected; null when none), and its
//    "position_within_3_sigma_rate" and "rotation_within_3_sigma_rate" halves,
//    "position_sigma_mm", "rotation_sigma_deg": {...} over the detected views,
//    "refusals": {reason: count} of the views not detected,
//    "position_error_mm": {"median", "p95", "mean", "max"} over the detected views (null
//    when none), "attitude_error_deg": {...}, "axis_error_deg": {...},
//    "time_ms": {...}, "cpu_ms": {...}}.
nlohmann::json summarizeConnectorScores(const std::vector<ConnectorViewScore>& scores);

// summarizeConnectorScores of all views, of those in_seed_range and of the others:
// {"all": {...}, "inside_seed_range": {...}, "outside_seed_range": {...}}.
nlohmann::json summarizeConnectorScoresByRange(const std::vector<ConnectorViewScore>& scores);

// A score as a row of a sharded run (experiment/shard.h), every field, numbers exact; and
// back (throws InputError naming `source` and the field).
nlohmann::json connectorViewScoreJson(const ConnectorViewScore& score);
ConnectorViewScore connectorViewScoreFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace vdock::experiment
