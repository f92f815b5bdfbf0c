#include "experiment/docking_trials.h"

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

constexpr double kDeg = 180.0 / M_PI;

const std::string kPool = std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/pool_40ftu_1280lx.json";

TEST(SurveyedDockHeading, SeededWithinTheBoundAndReproducible) {
  const uint64_t seed = testing::seedFromTestName();
  std::mt19937_64 a(seed), b(seed);
  const double facing = 30 / kDeg;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    const double h = surveyedDockHeading(facing, 10, a);
    EXPECT_EQ(h, surveyedDockHeading(facing, 10, b));  // same seed, same draws
    const double err = (h - facing) * kDeg;
    ASSERT_LE(std::abs(err), 10.0);
    lo = std::min(lo, err), hi = std::max(hi, err);
  }
  // Uniform over the whole bound, not a fraction of it.
  EXPECT_LT(lo, -9.5);
  EXPECT_GT(hi, 9.5);
  std::mt19937_64 c(seed);
  EXPECT_EQ(surveyedDockHeading(facing, 0, c), facing);
  // Wrapped to +-pi.
  std::mt19937_64 d(seed);
  for (int i = 0; i < 200; ++i) EXPECT_LE(std::abs(surveyedDockHeading(M_PI, 10, d)), M_PI);
}

TEST(DockingSweepRuns, SearchHeadingIsTheFacingWithASeededSurveyErrorWithinTheBound) {
  DockingSweepOptions o;
  o.base_scenario = kPool;
  o.runs = 40;
  o.seed = 5;
  const DockingScenario base = readDockingScenario(kPool);
  ASSERT_TRUE(base.thresholds.has_search_heading);
  const std::vector<DockingScenario> runs = dockingSweepRuns(o);
  std::set<double> errors;
  double widest = 0;
  for (const DockingScenario& s : runs) {
    ASSERT_TRUE(s.thresholds.has_search_heading);
    const double err =
        std::remainder(s.thresholds.search_heading - base.marker_facing_yaw, 2 * M_PI) * kDeg;
    EXPECT_LE(std::abs(err), o.survey_error_deg);
    widest = std::max(widest, std::abs(err));
    errors.insert(err);
  }
  EXPECT_EQ(errors.size(), runs.size());  // a draw per run
  EXPECT_GT(widest, 7.0);
  // Reproducible, and seeded like the rest of the run: run i + 1 of seed s is run i of s + 1.
  const std::vector<DockingScenario> again = dockingSweepRuns(o);
  for (size_t i = 0; i < runs.size(); ++i)
    EXPECT_EQ(runs[i].thresholds.search_heading, again[i].thresholds.search_heading);
  DockingSweepOptions next = o;
  next.seed = o.seed + 1;
  const std::vector<DockingScenario> shifted = dockingSweepRuns(next);
  for (size_t i = 0; i + 1 < runs.size(); ++i)
    EXPECT_EQ(runs[i + 1].thresholds.search_heading, shifted[i].thresholds.search_heading);
  // Drawn after the rest: start, current and water are those of a sweep without the error,
  // which searches along the true facing.
  DockingSweepOptions exact = o;
  exact.survey_error_deg = 0;
  const std::vector<DockingScenario> surveyed_exactly = dockingSweepRuns(exact);
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(surveyed_exactly[i].thresholds.search_heading, base.marker_facing_yaw);
    EXPECT_EQ(surveyed_exactly[i].start.p_world_m, runs[i].start.p_world_m);
    EXPECT_EQ(surveyed_exactly[i].start.yaw, runs[i].start.yaw);
    EXPECT_EQ(surveyed_exactly[i].current_world_mps, runs[i].current_world_mps);
    EXPECT_EQ(surveyed_exactly[i].turbidity_ftu, runs[i].turbidity_ftu);
    EXPECT_EQ(surveyed_exactly[i].illuminance_lux, runs[i].illuminance_lux);
  }
}

DockingTrialOutcome outcome(int index, bool docked, bool by_estimate) {
  DockingTrialOutcome t;
  t.index = index;
  t.docked = docked;
  t.docked_by_estimate = by_estimate;
  return t;
}

TEST(DockingVerdicts, CountsBothVerdictsAndTheirDisagreements) {
  const std::vector<DockingTrialOutcome> trials = {outcome(0, true, true), outcome(1, false, true),
                                                   outcome(2, true, false), outcome(3, false, true),
                                                   outcome(4, false, false)};
  const DockingVerdictCounts c = countDockingVerdicts(trials);
  EXPECT_EQ(c.trials, 5);
  EXPECT_EQ(c.docked, 2);
  EXPECT_EQ(c.docked_by_estimate, 3);
  EXPECT_EQ(c.estimate_only, 2);
  EXPECT_EQ(c.truth_only, 1);
  EXPECT_EQ(c.disagreements(), 3);
  nlohmann::json j;
  addDockingVerdicts(c, &j);
  EXPECT_EQ(j["docked"], 2);
  EXPECT_EQ(j["docked_by_estimate"], 3);
  EXPECT_EQ(j["disagreements"], 3);
  EXPECT_EQ(j["docked_by_estimate_only"], 2);
  EXPECT_EQ(j["docked_by_truth_only"], 1);
  // The CSV carries both verdicts and the disagreement.
  const std::string csv = dockingTrialsCsv(trials);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",docked,docked_by_estimate,disagreement,"), std::string::npos) << header;
}

TEST(DockingFailureReason, AnEstimateOnlyDockNamesTheTruePoseOffsets) {
  const DockingScenario s = readDockingScenario(kPool);
  DockingRunResult r;
  DockingLogRow row;
  row.time_s = 14;
  row.state = DockingState::kDocked;
  row.has_estimate = true;
  row.true_relative.x = dockSeat(s.thresholds).x + 10;
  row.true_relative.y = dockSeat(s.thresholds).y - 72;
  row.true_relative.z = dockSeat(s.thresholds).z;
  r.log.push_back(row);
  r.final_state = DockingState::kDocked;
  judgeDockingRun(s, r);
  ASSERT_TRUE(r.docked_by_estimate && !r.docked);
  const std::string reason = dockingFailureReason(s, r);
  EXPECT_EQ(reason.rfind("docked by estimate only", 0), 0u) << reason;
  EXPECT_NE(reason.find("y -72"), std::string::npos) << reason;
}

}  // namespace
}  // namespace vdock
