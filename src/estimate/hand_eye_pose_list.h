#pragma once
// The pose-list file of a hand-eye calibration session (JSON, millimetres):
//
//   {"units": "mm",
//    "stations": [                                   (for AX = XB methods)
//      {"T_base_flange":   {"position_mm": [x, y, z], "quaternion_wxyz": [w, x, y, z]},
//       "T_camera_target": {"position_mm": [...],     "quaternion_wxyz": [...]}}, ...],
//    "touches": [                                    (for the TCP-touch method)
//      {"p_camera_mm": [x, y, z], "p_base_mm": [x, y, z]}, ...],
//    "T_base_flange_at_touch": {...}}                (optional: the arm pose while the
//                                                     camera measured the touch points)
//
// T_base_flange is what the arm controller reports; T_camera_target what the camera
// measured of a target fixed in the base frame (e.g. an ArUco board). Either list may be
// absent; both absent is an error.

#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace vdock {

struct HandEyePoseList {
  std::vector<Eigen::Isometry3d> T_base_flange;
  std::vector<Eigen::Isometry3d> T_camera_target;
  std::vector<Eigen::Vector3d> p_camera_touch;
  std::vector<Eigen::Vector3d> p_base_touch;
  std::optional<Eigen::Isometry3d> T_base_flange_at_touch;
};

// Throws InputError naming the file and the field (e.g. "stations[2].T_base_flange").
HandEyePoseList readHandEyePoseList(const std::filesystem::path& path);

void writeHandEyePoseList(const std::filesystem::path& path, const HandEyePoseList& list);

}  // namespace vdock
