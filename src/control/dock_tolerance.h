#pragma once
// The docking station's mechanical tolerance, and the verdict "docked" judged from the
// vehicle's TRUE pose against it.
//
// The seat is the pose the seed's approach ends at, in the seed's relative axes
// (relative_pose.h): depth x = approach_end_x_mm, and the servo set-point's y, z and yaw.
// A vehicle is docked when its true relative pose p is inside the box
//   |p.x - x_seat| <= x_mm,  |p.y - y_seat| <= y_mm,  |p.z - z_seat| <= z_mm,
//   |p.yaw - yaw_seat| <= yaw   (wrapped to +-pi)
// i.e. where the station's funnel takes the vehicle in and its latch engages. The box is a
// property of the station, not of the vehicle's estimator or controller: only reporting code
// (the docking loop's result, the experiments) may call withinDockTolerance with a true
// pose; the estimator and the state machine never see it.
//
// Scenario key (docking_scenario.h): "docking": {"tolerance": {"x_mm": 50, "y_mm": 50,
// "z_mm": 50, "yaw_deg": 10}}; each value must be > 0 (yaw below 180 deg). The defaults are a
// funnel's capture for this vehicle and marker, chosen in docs/docking.md (the section
// "docking judged from outside").

#include <cmath>

#include "control/docking_state_machine.h"
#include "control/relative_pose.h"
#include "control/seed_p_controller.h"

namespace vdock {

struct DockTolerance {
  double x_mm = 50;                // along the approach, about the seat's depth
  double y_mm = 50;                // horizontal
  double z_mm = 50;                // vertical
  double yaw = 10.0 * M_PI / 180;  // rad, about the vehicle's z axis
};

// The seat the tolerance is about: x = approach_end_x_mm, y, z, yaw of the servo set-point.
ServoSetpoint dockSeat(const DockingThresholds& thresholds);

// The pose's offsets from the seat (x, y, z mm; yaw rad wrapped to +-pi).
RelativePose offsetFromSeat(const ServoSetpoint& seat, const RelativePose& pose);

// True when `pose` (the vehicle's true relative pose) is inside `tolerance` about `seat`.
bool withinDockTolerance(const DockTolerance& tolerance, const ServoSetpoint& seat,
                         const RelativePose& pose);

}  // namespace vdock
