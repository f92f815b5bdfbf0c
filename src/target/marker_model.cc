#include "target/marker_model.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/json_file.h"

namespace vdock {

int MarkerModel::colorIndex(const std::string& name) const {
  for (size_t i = 0; i < colors.size(); ++i)
    if (colors[i].name == name) return static_cast<int>(i);
  return -1;
}

double MarkerModel::extentMm() const {
  double e = 0.0;
  for (const auto& s : spheres) e = std::max(e, s.center_mm.norm() + s.radius_mm);
  return e;
}

std::optional<ColorClass> defaultColorClass(const std::string& name) {
  // Windows are wide on purpose: underwater, red shifts toward orange/magenta with
  // range and green toward cyan, and other cameras render hue differently.
  static const std::map<std::string, ColorClass> table = {
      {"red", {"red", 0.0, 35.0, 0.25, 0.05}},
      {"yellow", {"yellow", 60.0, 22.0, 0.25, 0.05}},
      {"green", {"green", 125.0, 45.0, 0.2, 0.05}},
      {"cyan", {"cyan", 180.0, 18.0, 0.2, 0.05}},
      {"blue", {"blue", 228.0, 38.0, 0.2, 0.05}},
      {"magenta", {"magenta", 300.0, 25.0, 0.25, 0.05}},
  };
  const auto it = table.find(name);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

MarkerModel seedMarker() {
  MarkerModel m;
  m.colors = {*defaultColorClass("red"), *defaultColorClass("green"), *defaultColorClass("blue")};
  // Red and green on the front face's lower corners, blue on top, set back: three
  // non-collinear centres spread in depth so that every rotation is observable.
  m.spheres = {{0, {-50.0, 20.0, -20.0}, 20.0},
               {1, {50.0, 20.0, -20.0}, 20.0},
               {2, {0.0, -70.0, 30.0}, 20.0}};
  m.box = MarkerBox{};
  return m;
}

MarkerModel readMarkerModel(const std::filesystem::path& path) {
  const std::string src = path.string();
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throw InputError(src, "", "expected a JSON object");
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (key != "units" && key != "spheres" && key != "colors" && key != "box" && key != "name")
      throw InputError(src, key, "unknown field (expected units, spheres, colors, box, name)");
  }
  const double scale = lengthUnitsToMm(j, src);

  MarkerModel model;
  std::map<std::string, ColorClass> custom;
  if (j.contains("colors")) {
    const auto& c = j.at("colors");
    if (!c.is_object()) throw InputError(src, "colors", "expected an object of colour windows");
    for (const auto& [name, w] : c.items()) {
      const std::string f = "colors." + name;
      ColorClass cc = defaultColorClass(name).value_or(ColorClass{name});
      cc.name = name;
      if (!w.is_object()) throw InputError(src, f, "expected an object");
      if (w.contains("hue_deg")) cc.hue_deg = requireNumber(w, "hue_deg", src + ": " + f);
      if (w.contains("half_width_deg"))
        cc.half_width_deg = requireNumber(w, "half_width_deg", src + ": " + f);
      if (w.contains("min_saturation"))
        cc.min_saturation = requireNumber(w, "min_saturation", src + ": " + f);
      if (w.contains("min_value")) cc.min_value = requireNumber(w, "min_value", src + ": " + f);
      if (!(cc.half_width_deg > 0 && cc.half_width_deg <= 90))
        throw InputError(src, f + ".half_width_deg", "expected a value in (0, 90]");
      if (!(cc.min_saturation >= 0 && cc.min_saturation < 1))
        throw InputError(src, f + ".min_saturation", "expected a value in [0, 1)");
      if (!(cc.min_value >= 0 && cc.min_value < 1))
        throw InputError(src, f + ".min_value", "expected a value in [0, 1)");
      cc.hue_deg = std::fmod(std::fmod(cc.hue_deg, 360.0) + 360.0, 360.0);
      custom[name] = cc;
    }
  }

  if (!j.contains("spheres")) throw InputError(src, "spheres", "missing");
  const auto& spheres = j.at("spheres");
  if (!spheres.is_array()) throw InputError(src, "spheres", "expected an array");
  if (spheres.size() < 3)
    throw InputError(
        src, "spheres",
        "a marker needs at least three spheres, got " + std::to_string(spheres.size()));
  for (size_t i = 0; i < spheres.size(); ++i) {
    const std::string f = "spheres[" + std::to_string(i) + "]";
    const auto& s = spheres[i];
    if (!s.is_object()) throw InputError(src, f, "expected an object");
    const std::string color = requireString(s, "color", src + ": " + f);
    int idx = model.colorIndex(color);
    if (idx < 0) {
      std::optional<ColorClass> cc;
      if (custom.count(color))
        cc = custom[color];
      else
        cc = defaultColorClass(color);
      if (!cc)
        throw InputError(src, f + ".color",
                         "unknown colour '" + color +
                             "' (known: red, green, blue, yellow, cyan, magenta; or define it "
                             "under \"colors\")");
      model.colors.push_back(*cc);
      idx = static_cast<int>(model.colors.size()) - 1;
    }
    MarkerSphere ms;
    ms.color = idx;
    ms.center_mm = requireVector3(s, "center", src + ": " + f) * scale;
    ms.radius_mm = requireNumber(s, "radius", src + ": " + f) * scale;
    if (!(ms.radius_mm > 0)) throw InputError(src, f + ".radius", "expected a positive radius");
    model.spheres.push_back(ms);
  }
  if (model.colors.size() > 7)
    throw InputError(src, "spheres", "at most 7 distinct colours are supported");
  for (size_t a = 0; a < model.spheres.size(); ++a)
    for (size_t b = a + 1; b < model.spheres.size(); ++b)
      if ((model.spheres[a].center_mm - model.spheres[b].center_mm).norm() <
          model.spheres[a].radius_mm + model.spheres[b].radius_mm)
        throw InputError(src, "spheres[" + std::to_string(b) + "].center",
                         "overlaps spheres[" + std::to_string(a) + "]");
  // Three or more centres on one line leave the rotation about that line unobservable.
  const Eigen::Vector3d p0 = model.spheres[0].center_mm;
  double best = 0.0;
  for (size_t a = 1; a < model.spheres.size(); ++a)
    for (size_t b = a + 1; b < model.spheres.size(); ++b)
      best = std::max(
          best, (model.spheres[a].center_mm - p0).cross(model.spheres[b].center_mm - p0).norm());
  if (best < 1.0) throw InputError(src, "spheres", "sphere centres are collinear");

  if (j.contains("box")) {
    const auto& b = j.at("box");
    MarkerBox box;
    box.size_mm = requireVector3(b, "size", src + ": box") * scale;
    box.center_mm = requireVector3(b, "center", src + ": box") * scale;
    if (!(box.size_mm.array() > 0).all())
      throw InputError(src, "box.size", "expected positive sizes");
    model.box = box;
  }
  return model;
}

void writeMarkerModel(const std::filesystem::path& path, const MarkerModel& model) {
  nlohmann::json j;
  j["units"] = "mm";
  nlohmann::json spheres = nlohmann::json::array();
  for (const auto& s : model.spheres) {
    spheres.push_back({{"color", model.colors[s.color].name},
                       {"center", {s.center_mm.x(), s.center_mm.y(), s.center_mm.z()}},
                       {"radius", s.radius_mm}});
  }
  j["spheres"] = spheres;
  nlohmann::json colors = nlohmann::json::object();
  for (const auto& c : model.colors)
    colors[c.name] = {{"hue_deg", c.hue_deg},
                      {"half_width_deg", c.half_width_deg},
                      {"min_saturation", c.min_saturation},
                      {"min_value", c.min_value}};
  j["colors"] = colors;
  if (model.box)
    j["box"] = {
        {"size", {model.box->size_mm.x(), model.box->size_mm.y(), model.box->size_mm.z()}},
        {"center", {model.box->center_mm.x(), model.box->center_mm.y(), model.box->center_mm.z()}}};
  writeJsonFile(path, j);
}

}  // namespace vdock
