#pragma once
// A stereo image set with ground truth, as tools/cycles/stereo writes it (format
// "vdock-stereo-set-1"): a folder with truth.json (the calibration and marker files, and per
// frame its id, left and right image, T_left_marker as a pose object and its conditions),
// or a folder of such sets (sorted by name). Throws InputError naming the file and the
// field on anything missing or malformed (no truth.json, unknown format, a missing image,
// duplicate ids); nothing is read lazily, so a run never fails half-way. The format in
// full: docs/validation_sets.md and docs/file_formats.md, "experiment/stereo_image_set.h".

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock::experiment {

struct StereoSetFrame {
  std::string id;
  std::filesystem::path left, right;  // absolute or relative to the working directory
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();  // the truth, mm
  double ftu = 0, lux = 0;
  std::string lighting;  // "day", "night" or "dark" (from lux when the frame omits it)
  bool leds = false;
  // Optional (empty / false when the frame omits them): each LED's current (mA, 0..16)
  // and whether the vehicle's lamp was on, which a re-render of the frame needs.
  std::vector<std::pair<std::string, double>> led_current_ma;
  bool lamp = false;
};

struct StereoImageSet {
  std::string name;  // the folder's name
  std::filesystem::path dir;
  StereoRig rig;
  MarkerModel marker;
  std::vector<StereoSetFrame> frames;
};

StereoImageSet readStereoImageSet(const std::filesystem::path& dir);

// One of a frame's images (8-bit BGR); throws InputError naming the file when it cannot
// be read or its size is not the camera's.
cv::Mat readSetImage(const std::filesystem::path& path, const PinholeCamera& cam);

// DIR itself when it holds truth.json, else every subfolder that does.
std::vector<StereoImageSet> readStereoImageSets(const std::filesystem::path& dir);

}  // namespace vdock::experiment
