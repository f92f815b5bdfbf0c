#include "experiment/stereo_set_twin.h"

#include <cstdio>
#include <system_error>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "experiment/accuracy_sweep.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"
#include "target/marker_model.h"

namespace vdock::experiment {

namespace fs = std::filesystem;

std::string TwinOptions::validate() const {
  if (!(lamp_flux_lm > 0)) return "lamp_flux_lm: expected > 0";
  if (!(lamp_half_angle_deg > 0 && lamp_half_angle_deg < 90))
    return "lamp_half_angle_deg: expected (0, 90)";
  if (jpeg_quality < 50 || jpeg_quality > 100) return "jpeg_quality: expected 50..100";
  return "";
}

namespace {

// The light of one frame in vdock's terms.
sim::Light frameLight(const StereoSetFrame& f, const TwinOptions& o) {
  sim::Light light;
  light.ambient_lux = f.lux;
  light.led_current_ma.clear();
  if (f.leds) {
    if (!f.led_current_ma.empty()) {
      light.led_current_ma = f.led_current_ma;
    } else {
      const AccuracySweepOptions defaults;
      light.led_current_ma =
          f.lux >= 500 ? defaults.led_current_ma_day : defaults.led_current_ma_night;
    }
  }
  if (f.lamp) {
    light.lamp.flux_lm = o.lamp_flux_lm;
    light.lamp.beam_half_angle_deg = o.lamp_half_angle_deg;
  }
  return light;
}

// Renders one set into dir; returns its frames.
int renderTwinSet(const StereoImageSet& set, const fs::path& dir, const TwinOptions& o, int done,
                  int total, const std::function<void(int, int)>& progress) {
  fs::create_directories(dir / "left");
  fs::create_directories(dir / "right");
  sim::Scene scene;
  scene.rig = set.rig;
  scene.rig_source = (set.dir / "stereo.yaml").string();
  scene.marker = set.marker;
  scene.marker_source = (set.dir / "marker.json").string();
  scene.camera.seed = o.seed;
  const Eigen::Isometry3d T_world_left = sim::defaultRigPoseWorld(scene.pool);
  scene.frames = {{T_world_left, T_world_left * set.frames.front().T_left_marker}};
  sim::StereoRenderer renderer(scene);
  const std::vector<int> jpeg = {cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality};
  nlohmann::json frames = nlohmann::json::array();
  for (size_t i = 0; i < set.frames.size(); ++i) {
    const StereoSetFrame& f = set.frames[i];
    renderer.setWater(sim::Water{f.ftu});
    const sim::Light light = frameLight(f, o);
    renderer.setLight(light);
    const sim::RenderedPair pair = renderer.render(T_world_left, f.T_left_marker, i);
    const std::string left = "left/" + f.id + ".jpg", right = "right/" + f.id + ".jpg";
    if (!cv::imwrite((dir / left).string(), pair.left, jpeg) ||
        !cv::imwrite((dir / right).string(), pair.right, jpeg))
      throw InputError(dir.string(), "", "cannot write images");
    nlohmann::json leds = nlohmann::json::object();
    for (const auto& [colour, ma] : light.led_current_ma) leds[colour] = ma;
    frames.push_back({{"id", f.id},
                      {"left", left},
                      {"right", right},
                      {"T_left_marker", poseToJson(f.T_left_marker)},
                      {"ftu", f.ftu},
                      {"lux", f.lux},
                      {"lighting", f.lighting},
                      {"leds", f.leds ? "on" : "off"},
                      {"led_current_ma", leds},
                      {"lamp", f.lamp},
                      {"exposure_ms", pair.exposure.exposure_ms},
                      {"gain", pair.exposure.gain}});
    if (progress) progress(done + static_cast<int>(i) + 1, total);
  }
  writeStereoRig(dir / "stereo.yaml", set.rig);
  writeMarkerModel(dir / "marker.json", set.marker);
  writeJsonFile(dir / "truth.json", {{"format", "vdock-stereo-set-1"},
                                     {"generator", "vdock render --like (vdock's simulator)"},
                                     {"like", fs::absolute(set.dir).lexically_normal().string()},
                                     {"seed", o.seed},
                                     {"lamp_flux_lm", o.lamp_flux_lm},
                                     {"stereo", "stereo.yaml"},
                                     {"marker", "marker.json"},
                                     {"frames", frames}});
  return static_cast<int>(set.frames.size());
}

}  // namespace

int renderTwinSets(const fs::path& like, const fs::path& out, const TwinOptions& o,
                   const std::function<void(int, int)>& progress) {
  throwIfInvalid(o.validate(), "render --like", "");
  const std::vector<StereoImageSet> sets = readStereoImageSets(like);
  const bool single = fs::exists(like / "truth.json");
  if (fs::exists(out)) throw InputError(out.string(), "", "already exists (not overwritten)");
  const fs::path partial = out.string() + ".partial";
  std::error_code ec;
  fs::remove_all(partial, ec);
  int total = 0, done = 0;
  for (const auto& s : sets) total += static_cast<int>(s.frames.size());
  try {
    for (const auto& s : sets)
      done += renderTwinSet(s, single ? partial : partial / s.name, o, done, total, progress);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  fs::rename(partial, out, ec);
  if (ec) throw InputError(out.string(), "", "cannot create: " + ec.message());
  return done;
}

}  // namespace vdock::experiment
