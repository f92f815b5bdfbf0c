#pragma once
// The figures of one docking run, in the style of seed 000 Fig. 11: fitness, x, y, z and
// yaw of the marker relative to the vehicle against time (true and estimated, with the
// set-points), the state changes marked as vertical dashed lines labelled with the new
// state; and the vehicle's 3D path in the world with the marker.
//
// Writes into `dir`: docking_plot.dat (the table), docking_plots.gp (the gnuplot script),
// docking_time_series.png and docking_trajectory_3d.png. Throws DeviceError when gnuplot
// is missing or fails (see gnuplot_plot.h).

#include <filesystem>
#include <vector>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"

namespace vdock {

void writeDockingPlots(const std::filesystem::path& dir, const DockingScenario& scenario,
                       const std::vector<DockingLogRow>& log);

}  // namespace vdock
