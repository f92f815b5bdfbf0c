#include "estimate/rmga/genetic_search.h"

#include <algorithm>
#include <stdexcept>

namespace vdock {

GeneticSearch::GeneticSearch(const GaOptions& options, uint64_t seed)
    : options_(options), rng_(seed) {
  if (options.population < 4) throw std::invalid_argument("GA population must be at least 4");
  if (options.elites < 1 || options.elites >= options.population)
    throw std::invalid_argument("GA elites must be in [1, population)");
  members_.resize(options.population);
  randomize();
}

Gene GeneticSearch::randomGene() {
  Gene g;
  std::uniform_int_distribution<int> d(0, kFieldMax);
  for (auto& f : g.field) f = static_cast<uint16_t>(d(rng_));
  return g;
}

void GeneticSearch::randomize() {
  for (auto& m : members_) m = {randomGene(), -1.0};
}

void GeneticSearch::inject(const std::vector<Gene>& genes) {
  const size_t n = std::min(genes.size(), members_.size());
  for (size_t i = 0; i < n; ++i) members_[members_.size() - 1 - i] = {genes[i], -1.0};
}

void GeneticSearch::transform(const std::function<Gene(const Gene&)>& f) {
  for (auto& m : members_) m = {f(m.gene), -1.0};
}

void GeneticSearch::sortMembers() {
  std::stable_sort(members_.begin(), members_.end(),
                   [](const ScoredGene& a, const ScoredGene& b) { return a.fitness > b.fitness; });
}

int GeneticSearch::evaluateAll(const FitnessFn& fitness) {
  for (auto& m : members_) m.fitness = fitness(m.gene);
  sortMembers();
  return static_cast<int>(members_.size());
}

const Gene& GeneticSearch::tournament() {
  std::uniform_int_distribution<size_t> pick(0, members_.size() / 2 - 1);
  const size_t a = pick(rng_), b = pick(rng_);
  return members_[std::min(a, b)].gene;  // sorted: the lower index is the fitter
}

int GeneticSearch::step(const FitnessFn& fitness, int immigrants) {
  const int n = static_cast<int>(members_.size());
  const int elites = options_.elites;
  immigrants = std::clamp(immigrants, 0, n - elites);
  next_.assign(members_.begin(), members_.begin() + elites);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> cut(0, kGeneBits);
  std::geometric_distribution<int> gap(options_.mutation_per_bit);
  int evaluations = 0;
  while (static_cast<int>(next_.size()) < n - immigrants) {
    Gene child = tournament();
    if (u(rng_) < options_.crossover_probability) {
      const Gene& other = tournament();
      int a = cut(rng_), b = cut(rng_);
      if (a > b) std::swap(a, b);
      child = twoPointCrossover(child, other, a, b);
    }
    // Bit mutation with per-bit probability p, by geometric gaps between flips.
    for (int bit = gap(rng_); bit < kGeneBits; bit += 1 + gap(rng_)) flipGeneBit(&child, bit);
    next_.push_back({child, fitness(child)});
    ++evaluations;
  }
  while (static_cast<int>(next_.size()) < n) {
    const Gene g = randomGene();
    next_.push_back({g, fitness(g)});
    ++evaluations;
  }
  members_.swap(next_);
  sortMembers();
  return evaluations;
}

}  // namespace vdock
