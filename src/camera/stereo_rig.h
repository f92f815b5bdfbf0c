#pragma once
// A calibrated stereo pair. The left camera frame is the rig frame;
// x_right = R * x_left + T (the cv::stereoCalibrate convention), T in mm.

#include <filesystem>

#include <Eigen/Geometry>

#include "camera/pinhole_camera.h"

namespace vdock {

struct StereoRig {
  PinholeCamera left;
  PinholeCamera right;
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();

  double baselineMm() const { return T_right_left.translation().norm(); }
};

// Reads an OpenCV FileStorage file (YAML, JSON or XML, by content) with the fields
// image_width, image_height, K1, D1, K2, D2, R, T. Both cameras share the image size
// unless image_width2/image_height2 are given. Throws InputError naming the file and
// the field for anything missing, non-finite, singular or inconsistent.
StereoRig readStereoRig(const std::filesystem::path& path);

// Writes the same format (YAML when the extension is .yaml/.yml, JSON for .json).
void writeStereoRig(const std::filesystem::path& path, const StereoRig& rig);

// One camera, as RGB-D tools and vdock's camera.yaml store it: image_width,
// image_height, K, D.
PinholeCamera readCamera(const std::filesystem::path& path);
void writeCamera(const std::filesystem::path& path, const PinholeCamera& camera);

}  // namespace vdock
