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
// The search heading (docking.search_heading_deg, when the base scenario has one) is not the
// dock's true facing: a survey gave it, with an error uniform in +-survey_error_deg, drawn by
// the same generator after the water (so the draws above are those of a sweep without it,
// and run i + 1 of seed s and run i of seed s + 1 share the survey error too).
//
// Every trial is judged from outside (control/dock_tolerance.h, docking_loop.h): docked when
// the vehicle's true final pose is within the scenario's docking.tolerance about the seat;
// the state machine's verdict is kept beside it (docked_by_estimate) and the two are
// compared (DockingVerdictCounts). Each run's failure is classified from its log
// (dockingFailureReason).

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
