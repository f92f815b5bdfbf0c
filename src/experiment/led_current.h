#pragma once
// `vdock experiment led-current`: seed 002's LED-current study (§III, Figs. 9-11, Table III)
// on rendered images of the still marker (marker_recognition.h).
//
// Part 1 (Figs. 9-11): each LED swept 0..16 mA in 1 mA steps with the other two at the
// seed's initial currents (red 6, green 6, blue 1 mA; seed 002 Table I), 8.6 FTU, 0 lx,
// 600 mm; F, F_hue and F_Bd, seed-faithful at the true pose and from the RM-GA.
// Part 2 (Table III): the nine combinations red 7, green 9..11, blue 2..4 mA at 8.9 FTU
// (Table III's caption), 0 lx, 600 mm; fitness and estimated x (depth) and y (lateral).
// The seed's own results beside ours: the currents it judged suitable (red 7, green
// 9-11, blue 2-4 mA, from its Figs. 9-11; the figures' curves are not in the text) and
// Table III's fitness and peak positions (shared/seed-tables/002_table_III.csv).
//
// Writes results_sweep.csv, results_table3.csv, led_current_{red,green,blue}.png (F, F_hue,
// F_Bd against current), led_table3.png, their data and script, and summary.json.

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/marker_recognition.h"

namespace vdock {

struct LedCurrentOptions {
  double sweep_ftu = 8.6;
  double table_ftu = 8.9;
  double lux = 0;
  double distance_mm = 600;
  double max_current_ma = 16, step_ma = 1;
  std::array<double, 3> initial_ma = {6, 6, 1};  // red, green, blue (seed 002 Table I)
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
};

struct LedCurrentResult {
  std::vector<LedSweepRow> sweep;
  std::vector<LedTableRow> table;
};

// progress(line) after each condition.
LedCurrentResult runLedCurrent(const LedCurrentOptions& options,
                               const std::function<void(const std::string&)>& progress = {});

nlohmann::json writeLedCurrent(const std::filesystem::path& out, const LedCurrentOptions& options,
                               const LedCurrentResult& result);

// {"red", r}, {"green", g}, {"blue", b}
std::vector<std::pair<std::string, double>> ledCurrents(const std::array<double, 3>& rgb_ma);

}  // namespace vdock
