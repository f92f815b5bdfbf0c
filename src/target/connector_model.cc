#include "target/connector_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "core/json_file.h"

namespace vdock {

Eigen::Vector3d ConnectorModel::frontFacePoint(double r_mm, double angle_deg) const {
  const double a = angle_deg * std::numbers::pi / 180.0;
  return {r_mm * std::cos(a), r_mm * std::sin(a), 0.0};
}

double ConnectorModel::slotSymmetryDeg() const {
  const size_t n = slot_angles_deg.size();
  for (size_t k = 1; k < n; ++k) {
    if (n % k != 0) continue;
    const double shift = slot_angles_deg[k] - slot_angles_deg[0];
    bool maps = true;
    for (size_t i = 0; i < n && maps; ++i) {
      const double target = std::fmod(slot_angles_deg[i] + shift, 360.0);
      maps = std::any_of(slot_angles_deg.begin(), slot_angles_deg.end(), [&](double a) {
        const double d = std::fabs(std::remainder(a - target, 360.0));
        return d < 1e-6;
      });
    }
    if (maps) return shift;
  }
  return 360.0;
}

ConnectorModel seedConnector() { return ConnectorModel{}; }

ConnectorModel readConnectorModel(const std::filesystem::path& path) {
  const std::string src = path.string();
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throw InputError(src, "", "expected a JSON object");
  static const char* kFields[] = {
      "units",      "outer_diameter", "height",          "bore_diameter",
      "slot_width", "slot_depth",     "slot_angles_deg", "name"};
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::find_if(std::begin(kFields), std::end(kFields),
                     [&](const char* f) { return key == f; }) == std::end(kFields))
      throw InputError(src, key,
                       "unknown field (expected units, outer_diameter, height, bore_diameter, "
                       "slot_width, slot_depth, slot_angles_deg, name)");
  }
  const double scale = lengthUnitsToMm(j, src);
  auto positive = [&](const char* field) {
    const double v = requireNumber(j, field, src) * scale;
    if (!(v > 0)) throw InputError(src, field, "expected a positive length");
    return v;
  };
  ConnectorModel m;
  m.outer_diameter_mm = positive("outer_diameter");
  m.height_mm = positive("height");
  m.bore_diameter_mm = positive("bore_diameter");
  m.slot_width_mm = positive("slot_width");
  m.slot_depth_mm = positive("slot_depth");
  if (m.bore_diameter_mm >= m.outer_diameter_mm)
    throw InputError(src, "bore_diameter", "must be smaller than outer_diameter");
  if (m.slot_width_mm >= m.bore_diameter_mm)
    throw InputError(src, "slot_width", "must be smaller than bore_diameter");
  if (m.slot_depth_mm >= m.height_mm)
    throw InputError(src, "slot_depth", "must be smaller than height");

  if (!j.contains("slot_angles_deg")) throw InputError(src, "slot_angles_deg", "missing");
  const auto& a = j.at("slot_angles_deg");
  if (!a.is_array() || a.empty())
    throw InputError(src, "slot_angles_deg", "expected a non-empty array of angles (degrees)");
  m.slot_angles_deg.clear();
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
      throw InputError(src, "slot_angles_deg[" + std::to_string(i) + "]", "expected a number");
    const double v = a[i].get<double>();
    m.slot_angles_deg.push_back(std::fmod(std::fmod(v, 360.0) + 360.0, 360.0));
  }
  // Keep the first slot first (it defines x); sort the rest counter-clockwise from it.
  const double first = m.slot_angles_deg[0];
  for (double& v : m.slot_angles_deg) v = std::fmod(v - first + 360.0, 360.0);
  std::sort(m.slot_angles_deg.begin(), m.slot_angles_deg.end());
  for (double& v : m.slot_angles_deg) v = std::fmod(v + first, 360.0);
  // Two slots closer than their width at the bore would merge into one.
  const double min_gap_deg = 2.0 * std::asin(std::min(1.0, m.slot_width_mm / m.bore_diameter_mm)) *
                             180.0 / std::numbers::pi;
  for (size_t i = 0; i < m.slot_angles_deg.size(); ++i) {
    const size_t k = (i + 1) % m.slot_angles_deg.size();
    if (k == i) break;
    const double gap = std::fmod(m.slot_angles_deg[k] - m.slot_angles_deg[i] + 360.0, 360.0);
    if (gap < 1.5 * min_gap_deg)
      throw InputError(src, "slot_angles_deg",
                       "slots at " + std::to_string(m.slot_angles_deg[i]) + " and " +
                           std::to_string(m.slot_angles_deg[k]) + " deg overlap");
  }
  return m;
}

void writeConnectorModel(const std::filesystem::path& path, const ConnectorModel& m) {
  nlohmann::json j = {{"units", "mm"},
                      {"outer_diameter", m.outer_diameter_mm},
                      {"height", m.height_mm},
                      {"bore_diameter", m.bore_diameter_mm},
                      {"slot_width", m.slot_width_mm},
                      {"slot_depth", m.slot_depth_mm},
                      {"slot_angles_deg", m.slot_angles_deg}};
  writeJsonFile(path, j);
}

}  // namespace vdock
