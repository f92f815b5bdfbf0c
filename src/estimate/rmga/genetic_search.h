#pragma once
// The genetic search of the RM-GA (seeds 000/002) over 72-bit genes.
//
// One generation: the population is sorted by fitness; the best `elites` genes are
// kept unchanged; the rest are replaced by children of two parents drawn by
// tournament (size 2) from the better half, made by two-point crossover (with
// probability crossover_probability, else a copy of the first parent) and bit
// mutation (each bit flips with probability mutation_per_bit); a further
// `immigrants` of the worst slots are filled with random genes (random immigrants,
// which keep the search alive when the target moves or is lost). Only the new genes
// are evaluated. The population persists between frames: that is the "real-time
// multi-step" part, which follows a moving optimum frame after frame.

#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "geometry/chromosome.h"

namespace vdock {

struct GaOptions {
  int population = 60;                 // genes, >= 4
  int elites = 4;                      // best genes kept unchanged per generation, [0, population]
  double crossover_probability = 0.9;  // a child is a two-point crossover, else a copy, [0, 1]
  double mutation_per_bit = 0.02;      // each bit of a child flips with this, (0, 1]
};

struct ScoredGene {
  Gene gene;
  double fitness = -1.0;
};

class GeneticSearch {
 public:
  // Fitness of one gene; invalid genes (|eps| > 1) should score below any valid one.
  using FitnessFn = std::function<double(const Gene&)>;

  GeneticSearch(const GaOptions& options, uint64_t seed);

  // Replaces the whole population with random genes (not yet evaluated).
  void randomize();
  // Puts `genes` in place of the worst members (not yet evaluated).
  void inject(const std::vector<Gene>& genes);
  // Applies `f` to every gene (e.g. a motion prediction); marks them unevaluated.
  void transform(const std::function<Gene(const Gene&)>& f);

  // Evaluates every member and sorts; returns the number of evaluations.
  int evaluateAll(const FitnessFn& fitness);
  // One generation as described above; returns the number of evaluations.
  int step(const FitnessFn& fitness, int immigrants);

  const ScoredGene& best() const { return members_.front(); }
  const std::vector<ScoredGene>& members() const { return members_; }
  const GaOptions& options() const { return options_; }
  Gene randomGene();

 private:
  void sortMembers();
  const Gene& tournament();

  GaOptions options_;
  std::mt19937_64 rng_;
  std::vector<ScoredGene> members_;
  std::vector<ScoredGene> next_;
};

}  // namespace vdock
