// Time per call of the Aubo-i10 closed-form inverse kinematics, with and without the
// damped-least-squares polish, and how often the generating joint set is recovered.

#include <random>

#include <benchmark/benchmark.h>

#include "vehicle/aubo_i10_inverse_kinematics.h"

namespace vdock {
namespace {

std::vector<std::pair<JointVector, Eigen::Isometry3d>> makeProblems(const ArmModel& arm) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-3.04, 3.04);
  std::vector<std::pair<JointVector, Eigen::Isometry3d>> problems;
  for (int i = 0; i < 1000; ++i) {
    JointVector q;
    for (int k = 0; k < 6; ++k) q[k] = u(rng);
    problems.emplace_back(q, forwardKinematics(arm.dh, q));
  }
  return problems;
}

void runIk(benchmark::State& state, bool polish) {
  const ArmModel arm = auboI10();
  const auto problems = makeProblems(arm);
  InverseKinematicsOptions options;
  options.polish = polish;
  std::vector<JointVector> solutions;
  size_t i = 0;
  long found = 0, calls = 0, total_solutions = 0;
  for (auto _ : state) {
    const auto& [q, T] = problems[i];
    const int n = solveAuboI10InverseKinematics(arm, T, &solutions, options);
    benchmark::DoNotOptimize(solutions.data());
    total_solutions += n;
    for (const auto& s : solutions)
      if ((s - q).cwiseAbs().maxCoeff() < 1e-7) {
        ++found;
        break;
      }
    ++calls;
    i = (i + 1) % problems.size();
  }
  state.counters["success_rate"] = double(found) / double(calls);
  state.counters["solutions_per_call"] = double(total_solutions) / double(calls);
}

void BM_AuboI10IkClosedForm(benchmark::State& state) { runIk(state, false); }
void BM_AuboI10IkPolished(benchmark::State& state) { runIk(state, true); }
BENCHMARK(BM_AuboI10IkClosedForm);
BENCHMARK(BM_AuboI10IkPolished);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
