#pragma once
// The peer a user would pick instead of the coloured-sphere marker: an AprilTag 3
// (tag36h11) printed on the marker box's face toward the camera, centred on it,
// detected in the LEFT image only. The image is first undistorted to the pinhole
// model of the calibration (cv::remap, maps computed once); the tag's pose comes from
// AprilTag's estimate_tag_pose with the known tag size (edge of the black square),
// which solves both poses of the planar ambiguity and returns the one with the lower
// object-space error. T_left_marker = T_left_tag * T_tag_marker, the tag frame being
// the marker frame moved to the box face's centre (x right, y down, z into the box).
// Reports fitness = 1 for a decoded tag with the expected id, 0 otherwise.

#include <memory>

#include <opencv2/core.hpp>

#include "estimate/marker_pose_estimator.h"

namespace vdock {

struct AprilTagOptions {
  int tag_id = 0;
  double tag_size_mm = 50.0;
  double quad_decimate = 1.0;  // AprilTag's detector options
  int max_hamming = 1;
};

class AprilTagEstimator : public MarkerPoseEstimator {
 public:
  // Throws InputError when the marker has no box (nowhere to print the tag).
  AprilTagEstimator(const StereoRig& rig, const MarkerModel& model, const AprilTagOptions& options);
  ~AprilTagEstimator() override;

  PoseEstimate estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) override;
  PoseEstimate missingFrame() override { return {}; }
  void reset() override {}
  std::string name() const override { return "apriltag"; }

 private:
  struct Detector;
  std::unique_ptr<Detector> detector_;
  PinholeCamera left_;
  AprilTagOptions options_;
  Eigen::Isometry3d T_tag_marker_ = Eigen::Isometry3d::Identity();
  cv::Mat map1_, map2_;
};

}  // namespace vdock
