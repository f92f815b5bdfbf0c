// Speed of the fitness map (estimate/rmga/fitness_map.h) on one core: a 101 x 101 map of
// one rendered 640x480 pair (the simulator's default scene, marker at a tilted pose 610 mm
// ahead) over x-y, over depth and the turn about the red-green axis, over yaw-pitch, and
// the x-y map with the label maps of both images computed first (what `vdock fitness-map`
// does after the estimate). The peak less the truth on each axis is a counter (mm or deg),
// so that speed is never quoted without it.
// Run: build/bench/fitness_map_benchmark --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true

#include <cmath>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "estimate/rmga/fitness_map.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Pair {
  sim::Scene scene = sim::parseScene("", "fitness map benchmark", ".");
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  cv::Mat left_bgr, right_bgr;
  LabelMap left, right;
  Pair() {
    cv::setNumThreads(1);  // the target is one core
    truth.linear() = rotationFromYawPitchRoll(10 * kDeg, -12 * kDeg, 6 * kDeg);
    truth.translation() = Eigen::Vector3d(70, 15, 610);
    sim::StereoRenderer renderer(scene);
    const sim::RenderedPair p = renderer.render(scene.frames[0].T_world_left, truth, 0);
    left_bgr = p.left;
    right_bgr = p.right;
    const ColorClassifier classifier(scene.marker.colors);
    computeLabelMap(left_bgr, classifier, {}, &left);
    computeLabelMap(right_bgr, classifier, {}, &right);
  }
};

const Pair& pair() {
  static const Pair p;
  return p;
}

FitnessMapSpec spec101(const char* axes, double half_u, double half_v) {
  const Pair& p = pair();
  FitnessMapSpec s;
  s.axes = parsePoseAxisPair(axes, p.scene.marker, "benchmark");
  s.T_centre = p.truth;
  s.half_range = {half_u, half_v};
  s.step = {half_u / 50.0, half_v / 50.0};
  return s;
}

void reportPeak(benchmark::State& state, const FitnessMap& map) {
  const Pair& p = pair();
  const Eigen::Vector2d truth = fitnessMapCoordinates(map.spec, p.scene.marker, p.truth);
  // The peak less the truth on each axis, in the axis' unit (mm or deg).
  state.counters["peak_minus_truth_u"] = map.u[map.peak_i] - truth[0];
  state.counters["peak_minus_truth_v"] = map.v[map.peak_j] - truth[1];
  state.counters["peak_F"] = map.peak.total;
  state.counters["points"] = static_cast<double>(map.values.size());
}

void runMap(benchmark::State& state, const FitnessMapSpec& spec) {
  const Pair& p = pair();
  MarkerFitness fitness(p.scene.rig, p.scene.marker);
  fitness.setFrame(&p.left, &p.right);
  FitnessMap map;
  for (auto _ : state) {
    map = computeFitnessMap(fitness, spec);
    benchmark::DoNotOptimize(map.values.data());
  }
  reportPeak(state, map);
}

void BM_FitnessMap101_XY(benchmark::State& state) { runMap(state, spec101("x,y", 50, 50)); }
BENCHMARK(BM_FitnessMap101_XY)->Unit(benchmark::kMillisecond);

void BM_FitnessMap101_DepthTurn(benchmark::State& state) {
  runMap(state, spec101("z,red-green", 100, 180));
}
BENCHMARK(BM_FitnessMap101_DepthTurn)->Unit(benchmark::kMillisecond);

void BM_FitnessMap101_YawPitch(benchmark::State& state) {
  runMap(state, spec101("yaw,pitch", 50, 50));
}
BENCHMARK(BM_FitnessMap101_YawPitch)->Unit(benchmark::kMillisecond);

void BM_FitnessMap101_XY_WithLabelMaps(benchmark::State& state) {
  const Pair& p = pair();
  const FitnessMapSpec spec = spec101("x,y", 50, 50);
  const ColorClassifier classifier(p.scene.marker.colors);
  MarkerFitness fitness(p.scene.rig, p.scene.marker);
  LabelMap left, right;
  FitnessMap map;
  for (auto _ : state) {
    computeLabelMap(p.left_bgr, classifier, {}, &left);
    computeLabelMap(p.right_bgr, classifier, {}, &right);
    fitness.setFrame(&left, &right);
    map = computeFitnessMap(fitness, spec);
    benchmark::DoNotOptimize(map.values.data());
  }
  reportPeak(state, map);
}
BENCHMARK(BM_FitnessMap101_XY_WithLabelMaps)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
