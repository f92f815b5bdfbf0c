#pragma once
// The female half of the dry quick connector of seed 003: a cylinder with a bore and
// slots cut radially through its wall from the front face.
//
// Connector frame: origin at the centre of the front face, z along the axis into the
// tank (away from a camera that sees the front face), x toward the centre of the
// first slot, y = z x x. A slot at angle a (degrees, from x toward y) is the strip
// |p . (-sin a, cos a)| < slot_width / 2, p . (cos a, sin a) > 0, 0 <= z <= slot_depth,
// cut through the wall between the bore and the outer surface.
//
// File format (JSON), lengths in "units" ("mm" or "m"):
//   {"units": "mm", "outer_diameter": 60, "height": 90, "bore_diameter": 40,
//    "slot_width": 5, "slot_depth": 10, "slot_angles_deg": [0, 120, 240]}

#include <filesystem>
#include <vector>

#include <Eigen/Core>

namespace vdock {

struct ConnectorModel {
  double outer_diameter_mm = 60.0;
  double height_mm = 90.0;
  double bore_diameter_mm = 40.0;
  double slot_width_mm = 5.0;
  double slot_depth_mm = 10.0;
  std::vector<double> slot_angles_deg{0.0, 120.0, 240.0};  // sorted, in [0, 360)

  double outerRadiusMm() const { return 0.5 * outer_diameter_mm; }
  double boreRadiusMm() const { return 0.5 * bore_diameter_mm; }

  // Point on the front face (z = 0) at radius r_mm and angle angle_deg.
  Eigen::Vector3d frontFacePoint(double r_mm, double angle_deg) const;

  // Smallest rotation about z (degrees, in (0, 360]) that maps the slot set onto
  // itself: 120 for three equally spaced slots, 360 when the slots are unique.
  double slotSymmetryDeg() const;
};

// The seed's connector: 60 mm across, 90 mm high, 40 mm bore, three 5 mm slots 10 mm
// deep at 0, 120 and 240 degrees.
ConnectorModel seedConnector();

// Throws InputError naming the file and the field on any problem: a missing or
// non-positive size, a bore not smaller than the outside, a slot wider than the bore,
// a slot deeper than the connector, slots that overlap, bad units.
ConnectorModel readConnectorModel(const std::filesystem::path& path);
void writeConnectorModel(const std::filesystem::path& path, const ConnectorModel& model);

}  // namespace vdock
