#pragma once
// The active marker of seeds 000/002: coloured spheres (LED inside a white diffuser
// sphere under a coloured balloon) fixed to a box, in the marker frame (mm).
//
// File format (JSON):
//   {"units": "mm",
//    "spheres": [{"color": "red", "center": [x, y, z], "radius": r}, ...],
//    "colors": {"red": {"hue_deg": 0, "half_width_deg": 30,
//                       "min_saturation": 0.25, "min_value": 0.05}}}   // optional
// "units" may be "mm" or "m". Colours red, green, blue, yellow, cyan and magenta
// have default hue windows; any other colour name needs its own "colors" entry.
// "box": {"size": [sx, sy, sz], "center": [x, y, z]} optionally describes the body
// the spheres are mounted on (used by the simulator, ignored by the estimators).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vdock {

// A window of hue (degrees on the colour wheel) that classifies a pixel as one colour.
struct ColorClass {
  std::string name;
  double hue_deg = 0.0;          // window centre
  double half_width_deg = 30.0;  // membership falls to zero at centre +- half width
  double min_saturation = 0.2;   // below this, hue is not trusted (fraction 0..1)
  double min_value = 0.04;       // below this (max channel / 255), hue is not trusted
};

struct MarkerSphere {
  int color = 0;  // index into MarkerModel::colors
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();
  double radius_mm = 20.0;
};

struct MarkerBox {
  Eigen::Vector3d size_mm = Eigen::Vector3d(100, 100, 100);
  Eigen::Vector3d center_mm = Eigen::Vector3d(0, 0, 50);
};

struct MarkerModel {
  std::vector<ColorClass> colors;  // the classes the spheres use, each once
  std::vector<MarkerSphere> spheres;
  std::optional<MarkerBox> box;

  // Index of colour `name`, or -1.
  int colorIndex(const std::string& name) const;
  // Largest distance of a sphere surface from the marker origin (mm).
  double extentMm() const;
};

// Default hue window for a named colour; nullopt when vdock has none for it.
std::optional<ColorClass> defaultColorClass(const std::string& name);

// The seed's marker: a 100 mm box with 40 mm red, green and blue spheres. Marker
// frame: origin at the centre of the box face toward the camera, x right, y down,
// z into the box (so the identity pose faces the camera).
MarkerModel seedMarker();

// Throws InputError naming the file and the field on any problem: fewer than three
// spheres, an unknown colour, a non-positive radius, coincident spheres, bad units.
MarkerModel readMarkerModel(const std::filesystem::path& path);
void writeMarkerModel(const std::filesystem::path& path, const MarkerModel& model);

}  // namespace vdock
