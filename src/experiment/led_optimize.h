#pragma once
// `vdock experiment led-optimize` (beyond the seeds): chooses the three LED currents (mA,
// integers 0..16) for a given water and light by coordinate ascent from seed 002's initial
// 6/6/1 mA, scoring a triple by the mean over a few rendered poses of detection_rate x RM-GA
// fitness (detected = within 20 mm of the truth; the truth enters only this offline score,
// never the estimator). Then evaluates the choice, seed 002's 7/11/2 and the initial 6/6/1 on
// poses and noise the search never saw. Writes search.csv, evaluation.csv,
// led_optimize.png, summary.json. In full: docs/experiments.md, "experiment/led_optimize.h".

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "experiment/marker_recognition.h"

namespace vdock {

struct LedWater {
  double ftu = 8.6;
  double lux = 0;
};

struct LedOptimizeOptions {
  std::vector<LedWater> waters = {{8.6, 0}, {40, 80}, {40, 1280}};
  double max_current_ma = 16, step_ma = 1;
  std::array<double, 3> start_ma = {6, 6, 1};  // seed 002 Table I
  std::array<double, 3> seed_choice_ma = {7, 11, 2};
  int rounds = 2;
  int search_poses = 4;       // of searchPoses()
  RecognitionOptions search;  // frames per pose while searching
  int evaluation_poses = 8;   // seeded random poses 450..900 mm, +-80 mm, +-20 deg
  RecognitionOptions evaluation;
  uint64_t seed = 1;
};

// 600 mm ahead, 450 mm, 900 mm, 600 mm with 80 mm lateral offset and 20 deg yaw.
std::vector<Eigen::Isometry3d> ledSearchPoses();
std::vector<Eigen::Isometry3d> ledEvaluationPoses(int count, uint64_t seed);

struct LedScore {
  std::array<double, 3> current_ma{};
  double score = 0;  // mean detection_rate x fitness
  double detection_rate = 0, fitness = 0, seed_fitness = 0, position_error_mm = NAN;
};

struct LedOptimizeWaterResult {
  LedWater water;
  std::vector<LedScore> searched;  // every triple scored, in order
  std::array<double, 3> chosen_ma{};
  LedScore chosen_eval, seed_choice_eval, start_eval;
};

// Scores currents on poses (mean over poses; position error: median of per-pose medians).
LedScore scoreLedCurrents(MarkerRecognitionProbe& probe, const LedWater& water,
                          const std::array<double, 3>& current_ma,
                          const std::vector<Eigen::Isometry3d>& poses,
                          const RecognitionOptions& options);

// The trials of a sharded run are the waters: each is searched and evaluated with seeds of
// the options alone, so `waters` (indices into options.waters, ascending; optional) runs
// only those and gives them the results the whole run gives them. water(i, result)
// (optional) after each.
std::vector<LedOptimizeWaterResult> runLedOptimize(
    const LedOptimizeOptions& options, const std::function<void(const std::string&)>& progress = {},
    const std::vector<int>* waters = nullptr,
    const std::function<void(int, const LedOptimizeWaterResult&)>& water = {});

// A water's result as JSON (numbers exact: experiment/shard.h), and back (throws InputError
// naming the field).
nlohmann::json ledOptimizeWaterJson(const LedOptimizeWaterResult& result);
LedOptimizeWaterResult ledOptimizeWaterFromJson(const nlohmann::json& j);

nlohmann::json writeLedOptimize(const std::filesystem::path& out, const LedOptimizeOptions& options,
                                const std::vector<LedOptimizeWaterResult>& results);

}  // namespace vdock
