#pragma once
// The interface every stereo marker pose estimator offers, and the factory the
// command-line tool uses. An estimator keeps state between frames (the RM-GA's
// population); reset() forgets it.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/pose_estimate.h"
#include "target/marker_model.h"

namespace vdock {

class MarkerPoseEstimator {
 public:
  virtual ~MarkerPoseEstimator() = default;
  // One stereo frame of 8-bit BGR images whose sizes match the calibration.
  virtual PoseEstimate estimate(const cv::Mat& left_bgr, const cv::Mat& right_bgr) = 0;
  // A frame that did not arrive: the estimator keeps its state and reports no detection.
  virtual PoseEstimate missingFrame() = 0;
  virtual void reset() = 0;
  virtual std::string name() const = 0;
};

}  // namespace vdock
