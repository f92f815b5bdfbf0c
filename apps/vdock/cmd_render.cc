// `vdock render --scene scene.yaml --out DIR`: renders every frame of a scene with the
// underwater stereo simulator and writes what `vdock estimate` reads (L_*.png,
// R_*.png, stereo.yaml, marker.json) plus the ground truth (truth.json), which no
// estimator may read.
// `vdock render --like SET --out DIR`: vdock's twin of a stereo image set, frame for
// frame (experiment/stereo_set_twin.h).

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/stereo_set_twin.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"
#include "target/marker_model.h"

namespace vdock::app {
namespace {

struct RenderArgs {
  std::string scene, like;
  std::string out;
  uint64_t seed = 1;
};

void runTwin(const RenderArgs& args) {
  experiment::TwinOptions o;
  o.seed = args.seed;
  const int n = experiment::renderTwinSets(args.like, args.out, o, [](int done, int total) {
    if (done % 20 == 0 || done == total) std::cerr << "[" << done << "/" << total << "]\n";
  });
  std::cout << "rendered " << n << " stereo pair(s) like " << args.like << " to " << args.out
            << "\n";
}

void runRender(const RenderArgs& args) {
  const sim::Scene scene = sim::readScene(args.scene);
  const std::filesystem::path out(args.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(args.out, "", "cannot create output folder: " + ec.message());
  sim::StereoRenderer renderer(scene);
  nlohmann::json frames = nlohmann::json::array();
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    const sim::RenderedPair pair = renderer.render(scene.frames[i], i);
    char name[32];
    std::snprintf(name, sizeof(name), "%04zu.png", i);
    if (!cv::imwrite((out / ("L_" + std::string(name))).string(), pair.left) ||
        !cv::imwrite((out / ("R_" + std::string(name))).string(), pair.right))
      throw InputError(args.out, "", "cannot write images");
    const Eigen::Isometry3d T = scene.frames[i].T_left_marker();
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d t = T.translation();
    frames.push_back({{"index", i},
                      {"left", "L_" + std::string(name)},
                      {"right", "R_" + std::string(name)},
                      {"T_left_marker",
                       {{"position_mm", {t.x(), t.y(), t.z()}},
                        {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}}},
                      {"exposure_ms", pair.exposure.exposure_ms},
                      {"gain", pair.exposure.gain}});
  }
  writeStereoRig(out / "stereo.yaml", scene.rig);
  writeMarkerModel(out / "marker.json", scene.marker);
  nlohmann::json leds = nlohmann::json::object();
  for (const auto& [color, ma] : scene.light.led_current_ma) leds[color] = ma;
  const nlohmann::json truth = {{"scene", args.scene},
                                {"conditions",
                                 {{"turbidity_ftu", scene.water.turbidity_ftu},
                                  {"ambient_lux", scene.light.ambient_lux},
                                  {"led_current_ma", leds},
                                  {"lamp_flux_lm", scene.light.lamp.flux_lm},
                                  {"auto_exposure", scene.camera.auto_exposure},
                                  {"noise", scene.camera.noise},
                                  {"seed", scene.camera.seed}}},
                                {"frames", frames}};
  writeJsonFile(out / "truth.json", truth);
  const auto& tm = renderer.lastTimings();
  std::cout << "rendered " << scene.frames.size() << " stereo pair(s) to " << out.string()
            << " (last pair " << tm.total() << " ms)\n";
}

const CommandRegistration kRender("render", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("render", "Render a simulated underwater stereo sequence");
  auto args = std::make_shared<RenderArgs>();
  auto* scene = cmd->add_option("--scene", args->scene, "scene file (YAML, see docs/simulator.md)");
  auto* like = cmd->add_option("--like", args->like,
                               "a stereo image set (docs/validation_sets.md): render its frames "
                               "(rig, marker, pose, water, light) with vdock's simulator");
  scene->excludes(like);
  cmd->add_option("--seed", args->seed, "sensor noise seed (with --like)");
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->callback([args] {
    if (args->like.empty() && args->scene.empty())
      throw InputError("render", "--scene", "one of --scene or --like is required");
    args->like.empty() ? runRender(*args) : runTwin(*args);
  });
});

}  // namespace
}  // namespace vdock::app
