#pragma once
// summary.json of one docking run: the outcome judged from outside (docked: the true final
// pose within the scenario's docking.tolerance, docking_loop.h) beside the state machine's
// own verdict (docked_by_estimate) and whether they disagree, the tolerance, the dock times,
// the final state, the TRUE errors at the end against the servo set-point (lateral y,
// vertical z, yaw), the final depth x and the offsets from the seat, the estimator's last
// view of the same, and the run's cost (wall time, simulated time, realtime ratio =
// simulated / wall).

#include <nlohmann/json.hpp>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"

namespace vdock {

struct DockingRunCost {
  double wall_s = 0;
  double render_ms_total = 0;        // wall time spent rendering
  double estimate_ms_total = 0;      // wall time spent in the RM-GA
  double cpu_s = 0;                  // CPU time of the whole process over the run
  double render_cpu_ms_total = 0;    // CPU time spent rendering (calling thread)
  double estimate_cpu_ms_total = 0;  // CPU time spent in the RM-GA (calling thread)
};

nlohmann::json dockingSummaryJson(const DockingScenario& scenario, const DockingRunResult& result,
                                  const DockingRunCost& cost);

}  // namespace vdock
