#pragma once
// A stereo image set with ground truth, as tools/cycles/stereo writes it (format
// "vdock-stereo-set-1", docs/validation_sets.md): a folder with truth.json, the
// calibration and marker files it names, and the image pairs of its frames.
//
//   truth.json: {"format": "vdock-stereo-set-1", "stereo": "stereo.yaml",
//                "marker": "marker.json",
//                "frames": [{"id": "0000", "left": "left/0000.jpg", "right": "right/0000.jpg",
//                            "T_left_marker": {"position_mm": [...], "quaternion_wxyz": [...]},
//                            "ftu": 20, "lux": 1100, "leds": "on", ...}, ...]}
// Other fields of a frame (water, sensor, LED currents) are carried for the reader and
// ignored here. A folder without truth.json whose subfolders hold sets is read as the
// list of those sets (sorted by name).
//
// Throws InputError naming the file and the field on anything missing or malformed
// (no truth.json anywhere, an unknown format, a frame whose image file does not exist,
// duplicate frame ids); nothing is read lazily, so a run never fails half-way.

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
