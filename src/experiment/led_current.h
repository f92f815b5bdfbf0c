#pragma once
// `vdock experiment led-current`: seed 002's LED-current study (§III, Figs. 9-11, 13, Table
// III, [Seed002]) on rendered images of the still marker (marker_recognition.h) at 600 mm,
// 0 lx. Part 1: each LED swept 0..16 mA with the others at the seed's initial 6/6/1 mA
// (8.6 FTU); part 2: Table III's nine combinations (8.9 FTU), each with its Fig. 13 fitness
// map over the seed's x-y plane (101 x 101). F, F_hue, F_Bd seed-faithful at the true pose
// and from the RM-GA, the seed's own figures beside ours. Writes results CSVs, figures with
// their data and scripts, summary.json. Outputs and grids in full: docs/experiments.md,
// "experiment/led_current.h".

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "estimate/rmga/fitness_map.h"
#include "experiment/fitness_map_figure.h"
#include "experiment/marker_recognition.h"

namespace vdock {

struct LedCurrentOptions {
  double sweep_ftu = 8.6;
  double table_ftu = 8.9;
  double lux = 0;
  double distance_mm = 600;
  double max_current_ma = 16, step_ma = 1;
  std::array<double, 3> initial_ma = {6, 6, 1};  // red, green, blue (seed 002 Table I)
  // Fig. 13's grid around the setup pose: half ranges and steps in depth and laterally.
  double map_half_depth_mm = 150, map_half_lateral_mm = 100;
  double map_step_depth_mm = 3, map_step_lateral_mm = 2;
  RecognitionOptions recognition;
};

struct LedSweepRow {
  std::string led;  // "red", "green", "blue": the LED swept
  std::array<double, 3> current_ma{};
  RecognitionResult result;
};

struct SeedTable3Row {
  char combination;
  double red_ma, green_ma, blue_ma, fitness, x_mm, y_mm;
};
// seed 002 Table III (shared/seed-tables/002_table_III.csv).
const std::vector<SeedTable3Row>& seed002TableIII();

struct LedTableRow {
  SeedTable3Row seed;
  RecognitionResult result;
  // Fig. 13: the map of the last scored frame (axes z, x of the left camera) and its
  // marks: the RM-GA's estimate on that frame, the grid maximum, the setup (true) pose.
  FitnessMap map;
  std::vector<FitnessMapMark> marks;
};

struct LedCurrentResult {
  std::vector<LedSweepRow> sweep;
  std::vector<LedTableRow> table;
};

// The trials of a sharded run (experiment/shard.h), one per condition: trials 0..3n-1 are
// the sweep (LED t / n, the (t % n)-th of ledSweepCurrents()), the next nine Table III's
// combinations A..I with their Fig. 13 maps. Each is measured afresh (its own estimator,
// frame numbers and noise), so any subset gives the rows the whole run gives them.
std::vector<double> ledSweepCurrents(const LedCurrentOptions& options);  // mA, ascending
int ledCurrentTrialCount(const LedCurrentOptions& options);

// Called after each trial with its row: the sweep's or (Fig. 13 map included) the table's.
using LedTrialFn =
    std::function<void(int trial, const LedSweepRow* sweep, const LedTableRow* table)>;

// progress(line) after each condition; `trials` (ascending, optional) runs only those;
// the result holds the rows run, in trial order.
LedCurrentResult runLedCurrent(const LedCurrentOptions& options,
                               const std::function<void(const std::string&)>& progress = {},
                               const std::vector<int>* trials = nullptr,
                               const LedTrialFn& on_trial = {});

// A trial's row as JSON (numbers exact, experiment/shard.h; the kept frame's images
// aside) and the result back from every trial's row in trial order (throws InputError
// naming the trial and field on a malformed row).
nlohmann::json ledSweepRowJson(const LedSweepRow& row);
nlohmann::json ledTableRowJson(const LedTableRow& row);
LedCurrentResult ledCurrentResultFromRows(const LedCurrentOptions& options,
                                          const std::vector<nlohmann::json>& rows);

nlohmann::json writeLedCurrent(const std::filesystem::path& out, const LedCurrentOptions& options,
                               const LedCurrentResult& result);

// {"red", r}, {"green", g}, {"blue", b}
std::vector<std::pair<std::string, double>> ledCurrents(const std::array<double, 3>& rgb_ma);

}  // namespace vdock
