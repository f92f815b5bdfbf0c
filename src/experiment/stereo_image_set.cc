#include "experiment/stereo_image_set.h"

#include <algorithm>
#include <set>

#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "experiment/accuracy_sweep.h"
#include "io/image_source.h"

namespace vdock::experiment {

namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "vdock-stereo-set-1";

fs::path existingFile(const fs::path& dir, const nlohmann::json& object, const std::string& field,
                      const std::string& source) {
  const fs::path p = dir / requireString(object, field, source);
  if (!fs::is_regular_file(p)) throw InputError(source, field, "no such file: " + p.string());
  return p;
}

StereoSetFrame readFrame(const fs::path& dir, const nlohmann::json& f, const std::string& src) {
  if (!f.is_object()) throw InputError(src, "", "expected an object");
  StereoSetFrame fr;
  fr.id = requireString(f, "id", src);
  fr.left = existingFile(dir, f, "left", src);
  fr.right = existingFile(dir, f, "right", src);
  fr.T_left_marker = requirePose(f, "T_left_marker", src);
  fr.ftu = requireNumber(f, "ftu", src);
  fr.lux = requireNumber(f, "lux", src);
  if (fr.ftu < 0) throw InputError(src, "ftu", "must be >= 0");
  if (fr.lux < 0) throw InputError(src, "lux", "must be >= 0");
  fr.lighting = f.contains("lighting") ? requireString(f, "lighting", src) : lightingName(fr.lux);
  if (!f.contains("leds")) throw InputError(src, "leds", "missing (expected \"on\" or \"off\")");
  const auto& leds = f.at("leds");
  if (leds.is_boolean()) {
    fr.leds = leds.get<bool>();
  } else if (leds.is_string() && (leds == "on" || leds == "off")) {
    fr.leds = leds == "on";
  } else {
    throw InputError(src, "leds", "expected \"on\", \"off\" or a boolean");
  }
  if (f.contains("led_current_ma")) {
    const auto& currents = f.at("led_current_ma");
    if (!currents.is_object()) throw InputError(src, "led_current_ma", "expected an object");
    for (const auto& [colour, value] : currents.items()) {
      const double ma = requireNumber(currents, colour, src);
      if (ma < 0 || ma > 16) throw InputError(src, "led_current_ma." + colour, "expected 0..16 mA");
      fr.led_current_ma.push_back({colour, ma});
    }
  }
  if (f.contains("lamp")) {
    if (!f.at("lamp").is_boolean()) throw InputError(src, "lamp", "expected a boolean");
    fr.lamp = f.at("lamp").get<bool>();
  }
  return fr;
}
}  // namespace

StereoImageSet readStereoImageSet(const fs::path& dir) {
  const fs::path truth_path = dir / "truth.json";
  const std::string src = truth_path.string();
  const nlohmann::json truth = readJsonFile(truth_path);
  if (!truth.is_object()) throw InputError(src, "", "expected a JSON object");
  if (requireString(truth, "format", src) != kFormat)
    throw InputError(src, "format", std::string("expected \"") + kFormat + "\"");
  StereoImageSet set;
  set.dir = dir;
  set.name = fs::absolute(dir).lexically_normal().filename().string();
  if (set.name.empty()) set.name = fs::absolute(dir).parent_path().filename().string();
  set.rig = readStereoRig(existingFile(dir, truth, "stereo", src));
  set.marker = readMarkerModel(existingFile(dir, truth, "marker", src));
  if (!truth.contains("frames") || !truth.at("frames").is_array())
    throw InputError(src, "frames", "expected an array of frames");
  std::set<std::string> ids;
  const auto& frames = truth.at("frames");
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string fsrc = src + ": frames[" + std::to_string(i) + "]";
    StereoSetFrame fr = readFrame(dir, frames[i], fsrc);
    if (!ids.insert(fr.id).second) throw InputError(fsrc, "id", "duplicate id " + fr.id);
    set.frames.push_back(std::move(fr));
  }
  if (set.frames.empty()) throw InputError(src, "frames", "no frames");
  return set;
}

cv::Mat readSetImage(const fs::path& path, const PinholeCamera& cam) {
  cv::Mat img = readImageBgr(path.string());
  if (img.cols != cam.width() || img.rows != cam.height())
    throw InputError(path.string(), "",
                     "image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                         ", the calibration says " + std::to_string(cam.width()) + "x" +
                         std::to_string(cam.height()));
  return img;
}

std::vector<StereoImageSet> readStereoImageSets(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "", "not a folder");
  if (fs::exists(dir / "truth.json")) return {readStereoImageSet(dir)};
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && fs::exists(e.path() / "truth.json")) subs.push_back(e.path());
  std::sort(subs.begin(), subs.end());
  if (subs.empty())
    throw InputError(dir.string(), "truth.json",
                     "missing (neither the folder nor any subfolder holds an image set)");
  std::vector<StereoImageSet> sets;
  for (const auto& s : subs) sets.push_back(readStereoImageSet(s));
  return sets;
}

}  // namespace vdock::experiment
