#pragma once
// The speed of closed-loop docking (issue 4: "a docking run of 30 s simulated time
// finishes in <= 10 s of wall time on one core, >= 3x faster than real time, rendering
// and estimation included"), for `vdock experiment docking-speed`.
//
// For each scenario two kinds of run, repeated and interleaved (repeat r runs every
// scenario's runs before repeat r + 1, so a slow spell of a shared machine spreads over
// all of them):
// - "hold": hold_s of simulated time with the marker in view the whole run: the scenario
//   with its timeout at hold_s and the docking approach out of reach (align_periods
//   beyond the run's control periods), so the vehicle acquires the marker and servoes at
//   the stand-off until the timeout; every frame is rendered and estimated.
// - "dock": the scenario as it is, until it docks (or its timeout).
// Each run is timed on its own (wall clock and the process's CPU clock around the run,
// the scene's construction included) and reported as simulated seconds per CPU second
// (realtime_ratio_cpu; the wall-clock ratio beside it). Groups (scenario x kind) report
// median, minimum and maximum over the repeats, and the estimator's cost per frame as a
// ratio to the renderer's measured in the same runs.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/docking_scenario.h"
#include "experiment/docking_trials.h"

namespace vdock {

struct DockingSpeedOptions {
  std::vector<std::filesystem::path> scenarios = {"data/scenarios/pool_clear_1280lx.json",
                                                  "data/scenarios/pool_40ftu_1280lx.json",
                                                  "data/scenarios/pool_40ftu_80lx.json"};
  int repeats = 3;
  double hold_s = 30.0;  // simulated length of the hold runs
  bool docks = true;     // also each scenario's docking run
  double target_ratio = 3.0;
};

// The hold run of a scenario (see above).
DockingScenario dockingHoldScenario(const DockingScenario& scenario, double hold_s);

struct DockingSpeedRun {
  std::string scenario;  // the file's stem
  std::string kind;      // "hold" or "dock"
  int repeat = 0;
  DockingTrialOutcome outcome;  // without its log
};

// Runs every scenario's runs options.repeats times; `progress` (optional) is called after
// each run with it and the number of runs in all.
std::vector<DockingSpeedRun> runDockingSpeed(
    const DockingSpeedOptions& options,
    const std::function<void(const DockingSpeedRun&, size_t total)>& progress = {});

// runs.csv (one line a run), summary.json (per group: runs, median / min / max of
// realtime_ratio_cpu, median realtime_ratio, wall_s and cpu_s, render and estimate ms a
// frame, estimate_to_render, meets_target by the median; the target beside),
// docking_speed.png (median ratio per group with the min-max range, the target line).
nlohmann::json writeDockingSpeed(const std::filesystem::path& out,
                                 const DockingSpeedOptions& options,
                                 const std::vector<DockingSpeedRun>& runs);

}  // namespace vdock
