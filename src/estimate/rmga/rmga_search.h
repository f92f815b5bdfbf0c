#pragma once
// Search stage of the RM-GA: the genetic search over the label maps (seeds 000/002).
//
// Takes the carried population, whether the target is lost, the last frame's fitness and
// the count of frames lost; restarts the population (random genes) after
// restart_after_lost_frames lost frames, injects blob-triangulation seeds while lost (or
// below reseed_below_fitness), re-evaluates every gene on this frame's label maps and runs
// `generations` generations, or as many as fit in budget_ms (at least one). Returns the
// work done; the best pose is ga->best(). Never fails: a frame without the marker leaves
// a low best fitness. Evidence for the knobs: docs/estimator.md, "Search".

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "estimate/rmga/genetic_search.h"
#include "geometry/chromosome.h"

namespace vdock {

struct SearchOptions {
  GaOptions ga;                    // population, elites, crossover and mutation (genetic_search.h)
  SearchBox box;                   // the poses a gene can code (mm, left camera frame)
  int generations = 9;             // generations per frame when budget_ms <= 0, >= 1
  double budget_ms = 0.0;          // wall time per frame, ms, >= 0 (> 0 overrides generations)
  uint64_t seed = 1;               // seed of the GA's random generator (the estimator's only one)
  bool smart_start = true;         // inject blob-triangulation poses while lost
  int smart_start_candidates = 6;  // at most this many blob poses injected, >= 1
  double immigrants_tracking = 0.05;  // fraction of the population replaced by random genes
                                      // per generation while tracking, [0, 1]
  double immigrants_lost = 0.3;       // the same while lost, [0, 1]
  int restart_after_lost_frames = 3;  // lost frames before a full restart, >= 1
  double reseed_below_fitness = 0.0;  // also inject blob poses while tracking when the last
                                      // frame's F fell below this, [0, 1] (0: off)

  std::string validate() const;  // "" or "field must be ..." (field relative to search.)
};

struct SearchOutcome {
  int generations = 0;
  int evaluations = 0;
};

// One frame's search. `frames_lost` is reset to 0 by a restart; `seeds` gives the blob
// poses to inject (called only when they are injected); `t0` is when the frame's
// estimation started (the budget counts from it).
SearchOutcome searchFrame(const SearchOptions& options, bool lost, double last_fitness,
                          int* frames_lost, GeneticSearch* ga,
                          const GeneticSearch::FitnessFn& fitness,
                          const std::function<std::vector<Gene>()>& seeds,
                          std::chrono::steady_clock::time_point t0);

}  // namespace vdock
