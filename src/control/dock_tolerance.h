#pragma once
// The docking station's mechanical tolerance and the verdict "docked" judged from the
// vehicle's TRUE pose: docked when the true relative pose (relative_pose.h axes) is within
// x_mm, y_mm, z_mm and yaw (wrapped to +-pi) of the seat (x = approach_end_x_mm and the
// servo set-point's y, z, yaw). Only reporting code (the loop's result, the experiments) may
// call withinDockTolerance with a true pose; the estimator and the state machine never see
// it. Scenario key docking.tolerance (docs/file_formats.md); each value > 0, yaw < 180 deg.
// Why these defaults: docs/docking.md, "Docked is judged from outside the loop".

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
