#include "estimate/hand_eye_pose_list.h"

#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"

namespace vdock {

HandEyePoseList readHandEyePoseList(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throw InputError(source, "", "expected a JSON object");
  if (j.contains("units") && (!j["units"].is_string() || j["units"].get<std::string>() != "mm"))
    throw InputError(source, "units", "expected \"mm\"");
  HandEyePoseList list;
  if (j.contains("stations")) {
    const auto& s = j["stations"];
    if (!s.is_array()) throw InputError(source, "stations", "expected an array of stations");
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string where = "stations[" + std::to_string(i) + "]";
      if (!s[i].is_object()) throw InputError(source, where, "expected an object");
      list.T_base_flange.push_back(requirePose(s[i], "T_base_flange", source, where + "."));
      list.T_camera_target.push_back(requirePose(s[i], "T_camera_target", source, where + "."));
    }
  }
  if (j.contains("touches")) {
    const auto& t = j["touches"];
    if (!t.is_array()) throw InputError(source, "touches", "expected an array of point pairs");
    for (size_t i = 0; i < t.size(); ++i) {
      const std::string where = "touches[" + std::to_string(i) + "]";
      if (!t[i].is_object()) throw InputError(source, where, "expected an object");
      for (const char* name : {"p_camera_mm", "p_base_mm"}) {
        const auto& v = t[i].contains(name) ? t[i][name] : nlohmann::json();
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
            !v[2].is_number())
          throw InputError(source, where + "." + name, "expected an array of 3 numbers");
        const Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
        if (!p.allFinite()) throw InputError(source, where + "." + name, "expected finite numbers");
        (std::string(name) == "p_camera_mm" ? list.p_camera_touch : list.p_base_touch).push_back(p);
      }
    }
  }
  if (j.contains("T_base_flange_at_touch"))
    list.T_base_flange_at_touch = requirePose(j, "T_base_flange_at_touch", source);
  if (list.T_base_flange.empty() && list.p_camera_touch.empty())
    throw InputError(source, "stations", "expected a non-empty \"stations\" or \"touches\" list");
  return list;
}

void writeHandEyePoseList(const std::filesystem::path& path, const HandEyePoseList& list) {
  nlohmann::json j = {{"units", "mm"}};
  if (!list.T_base_flange.empty()) {
    nlohmann::json stations = nlohmann::json::array();
    for (size_t i = 0; i < list.T_base_flange.size(); ++i)
      stations.push_back({{"T_base_flange", poseToJson(list.T_base_flange[i])},
                          {"T_camera_target", poseToJson(list.T_camera_target[i])}});
    j["stations"] = stations;
  }
  if (!list.p_camera_touch.empty()) {
    nlohmann::json touches = nlohmann::json::array();
    for (size_t i = 0; i < list.p_camera_touch.size(); ++i) {
      const auto& c = list.p_camera_touch[i];
      const auto& b = list.p_base_touch[i];
      touches.push_back(
          {{"p_camera_mm", {c.x(), c.y(), c.z()}}, {"p_base_mm", {b.x(), b.y(), b.z()}}});
    }
    j["touches"] = touches;
  }
  if (list.T_base_flange_at_touch)
    j["T_base_flange_at_touch"] = poseToJson(*list.T_base_flange_at_touch);
  writeJsonFile(path, j);
}

}  // namespace vdock
