// Detection plus pose per frame on rendered D435i frames (seed 003's range): the
// issue's target is <= 10 ms on one core.

#include <benchmark/benchmark.h>

#include "estimate/connector_pose.h"
#include "sim/connector_trials.h"
#include "sim/rgbd_renderer.h"
#include "vision/connector_detector.h"

namespace vdock {
namespace {

struct Frames {
  RgbdRenderer renderer{d435iSensor()};
  std::vector<RgbdFrame> frames;
  Frames() {
    for (const auto& t : seedRangeConnectorTrials(16, 20261213))
      frames.push_back(renderer.render(t.scene, t.lighting, t.noise_seed));
  }
};

const Frames& frames() {
  static const Frames f;
  return f;
}

void BM_ClassicDetection(benchmark::State& state) {
  const auto& f = frames();
  const ConnectorModel model = seedConnector();
  size_t i = 0, found = 0, runs = 0;
  for (auto _ : state) {
    const auto d = detectConnectorClassic(f.frames[i++ % f.frames.size()].color, model);
    found += d.detected;
    ++runs;
  }
  state.counters["detected"] = static_cast<double>(found) / runs;
}
BENCHMARK(BM_ClassicDetection)->Unit(benchmark::kMillisecond);

void BM_ClassicDetectionAndPose(benchmark::State& state) {
  const auto& f = frames();
  const ConnectorModel model = seedConnector();
  size_t i = 0, fused = 0, runs = 0;
  for (auto _ : state) {
    const RgbdFrame& frame = f.frames[i++ % f.frames.size()];
    const auto d = detectConnectorClassic(frame.color, model);
    const auto p =
        estimateConnectorPose(d, frame.color, frame.depth, f.renderer.sensor().color, model);
    fused += p.depth_used;
    ++runs;
  }
  state.counters["depth_fused"] = static_cast<double>(fused) / runs;
}
BENCHMARK(BM_ClassicDetectionAndPose)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
