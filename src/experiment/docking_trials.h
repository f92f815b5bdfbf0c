#pragma once
// Series of closed-loop docking runs on rendered images (RenderedStereoPerception +
// DockingLoop), for `vdock experiment docking-lighting` and `docking-sweep`.
//
// docking-lighting (seed 000 §3.2, Figs. 10-12): 17 consecutive dockings at 40 FTU while
// the illuminance steps down from 1280 lx (day) to 80 lx (night). Seed 000 gives the two
// ends of its Fig. 10 (1280 and 80 lx), not the steps in between; ours are geometric,
// lux_i = 1280 (80 / 1280)^(i / 16), i = 0..16. Every trial starts from the base
// scenario's start pose (the seed's pool runs restarted from the same place) with its own
// noise seed (base seed + i). Seed 000's figures: 17 of 17 docked; about 20 s at 1280 lx
// (Fig. 11) and 25 s at 80 lx (Fig. 12).
//
// docking-sweep (beyond the seed): N seeded runs; per run the start pose is the base
// start moved by uniform offsets in +-start_offset_mm on each axis and +-start_yaw_deg in
// yaw, a water current of current_mps in a uniform random horizontal direction,
// turbidity uniform in [0, max_ftu] and illuminance log-uniform in [80, 1280] lx.
// Seeding (kept so that committed results reproduce): run i of seed s draws its start,
// current and water from a generator seeded by s + i, so run i + 1 of seed s and run i
// of seed s + 1 share start, current and water; their noise seeds (s * 1000 + i) differ.
//
// Each run's failure is classified from its log (dockingFailureReason).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"

namespace vdock {

struct DockingTrialOutcome {
  int index = 0;
  DockingScenario scenario;  // as run
  bool docked = false;
  double dock_time_s = NAN;
  std::string final_state;
  double simulated_s = 0, wall_s = 0;
  double cpu_s = 0;  // process CPU time of the run
  double detected_fraction = 0;
  double render_ms_per_frame = 0, estimate_ms_per_frame = 0;
  std::string failure;  // empty when docked
  // The true final errors against the servo set-point (y, z mm; yaw deg) and x (mm).
  double final_x_mm = NAN, final_y_error_mm = NAN, final_z_error_mm = NAN,
         final_yaw_error_deg = NAN;
  std::vector<DockingLogRow> log;  // kept when asked
};

// Why a run did not dock, from its log: "marker never detected", "lost the target
// (last estimate at t = ...)", "never aligned: ... out of tolerance", "approach not
// completed", or "" when it docked.
std::string dockingFailureReason(const DockingScenario& scenario, const DockingRunResult& result);

DockingTrialOutcome runDockingTrial(int index, const DockingScenario& scenario, bool keep_log);

// --- docking-lighting ---
struct DockingLightingOptions {
  std::filesystem::path base_scenario = "data/scenarios/pool_40ftu_1280lx.json";
  int trials = 17;
  double first_lux = 1280, last_lux = 80;
  double ftu = 40;
  double timeout_s = 0;  // 0: the scenario's
};
std::vector<DockingScenario> dockingLightingTrials(const DockingLightingOptions& options);

// trials.csv, summary.json ({"trials", "docked", "dock_time_s": [...], ...}), figures
// docking_lighting.png (Fig. 10: illuminance per trial, and dock time per trial), and for
// the first and the last trial a folder with log.csv and the Fig. 11/12-style plots.
nlohmann::json writeDockingLighting(const std::filesystem::path& out,
                                    const DockingLightingOptions& options,
                                    const std::vector<DockingTrialOutcome>& trials);

// --- docking-sweep ---
struct DockingSweepOptions {
  std::filesystem::path base_scenario = "data/scenarios/pool_40ftu_1280lx.json";
  int runs = 100;
  uint64_t seed = 1;
  double start_offset_mm = 150, start_yaw_deg = 20;
  double current_mps = 0.1;
  double max_ftu = 50;
  double min_lux = 80, max_lux = 1280;
  double timeout_s = 0;  // 0: the scenario's
};
std::vector<DockingScenario> dockingSweepRuns(const DockingSweepOptions& options);

// runs.csv, summary.json (runs, docked, docked_percent, by turbidity band, failures),
// docking_sweep.png (outcome against turbidity and start offsets, dock times).
nlohmann::json writeDockingSweep(const std::filesystem::path& out,
                                 const DockingSweepOptions& options,
                                 const std::vector<DockingTrialOutcome>& runs);

// One CSV line per run (header first) shared by both experiments.
std::string dockingTrialsCsv(const std::vector<DockingTrialOutcome>& trials);

}  // namespace vdock
