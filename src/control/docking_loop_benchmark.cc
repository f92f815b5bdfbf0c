// Cost of the docking loop without rendering or estimation: RK4 physics at 400 Hz plus the
// state machine at 30 Hz, fed by the test-only truth-projection perception. Reports the
// simulated seconds per wall second (the loop's own share of the 3x real-time
// budget; rendering and the RM-GA will dominate).

#include <benchmark/benchmark.h>

#include "control/docking_loop.h"
#include "control/truth_projection_perception_for_tests.h"

namespace vdock {
namespace {

void BM_DockingRunWithoutRendering(benchmark::State& state) {
  const DockingScenario scenario =
      readDockingScenario(std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/pool_40ftu_1280lx.json");
  double simulated_s = 0;
  int docked = 0, runs = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    testing::TruthProjectionPerceptionForTests perception(scenario, {}, seed++);
    const DockingRunResult run = DockingLoop(scenario, perception).run();
    simulated_s += run.simulated_s;
    docked += run.docked ? 1 : 0;
    ++runs;
    benchmark::DoNotOptimize(run.log.data());
  }
  state.counters["simulated_s_per_run"] = simulated_s / runs;
  state.counters["docked_fraction"] = static_cast<double>(docked) / runs;
  state.counters["simulated_s_per_wall_s"] =
      benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DockingRunWithoutRendering)->Unit(benchmark::kMillisecond);

void BM_RovDynamicsStep(benchmark::State& state) {
  RovDynamics rov(RovConfig{});
  const ThrusterVoltages v{3.0, 2.7, 2.4, 2.2};
  for (auto _ : state) {
    rov.step(v, 1.0 / 400);
    benchmark::DoNotOptimize(rov.state());
  }
}
BENCHMARK(BM_RovDynamicsStep);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
