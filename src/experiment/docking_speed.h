#pragma once
// The speed of closed-loop docking, for `vdock experiment docking-speed` (the target: 30 s
// of simulated time in <= 10 s of wall time on one core, rendering and estimation included).
// Per scenario, repeated and interleaved: a "hold" run (hold_s with the marker in view and
// the approach out of reach, so every frame is rendered and estimated while servoing) and
// the "dock" run as shipped. Each run timed on the wall clock and the process's CPU clock
// (scene construction included); reported as simulated s per CPU s (realtime_ratio_cpu),
// median/min/max per group, with render and RM-GA ms a frame. In full: docs/docking.md,
// "experiment/docking_speed.h".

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
