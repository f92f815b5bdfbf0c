#pragma once
// `vdock experiment fitness-turbidity`: the fitness of the still marker at 600 mm against
// turbidity, day (1280 lx) and night (80 lx), as seed 000 §3.1 / Fig. 9 measured it, with
// both the seed-faithful fitness at the true pose and vdock's RM-GA (marker_recognition.h).
//
// Seed 000 gives Fig. 9 in its text only at the ends: F falls from 1.3 (day) and 0.6
// (night) at 0 FTU to 0.1 at 50.2 FTU, day and night nearly equal above 30 FTU. The seed's
// scale tops out above 1 (ours: F in [0, 1]), so the comparison is made on F / F(0 FTU)
// and on the day-night gap above 30 FTU.
//
// Writes into the output folder: results.csv (a row per turbidity and lighting),
// fitness_turbidity.png (F against FTU), fitness_turbidity_ratio.png (F / F(0) with the
// seed's end points), their data and gnuplot script, and summary.json.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/marker_recognition.h"

namespace vdock {

struct FitnessTurbidityOptions {
  std::vector<double> ftu = {0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 50.2, 55, 60};
  double day_lux = 1280, night_lux = 80;
  double distance_mm = 600;
  // seed 002's best currents (seed 000 does not give its currents)
  std::vector<std::pair<std::string, double>> led_current_ma = {
      {"red", 7.0}, {"green", 11.0}, {"blue", 2.0}};
  RecognitionOptions recognition;
};

struct FitnessTurbidityRow {
  double ftu = 0;
  std::string lighting;  // "day" or "night"
  double lux = 0;
  RecognitionResult result;
};

// The seed's figures (seed 000 §3.1).
inline constexpr double kSeed000DayF0 = 1.3, kSeed000NightF0 = 0.6, kSeed000F50 = 0.1,
                        kSeed000MaxFtu = 50.2, kSeed000MeetFtu = 30.0;

// The conditions (the trials of a sharded run) are c = 2 * ftu index + (night ? 1 : 0), each
// measured afresh (its own estimator and frame numbers), so any subset gives the rows the
// whole run gives them. `conditions` (ascending, optional) runs only those; progress(row,
// done, total) after each; rows in condition order.
int fitnessTurbidityConditionCount(const FitnessTurbidityOptions& options);
std::vector<FitnessTurbidityRow> runFitnessTurbidity(
    const FitnessTurbidityOptions& options,
    const std::function<void(const FitnessTurbidityRow&, int done, int total)>& progress = {},
    const std::vector<int>* conditions = nullptr);

// results.csv, the figures and summary.json; returns the summary.
nlohmann::json writeFitnessTurbidity(const std::filesystem::path& out,
                                     const FitnessTurbidityOptions& options,
                                     const std::vector<FitnessTurbidityRow>& rows);

}  // namespace vdock
