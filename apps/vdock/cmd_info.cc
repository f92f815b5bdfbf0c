// `vdock check-calib` and `vdock check-marker`: read a calibration or marker file and
// print what vdock understood of it, so a user can verify their files before a run.

#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock::app {
namespace {

const CommandRegistration kCheckCalib("check-calib", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("check-calib", "Read a stereo calibration and print it as JSON");
  auto path = std::make_shared<std::string>();
  cmd->add_option("calib", *path, "stereo calibration (OpenCV YAML/JSON)")->required();
  cmd->callback([path] {
    const StereoRig rig = readStereoRig(*path);
    const Eigen::Vector3d t = rig.T_right_left.translation();
    nlohmann::json j = {{"image_size", {rig.left.width(), rig.left.height()}},
                        {"fx_left", rig.left.fx()},
                        {"fy_left", rig.left.fy()},
                        {"fx_right", rig.right.fx()},
                        {"baseline_mm", rig.baselineMm()},
                        {"T_mm", {t.x(), t.y(), t.z()}}};
    std::cout << j.dump() << "\n";
  });
});

const CommandRegistration kCheckMarker("check-marker", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("check-marker", "Read a marker model and print it as JSON");
  auto path = std::make_shared<std::string>();
  cmd->add_option("marker", *path, "marker model (JSON)")->required();
  cmd->callback([path] {
    const MarkerModel m = readMarkerModel(*path);
    nlohmann::json spheres = nlohmann::json::array();
    for (const auto& s : m.spheres)
      spheres.push_back({{"color", m.colors[s.color].name},
                         {"center_mm", {s.center_mm.x(), s.center_mm.y(), s.center_mm.z()}},
                         {"radius_mm", s.radius_mm}});
    std::cout << nlohmann::json{{"spheres", spheres}}.dump() << "\n";
  });
});

}  // namespace
}  // namespace vdock::app
