// Speed of the stereo marker estimator, single core:
//   fitness evaluations per second; one GA generation at population 60; the seeds'
//   work per frame (9 generations of 60, carried population); label maps of a pair;
//   a whole 640x480 frame from decoded images to pose (tracking, with its region of
//   interest, and cold start), with the pose error as a counter so that speed is
//   never quoted without accuracy; the blob baseline.
// Run: build/bench/estimator_benchmark --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true --benchmark_out=bench/results/<machine>.json

#include <random>

#include <benchmark/benchmark.h>

#include "estimate/blob_estimator.h"
#include "estimate/rmga/rmga_estimator.h"
#include "geometry/se3.h"
#include "support/synthetic_stereo.h"

namespace vdock {
namespace {

struct Scene {
  StereoRig rig = testing::exampleRig();
  MarkerModel model = seedMarker();
  Eigen::Isometry3d truth =
      makePose(Eigen::Quaterniond(rotationFromYawPitchRoll(0.1, -0.05, 0.08)), {30, -15, 600});
  cv::Mat left, right;
  LabelMap left_labels, right_labels;
  Scene() {
    testing::SyntheticOptions o;
    o.seed = 11;
    std::tie(left, right) = testing::synthesizeStereoPair(rig, model, truth, o);
    const ColorClassifier cls(model.colors);
    computeLabelMap(left, cls, {}, &left_labels);
    computeLabelMap(right, cls, {}, &right_labels);
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_FitnessEvaluation(benchmark::State& state) {
  const Scene& s = scene();
  MarkerFitness fitness(s.rig, s.model);
  fitness.setFrame(&s.left_labels, &s.right_labels);
  // Poses scattered around the truth, as a tracking population is.
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 1024; ++i) {
    Vector6d d;
    d << 10 * n(rng), 10 * n(rng), 20 * n(rng), 0.05 * n(rng), 0.05 * n(rng), 0.05 * n(rng);
    poses.push_back(perturbLeft(s.truth, d));
  }
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    sum += fitness.evaluate(poses[i++ & 1023]).total;
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FitnessEvaluation);

RmgaOptions gaOnly() {
  RmgaOptions o;
  o.refinement.enabled = false;
  o.search.smart_start = false;
  o.search.seed = 3;
  return o;
}

void BM_OneGeneration_Population60(benchmark::State& state) {
  const Scene& s = scene();
  MarkerFitness fitness(s.rig, s.model);
  fitness.setFrame(&s.left_labels, &s.right_labels);
  const GeneCoding coding{SearchBox{}};
  GeneticSearch ga(GaOptions{}, 5);
  const auto fit = [&](const Gene& g) {
    Eigen::Isometry3d T;
    return coding.decode(g, &T) ? fitness.evaluate(T).total : -1.0;
  };
  ga.inject({coding.encode(s.truth)});
  ga.evaluateAll(fit);
  int evaluations = 0;
  for (auto _ : state) evaluations += ga.step(fit, 3);
  state.counters["evaluations_per_generation"] =
      static_cast<double>(evaluations) / state.iterations();
}
BENCHMARK(BM_OneGeneration_Population60)->Unit(benchmark::kMicrosecond);

// The seeds' work per frame: re-evaluate the carried population and run 9 generations.
void BM_SeedWork_9Generations_Population60(benchmark::State& state) {
  const Scene& s = scene();
  RmgaOptions o = gaOnly();
  o.search.smart_start = true;  // lock on quickly; later frames are tracking frames (no seeding)
  RmgaEstimator est(s.rig, s.model, o);
  for (int i = 0; i < 5; ++i) est.estimateFromLabels(s.left_labels, s.right_labels);
  PoseEstimate e;
  for (auto _ : state) e = est.estimateFromLabels(s.left_labels, s.right_labels);
  state.counters["evaluations"] = e.evaluations;
  state.counters["fitness"] = e.fitness;
}
BENCHMARK(BM_SeedWork_9Generations_Population60)->Unit(benchmark::kMicrosecond);

void labelMaps(benchmark::State& state, bool clipped_core_colour) {
  const Scene& s = scene();
  const ColorClassifier cls(s.model.colors);
  LabelMapOptions o;
  o.clipped_core_colour = clipped_core_colour;
  LabelMap l, r;
  for (auto _ : state) {
    computeLabelMap(s.left, cls, o, &l);
    computeLabelMap(s.right, cls, o, &r);
  }
}
void BM_LabelMaps_FullPair(benchmark::State& state) { labelMaps(state, true); }
// The reference: without the clipped-core pass (LabelMapOptions::clipped_core_colour).
void BM_LabelMaps_FullPair_NoClippedCorePass(benchmark::State& state) { labelMaps(state, false); }
BENCHMARK(BM_LabelMaps_FullPair)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LabelMaps_FullPair_NoClippedCorePass)->Unit(benchmark::kMicrosecond);

void wholeFrame(benchmark::State& state, bool roi, bool clipped_core_colour = true) {
  const Scene& s = scene();
  RmgaOptions o;
  o.search.seed = 3;
  o.tracking.roi = roi;
  o.labels.clipped_core_colour = clipped_core_colour;
  RmgaEstimator est(s.rig, s.model, o);
  for (int i = 0; i < 3; ++i) est.estimate(s.left, s.right);
  PoseEstimate e;
  for (auto _ : state) e = est.estimate(s.left, s.right);
  state.counters["position_error_mm"] =
      (e.T_left_marker.translation() - s.truth.translation()).norm();
  state.counters["rotation_error_deg"] =
      rotationAngleBetween(e.T_left_marker, s.truth) * 180 / M_PI;
  state.counters["fitness"] = e.fitness;
}
void BM_WholeFrame_Tracking_RegionOfInterest(benchmark::State& state) { wholeFrame(state, true); }
void BM_WholeFrame_Tracking_FullImage(benchmark::State& state) { wholeFrame(state, false); }
void BM_WholeFrame_Tracking_RegionOfInterest_NoClippedCorePass(benchmark::State& state) {
  wholeFrame(state, true, false);
}
BENCHMARK(BM_WholeFrame_Tracking_RegionOfInterest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WholeFrame_Tracking_RegionOfInterest_NoClippedCorePass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WholeFrame_Tracking_FullImage)->Unit(benchmark::kMicrosecond);

void BM_WholeFrame_ColdStart(benchmark::State& state) {
  const Scene& s = scene();
  RmgaOptions o;
  o.search.seed = 3;
  RmgaEstimator est(s.rig, s.model, o);
  PoseEstimate e;
  for (auto _ : state) {
    est.reset();
    e = est.estimate(s.left, s.right);
  }
  state.counters["position_error_mm"] =
      (e.T_left_marker.translation() - s.truth.translation()).norm();
  state.counters["detected"] = e.detected;
}
BENCHMARK(BM_WholeFrame_ColdStart)->Unit(benchmark::kMicrosecond);

void BM_BlobBaseline_WholeFrame(benchmark::State& state) {
  const Scene& s = scene();
  BlobEstimator est(s.rig, s.model);
  PoseEstimate e;
  for (auto _ : state) e = est.estimate(s.left, s.right);
  state.counters["position_error_mm"] =
      (e.T_left_marker.translation() - s.truth.translation()).norm();
}
BENCHMARK(BM_BlobBaseline_WholeFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vdock

BENCHMARK_MAIN();
