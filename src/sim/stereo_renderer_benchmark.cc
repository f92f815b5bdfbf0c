// One 640x480 stereo pair of the default scene (seed marker at 600 mm, LEDs on) at
// several turbidities and light levels; counters give each stage's CPU time (ms per pair,
// this thread's CPU clock, so that they hold on a loaded machine).

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock::sim {
namespace {

void BM_RenderStereoPair(benchmark::State& state) {
  cv::setNumThreads(1);  // the target is one core
  Scene scene = parseScene("", "bench", ".");
  scene.water.turbidity_ftu = static_cast<double>(state.range(0));
  scene.light.ambient_lux = static_cast<double>(state.range(1));
  StereoRenderer renderer(scene);
  RenderTimings sum;
  uint64_t i = 0;
  for (auto _ : state) {
    RenderedPair p = renderer.render(scene.frames[0], i++);
    benchmark::DoNotOptimize(p.left.data);
    sum += renderer.lastCpuTimings();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["setup_ms"] = sum.setup_ms / n;
  state.counters["background_ms"] = sum.background_ms / n;
  state.counters["objects_ms"] = sum.objects_ms / n;
  state.counters["scatter_ms"] = sum.scatter_ms / n;
  state.counters["compose_ms"] = sum.compose_ms / n;
  state.counters["sensor_ms"] = sum.sensor_ms / n;
}
BENCHMARK(BM_RenderStereoPair)
    ->Args({0, 1280})
    ->Args({20, 1280})
    ->Args({40, 80})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vdock::sim

BENCHMARK_MAIN();
