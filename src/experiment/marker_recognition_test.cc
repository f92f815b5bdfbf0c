#include "experiment/marker_recognition.h"

#include <cmath>

#include <gtest/gtest.h>

#include "experiment/docking_trials.h"
#include "experiment/led_current.h"

namespace vdock {
namespace {

TEST(MarkerRecognition, ClearWaterMarkerAt600mmIsFoundWhereItIs) {
  MarkerRecognitionProbe probe;
  RecognitionCondition c;
  c.lux = 1280;
  RecognitionOptions o;
  o.frames = 2;
  o.warmup_frames = 2;
  const RecognitionResult r = probe.measure(c, o);
  EXPECT_EQ(r.frames, 2);
  EXPECT_GT(r.seed_fitness, 0.5);
  EXPECT_GT(r.fitness, 0.5);
  EXPECT_DOUBLE_EQ(r.detection_rate, 1.0);
  EXPECT_LT(r.position_error_mm, 5.0);
  EXPECT_NEAR(r.mean_estimate.x, 600, 5.0);  // depth, the seed's axes
  EXPECT_NEAR(r.truth.x, 600, 1e-9);
}

TEST(MarkerRecognition, UnlitMarkerInTheDarkScoresBelowTheLitOne) {
  MarkerRecognitionProbe probe;
  RecognitionOptions o;
  o.frames = 1;
  o.warmup_frames = 1;
  RecognitionCondition lit;
  lit.ftu = 8.6;
  lit.lux = 0;
  lit.led_current_ma = ledCurrents({7, 11, 2});
  RecognitionCondition dark = lit;
  dark.led_current_ma.clear();
  const RecognitionResult a = probe.measure(lit, o), b = probe.measure(dark, o);
  EXPECT_GT(a.seed_fitness, b.seed_fitness + 0.2);
  EXPECT_LT(b.detection_rate, 0.5);
}

TEST(DockingTrials, LightingTrialsStepGeometricallyFrom1280To80Lux) {
  DockingLightingOptions o;
  o.base_scenario = std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/pool_40ftu_1280lx.json";
  const auto trials = dockingLightingTrials(o);
  ASSERT_EQ(trials.size(), 17u);
  EXPECT_NEAR(trials.front().illuminanceAt(0), 1280, 1e-9);
  EXPECT_NEAR(trials.back().illuminanceAt(0), 80, 1e-9);
  EXPECT_NEAR(trials[8].illuminanceAt(0), 320, 1e-9);  // halfway in log: 1280 / 4
  for (size_t i = 1; i < trials.size(); ++i) {
    EXPECT_LT(trials[i].illuminanceAt(30), trials[i - 1].illuminanceAt(30));
    EXPECT_DOUBLE_EQ(trials[i].turbidity_ftu, 40);
    EXPECT_NE(trials[i].seed, trials[i - 1].seed);
  }
}

TEST(DockingTrials, SweepRunsStayInsideTheirRangesAndRepeatWithTheSeed) {
  DockingSweepOptions o;
  o.base_scenario = std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/pool_40ftu_1280lx.json";
  o.runs = 50;
  const auto a = dockingSweepRuns(o), b = dockingSweepRuns(o);
  const DockingScenario base = readDockingScenario(o.base_scenario);
  ASSERT_EQ(a.size(), 50u);
  double max_offset = 0, max_yaw = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d d = (a[i].start.p_world_m - base.start.p_world_m) * 1000.0;
    max_offset = std::max(max_offset, d.cwiseAbs().maxCoeff());
    max_yaw = std::max(max_yaw, std::abs(a[i].start.yaw - base.start.yaw) * 180 / M_PI);
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 150 + 1e-9);
    EXPECT_NEAR(a[i].current_world_mps.norm(), 0.1, 1e-12);
    EXPECT_GE(a[i].turbidity_ftu, 0);
    EXPECT_LE(a[i].turbidity_ftu, 50);
    EXPECT_GE(a[i].illuminanceAt(0), 80 - 1e-9);
    EXPECT_LE(a[i].illuminanceAt(0), 1280 + 1e-9);
    EXPECT_EQ(a[i].start.p_world_m, b[i].start.p_world_m);
    EXPECT_EQ(a[i].turbidity_ftu, b[i].turbidity_ftu);
  }
  EXPECT_GT(max_offset, 120);  // the range is used, not just its middle
  EXPECT_GT(max_yaw, 15);
}

}  // namespace
}  // namespace vdock
