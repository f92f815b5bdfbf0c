#pragma once
// Series of closed-loop docking runs on rendered images (RenderedStereoPerception +
// DockingLoop) for `vdock experiment docking-lighting` (seed 000 §3.2, Figs. 10-12: 17
// dockings at 40 FTU, illuminance geometric from 1280 to 80 lx, each from the base start
// with its own noise seed) and `docking-sweep` (N seeded runs from random starts, currents,
// turbidity and light, the search heading surveyed with a seeded error). Run i of seed s
// draws start, current and water from seed s + i (committed results reproduce). Every run
// is judged from the true final pose (control/dock_tolerance.h) with the state machine's
// verdict beside it, and its failure classified from its log. Ranges and seeding in full:
// docs/docking.md, "experiment/docking_trials.h".

#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "control/docking_loop.h"
#include "control/docking_scenario.h"

namespace vdock {

struct DockingTrialOutcome {
  int index = 0;
  DockingScenario scenario;         // as run
  bool docked = false;              // by the true final pose (docking_loop.h)
  bool docked_by_estimate = false;  // by the state machine
  double dock_time_s = NAN;         // when docked (by the truth)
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

// Why a run did not dock, from its log: "docked by estimate only: true pose outside the
// tolerance (...)", "marker never detected", "lost the target (last estimate at t = ...)",
// "never aligned: ... out of tolerance", "approach not completed", or "" when it docked.
std::string dockingFailureReason(const DockingScenario& scenario, const DockingRunResult& result);

// The two verdicts over a series of trials. disagreements = estimate_only + truth_only.
struct DockingVerdictCounts {
  int trials = 0;
  int docked = 0;              // by the true final pose
  int docked_by_estimate = 0;  // by the state machine
  int estimate_only = 0;       // the machine said docked, the true pose is outside the tolerance
  int truth_only = 0;          // in the tolerance, the machine never said docked
  int disagreements() const { return estimate_only + truth_only; }
};
DockingVerdictCounts countDockingVerdicts(const std::vector<DockingTrialOutcome>& trials);
// {"docked", "docked_by_estimate", "disagreements", "docked_by_estimate_only",
//  "docked_by_truth_only", "judged_by"}, added to a summary object.
void addDockingVerdicts(const DockingVerdictCounts& counts, nlohmann::json* summary);

DockingTrialOutcome runDockingTrial(int index, const DockingScenario& scenario, bool keep_log);

// One trial as a row of a sharded run (experiment/shard.h): every field of the outcome but
// the scenario (the experiment rebuilds it from its options) and the log, numbers exact.
nlohmann::json dockingTrialRow(const DockingTrialOutcome& trial);
// The outcome back from its row and its scenario; throws InputError naming the field.
DockingTrialOutcome dockingTrialFromRow(const nlohmann::json& row, const DockingScenario& scenario);

// --- docking-lighting ---
struct DockingLightingOptions {
  std::filesystem::path base_scenario = "data/scenarios/pool_40ftu_1280lx.json";
  int trials = 17;
  double first_lux = 1280, last_lux = 80;
  double ftu = 40;
  double timeout_s = 0;  // 0: the scenario's
};
std::vector<DockingScenario> dockingLightingTrials(const DockingLightingOptions& options);

// trials.csv, summary.json ({"trials", "docked", "docked_by_estimate", "disagreements",
// "dock_time_s": [...], ...}), figures
// docking_lighting.png (Fig. 10: illuminance per trial, and dock time per trial), and for
// the first and the last trial, when their log was kept, their folder
// (writeDockingLightingTrialFolder).
nlohmann::json writeDockingLighting(const std::filesystem::path& out,
                                    const DockingLightingOptions& options,
                                    const std::vector<DockingTrialOutcome>& trials);

// OUT/trial_NN_Llx/: log.csv, the Fig. 11/12-style plots and scenario.json of a trial whose
// log was kept (nothing without a log).
void writeDockingLightingTrialFolder(const std::filesystem::path& out,
                                     const DockingTrialOutcome& trial);

// --- docking-sweep ---
struct DockingSweepOptions {
  std::filesystem::path base_scenario = "data/scenarios/pool_40ftu_1280lx.json";
  int runs = 100;
  uint64_t seed = 1;
  double start_offset_mm = 150, start_yaw_deg = 20;
  double current_mps = 0.1;
  double max_ftu = 50;
  double min_lux = 80, max_lux = 1280;
  double survey_error_deg = 10;  // the search heading's survey error bound (0: the true facing)
  double timeout_s = 0;          // 0: the scenario's
};
// The dock's facing as a survey gives it: true_facing plus an error uniform in
// +-survey_error_deg (deg; rad out, wrapped to +-pi), one draw from rng.
double surveyedDockHeading(double true_facing, double survey_error_deg, std::mt19937_64& rng);
std::vector<DockingScenario> dockingSweepRuns(const DockingSweepOptions& options);

// runs.csv, summary.json (runs, docked, docked_percent, docked_by_estimate, disagreements,
// by turbidity band, failures),
// docking_sweep.png (outcome against turbidity and start offsets, dock times).
nlohmann::json writeDockingSweep(const std::filesystem::path& out,
                                 const DockingSweepOptions& options,
                                 const std::vector<DockingTrialOutcome>& runs);

// One CSV line per run (header first) shared by both experiments: the scenario, docked (by the
// truth), docked_by_estimate, disagreement (0/1), search_heading_error_deg (the search
// heading less the dock's true facing; empty without one), times, costs, true final errors.
std::string dockingTrialsCsv(const std::vector<DockingTrialOutcome>& trials);

}  // namespace vdock
