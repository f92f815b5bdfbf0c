#pragma once
// A rigid pose in JSON, as vdock's files write it:
//   {"position_mm": [x, y, z], "quaternion_wxyz": [w, x, y, z]}
// The quaternion need not be unit (it is normalised) but must be finite and non-zero.

#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace vdock {

// Reads object[field]; throws InputError naming source and field, prefixed by `path`
// (e.g. "stations[2]." gives "stations[2].T_base_flange.quaternion_wxyz"), when it is
// missing or malformed.
Eigen::Isometry3d requirePose(const nlohmann::json& object, const std::string& field,
                              const std::string& source, const std::string& path = "");

nlohmann::json poseToJson(const Eigen::Isometry3d& T);

}  // namespace vdock
