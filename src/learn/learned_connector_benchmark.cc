// The learned connector detector per 640x480 frame on one torch thread (issue 5's
// target: detection + pose <= 10 ms on one core): the network alone, the detection
// (network + edge refinement) and detection plus pose, on rendered D435i frames of
// seed 003's range (the frames of connector_perception_benchmark).
//   VDOCK_MODEL_DIR=... to benchmark other weights.

#include <benchmark/benchmark.h>

#include "estimate/connector_pose.h"
#include "learn/learned_connector_detector.h"
#include "sim/connector_trials.h"
#include "sim/rgbd_renderer.h"

namespace vdock {
namespace {

struct Frames {
  RgbdRenderer renderer{d435iSensor()};
  std::vector<RgbdFrame> frames;
  LearnedConnectorDetector detector;
  Frames() : detector(LearnedConnectorDetector::load(defaultConnectorDetectorPath())) {
    setTorchThreads(1);
    for (const auto& t : seedRangeConnectorTrials(16, 20261213))
      frames.push_back(renderer.render(t.scene, t.lighting, t.noise_seed));
  }
};

const Frames& frames() {
  static const Frames f;
  return f;
}

void BM_LearnedNetworkOnly(benchmark::State& state) {
  const auto& f = frames();
  const ConnectorModel model = seedConnector();
  size_t i = 0, found = 0, runs = 0;
  for (auto _ : state) {
    found += f.detector.coarse(f.frames[i++ % f.frames.size()].color, model).found;
    ++runs;
  }
  state.counters["found"] = static_cast<double>(found) / runs;
}
BENCHMARK(BM_LearnedNetworkOnly)->Unit(benchmark::kMillisecond);

void BM_LearnedDetection(benchmark::State& state) {
  const auto& f = frames();
  const ConnectorModel model = seedConnector();
  size_t i = 0, refined = 0, runs = 0;
  for (auto _ : state) {
    refined += f.detector.detectWithDetails(f.frames[i++ % f.frames.size()].color, model).refined;
    ++runs;
  }
  state.counters["refined"] = static_cast<double>(refined) / runs;
}
BENCHMARK(BM_LearnedDetection)->Unit(benchmark::kMillisecond);

void BM_LearnedDetectionAndPose(benchmark::State& state) {
  const auto& f = frames();
  const ConnectorModel model = seedConnector();
  size_t i = 0, fused = 0, runs = 0;
  for (auto _ : state) {
    const RgbdFrame& frame = f.frames[i++ % f.frames.size()];
    const auto d = f.detector.detect(frame.color, model);
    const auto p =
        estimateConnectorPose(d, frame.color, frame.depth, f.renderer.sensor().color, model);
    fused += p.depth_used;
    ++runs;
  }
  state.counters["depth_fused"] = static_cast<double>(fused) / runs;
}
BENCHMARK(BM_LearnedDetectionAndPose)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
