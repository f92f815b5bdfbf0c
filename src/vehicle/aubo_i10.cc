#include "vehicle/aubo_i10.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

}  // namespace

bool ArmModel::withinLimits(const JointVector& q, double margin) const {
  for (int i = 0; i < 6; ++i)
    if (!(q[i] >= q_min[i] + margin && q[i] <= q_max[i] - margin)) return false;
  return true;
}

ArmModel auboI10() {
  ArmModel arm;
  arm.dh = {DhLink{163.2, 0.0, kPi / 2, 0.0}, DhLink{0.0, 647.0, kPi, kPi / 2},
            DhLink{0.0, 600.5, kPi, 0.0},     DhLink{201.3, 0.0, -kPi / 2, -kPi / 2},
            DhLink{102.5, 0.0, kPi / 2, 0.0}, DhLink{94.0, 0.0, 0.0, 0.0}};
  arm.q_min = JointVector::Constant(-3.04);
  arm.q_max = JointVector::Constant(3.04);
  arm.max_speed << 150, 150, 150, 180, 180, 180;
  arm.max_speed *= kDegToRad;
  return arm;
}

ArmModel readArmModel(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throw InputError(source, "", "expected a JSON object");
  const std::string model = requireString(j, "model", source);
  if (model != "aubo_i10") throw InputError(source, "model", "expected \"aubo_i10\"");
  ArmModel arm = auboI10();
  arm.T_flange_tool = requirePose(j, "T_flange_tool", source);
  arm.T_flange_camera = requirePose(j, "T_flange_camera", source);
  if (j.contains("max_speed_deg_s")) {
    const auto& s = j["max_speed_deg_s"];
    if (!s.is_array() || s.size() != 6)
      throw InputError(source, "max_speed_deg_s", "expected an array of 6 positive numbers");
    for (int i = 0; i < 6; ++i) {
      if (!s[i].is_number() || !(s[i].get<double>() > 0.0))
        throw InputError(source, "max_speed_deg_s", "expected an array of 6 positive numbers");
      arm.max_speed[i] = s[i].get<double>() * kDegToRad;
    }
  }
  return arm;
}

void writeArmModel(const std::filesystem::path& path, const ArmModel& arm) {
  nlohmann::json speeds = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) speeds.push_back(arm.max_speed[i] / kDegToRad);
  writeJsonFile(path, {{"model", "aubo_i10"},
                       {"T_flange_tool", poseToJson(arm.T_flange_tool)},
                       {"T_flange_camera", poseToJson(arm.T_flange_camera)},
                       {"max_speed_deg_s", speeds}});
}

}  // namespace vdock
