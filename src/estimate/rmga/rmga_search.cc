#include "estimate/rmga/rmga_search.h"

#include <cmath>

namespace vdock {

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::string SearchOptions::validate() const {
  if (ga.population < 4) return "ga.population must be >= 4";
  if (ga.elites < 0 || ga.elites > ga.population) return "ga.elites must be in [0, population]";
  if (!(ga.crossover_probability >= 0 && ga.crossover_probability <= 1))
    return "ga.crossover_probability must be in [0, 1]";
  if (!(ga.mutation_per_bit > 0 && ga.mutation_per_bit <= 1))
    return "ga.mutation_per_bit must be in (0, 1]";
  if (!box.isValid()) return "box must be finite with max_mm > min_mm on every axis";
  if (!(budget_ms >= 0 && std::isfinite(budget_ms))) return "budget_ms must be >= 0";
  if (budget_ms <= 0 && generations < 1) return "generations must be >= 1 (or budget_ms > 0)";
  if (smart_start_candidates < 1) return "smart_start_candidates must be >= 1";
  if (!(immigrants_tracking >= 0 && immigrants_tracking <= 1))
    return "immigrants_tracking must be in [0, 1]";
  if (!(immigrants_lost >= 0 && immigrants_lost <= 1)) return "immigrants_lost must be in [0, 1]";
  if (restart_after_lost_frames < 1) return "restart_after_lost_frames must be >= 1";
  if (!(reseed_below_fitness >= 0 && reseed_below_fitness <= 1))
    return "reseed_below_fitness must be in [0, 1]";
  return "";
}

SearchOutcome searchFrame(const SearchOptions& options, bool lost, double last_fitness,
                          int* frames_lost, GeneticSearch* ga,
                          const GeneticSearch::FitnessFn& fitness,
                          const std::function<std::vector<Gene>()>& seeds,
                          std::chrono::steady_clock::time_point t0) {
  // 1. Restart: after too many lost frames the carried population is stale.
  if (*frames_lost >= options.restart_after_lost_frames) {
    ga->randomize();
    *frames_lost = 0;
  }
  // 2. Smart start: blob-triangulation poses where the GA has nothing to follow.
  if (options.smart_start && (lost || last_fitness < options.reseed_below_fitness))
    ga->inject(seeds());
  // 3. The carried genes scored on this frame, then the generations.
  SearchOutcome out;
  out.evaluations = ga->evaluateAll(fitness);
  const int immigrants = static_cast<int>(std::lround(
      (lost ? options.immigrants_lost : options.immigrants_tracking) * options.ga.population));
  for (;;) {
    if (options.budget_ms > 0) {
      if (out.generations > 0 && msSince(t0) >= options.budget_ms) break;
    } else if (out.generations >= options.generations) {
      break;
    }
    out.evaluations += ga->step(fitness, immigrants);
    ++out.generations;
  }
  return out;
}

}  // namespace vdock
