// The RM-GA's stages in isolation (search, refinement's keep-or-drop rule, detection,
// tracking) and the validation of its options.

#include <chrono>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "estimate/rmga/rmga_estimator.h"
#include "support/synthetic_stereo.h"

namespace vdock {
namespace {

// --- Options: every bad field is refused, by its name, at construction. ---

void expectRefused(const RmgaOptions& o, const std::string& field) {
  EXPECT_NE(o.validate().find(field), std::string::npos) << o.validate();
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_EQ(why, o.validate());
  try {
    RmgaEstimator(testing::exampleRig(), seedMarker(), o);
    ADD_FAILURE() << "accepted " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(RmgaOptionsValidation, DefaultsAreValid) {
  std::string why = "unset";
  EXPECT_TRUE(RmgaOptions{}.isValid(&why));
  EXPECT_EQ(why, "");
  EXPECT_NO_THROW(RmgaEstimator(testing::exampleRig(), seedMarker(), RmgaOptions{}));
}

TEST(RmgaOptionsValidation, EachBadFieldIsRefusedByName) {
  const auto bad = [](auto set, const std::string& field) {
    RmgaOptions o;
    set(o);
    expectRefused(o, field);
  };
  bad([](RmgaOptions& o) { o.search.ga.population = 3; }, "rmga.search.ga.population");
  bad([](RmgaOptions& o) { o.search.ga.elites = 61; }, "rmga.search.ga.elites");
  bad([](RmgaOptions& o) { o.search.ga.mutation_per_bit = 0; }, "rmga.search.ga.mutation_per_bit");
  bad([](RmgaOptions& o) { o.search.ga.crossover_probability = -0.1; },
      "rmga.search.ga.crossover_probability");
  bad([](RmgaOptions& o) { o.search.box.max_mm.z() = o.search.box.min_mm.z(); }, "rmga.search.box");
  bad([](RmgaOptions& o) { o.search.generations = 0; }, "rmga.search.generations");
  bad([](RmgaOptions& o) { o.search.budget_ms = -1; }, "rmga.search.budget_ms");
  bad([](RmgaOptions& o) { o.search.smart_start_candidates = 0; },
      "rmga.search.smart_start_candidates");
  bad([](RmgaOptions& o) { o.search.immigrants_lost = 1.2; }, "rmga.search.immigrants_lost");
  bad([](RmgaOptions& o) { o.search.immigrants_tracking = -0.1; },
      "rmga.search.immigrants_tracking");
  bad([](RmgaOptions& o) { o.search.restart_after_lost_frames = 0; },
      "rmga.search.restart_after_lost_frames");
  bad([](RmgaOptions& o) { o.search.reseed_below_fitness = 2; },
      "rmga.search.reseed_below_fitness");
  bad([](RmgaOptions& o) { o.refinement.max_move_mm = 0; }, "rmga.refinement.max_move_mm");
  bad([](RmgaOptions& o) { o.refinement.min_fitness = -1; }, "rmga.refinement.min_fitness");
  bad([](RmgaOptions& o) { o.refinement.max_drop_rims = 1.5; }, "rmga.refinement.max_drop_rims");
  bad([](RmgaOptions& o) { o.refinement.max_drop_confirmed = -0.5; },
      "rmga.refinement.max_drop_confirmed");
  bad([](RmgaOptions& o) { o.refinement.max_drop_silhouette = 2; },
      "rmga.refinement.max_drop_silhouette");
  bad([](RmgaOptions& o) { o.refinement.silhouette.max_iterations = 0; },
      "rmga.refinement.silhouette.max_iterations");
  bad([](RmgaOptions& o) { o.rotation.seen_score = 1.5; }, "rmga.rotation.seen_score");
  bad([](RmgaOptions& o) { o.rotation.search_min_gain = -0.1; }, "rmga.rotation.search_min_gain");
  bad([](RmgaOptions& o) { o.rotation.contrast.min_significance = 0; },
      "rmga.rotation.contrast.min_significance");
  bad([](RmgaOptions& o) { o.rotation.contrast.min_colour = 2; },
      "rmga.rotation.contrast.min_colour");
  bad([](RmgaOptions& o) { o.rotation.contrast_min_move_radii = -1; },
      "rmga.rotation.contrast_min_move_radii");
  bad([](RmgaOptions& o) { o.blob_consistency.disagreement_mm = -1; },
      "rmga.blob_consistency.disagreement_mm");
  bad([](RmgaOptions& o) { o.blob_consistency.candidates = 0; },
      "rmga.blob_consistency.candidates");
  bad([](RmgaOptions& o) { o.blob_consistency.max_refine_move_mm = 0; },
      "rmga.blob_consistency.max_refine_move_mm");
  bad([](RmgaOptions& o) { o.detection.threshold = 1.5; }, "rmga.detection.threshold");
  bad([](RmgaOptions& o) { o.detection.rim_confirm_rms_px = -1; },
      "rmga.detection.rim_confirm_rms_px");
  bad([](RmgaOptions& o) { o.detection.rim_confirm_min_fitness = 2; },
      "rmga.detection.rim_confirm_min_fitness");
  bad([](RmgaOptions& o) { o.detection.rim_confirm_min_spheres = 1; },
      "rmga.detection.rim_confirm_min_spheres");
  bad([](RmgaOptions& o) { o.verification.reach_radii = 0; }, "rmga.verification.reach_radii");
  bad([](RmgaOptions& o) { o.hypotheses.blob_candidates = 0; }, "rmga.hypotheses.blob_candidates");
  bad([](RmgaOptions& o) { o.tracking.roi_margin_px = -1; }, "rmga.tracking.roi_margin_px");
  bad([](RmgaOptions& o) { o.tracking.roi_radius_scale = 0.5; }, "rmga.tracking.roi_radius_scale");
  bad([](RmgaOptions& o) { o.tracking.reacquire_below_fraction = 1.5; },
      "rmga.tracking.reacquire_below_fraction");
}

// --- Search: generations, budget, seeding and restart. ---

// A toy fitness: 1 for the gene `target`, else the fraction of its first field's bits
// that match (so the GA has a slope to climb).
GeneticSearch::FitnessFn toyFitness(const Gene& target) {
  return [target](const Gene& g) {
    if (g == target) return 1.0;
    const int same = 12 - __builtin_popcount((g.field[0] ^ target.field[0]) & 0xFFF);
    return 0.5 * same / 12.0;
  };
}

TEST(RmgaSearchStage, RunsTheGivenGenerationsAndSeedsOnlyWhileLost) {
  SearchOptions o;
  o.generations = 7;
  GeneticSearch ga(o.ga, 5);
  Gene target;
  target.field.fill(1234);
  int seed_calls = 0;
  const auto seeds = [&] {
    ++seed_calls;
    return std::vector<Gene>{target};
  };
  int frames_lost = 0;
  // Lost (cold start): the seed is injected, evaluated, and kept by the elites.
  SearchOutcome s = searchFrame(o, /*lost=*/true, 0.0, &frames_lost, &ga, toyFitness(target), seeds,
                                std::chrono::steady_clock::now());
  EXPECT_EQ(s.generations, 7);
  EXPECT_GT(s.evaluations, o.ga.population);
  EXPECT_EQ(seed_calls, 1);
  EXPECT_EQ(ga.best().gene, target);
  EXPECT_DOUBLE_EQ(ga.best().fitness, 1.0);
  // Tracking with a good last fitness: no seeds.
  s = searchFrame(o, /*lost=*/false, 0.9, &frames_lost, &ga, toyFitness(target), seeds,
                  std::chrono::steady_clock::now());
  EXPECT_EQ(seed_calls, 1);
  // Tracking below reseed_below_fitness: seeds again.
  o.reseed_below_fitness = 0.5;
  s = searchFrame(o, /*lost=*/false, 0.4, &frames_lost, &ga, toyFitness(target), seeds,
                  std::chrono::steady_clock::now());
  EXPECT_EQ(seed_calls, 2);
  // Without smart start, never.
  o.smart_start = false;
  s = searchFrame(o, /*lost=*/true, 0.0, &frames_lost, &ga, toyFitness(target), seeds,
                  std::chrono::steady_clock::now());
  EXPECT_EQ(seed_calls, 2);
}

TEST(RmgaSearchStage, RestartsAfterTheLostFramesAndResetsTheirCount) {
  SearchOptions o;
  o.generations = 1;
  o.smart_start = false;
  o.restart_after_lost_frames = 3;
  Gene target;
  target.field.fill(77);
  GeneticSearch ga(o.ga, 9);
  ga.inject({target});
  int frames_lost = 2;  // below the restart: the carried target survives
  searchFrame(o, true, 0.0, &frames_lost, &ga, toyFitness(target), {},
              std::chrono::steady_clock::now());
  EXPECT_EQ(frames_lost, 2);
  EXPECT_EQ(ga.best().gene, target);
  frames_lost = 3;  // restart: random genes, the target is gone (a 72-bit gene is not redrawn)
  searchFrame(o, true, 0.0, &frames_lost, &ga, toyFitness(target), {},
              std::chrono::steady_clock::now());
  EXPECT_EQ(frames_lost, 0);
  EXPECT_LT(ga.best().fitness, 1.0);
}

TEST(RmgaSearchStage, ABudgetAlreadySpentStillRunsOneGeneration) {
  SearchOptions o;
  o.budget_ms = 50.0;
  o.generations = 50;  // ignored with a budget
  GeneticSearch ga(o.ga, 3);
  Gene target;
  int frames_lost = 0;
  const auto started = std::chrono::steady_clock::now() - std::chrono::milliseconds(100);
  const SearchOutcome s =
      searchFrame(o, false, 1.0, &frames_lost, &ga, toyFitness(target), {}, started);
  EXPECT_EQ(s.generations, 1);
  // A fresh budget runs more than one generation of a cheap fitness.
  const SearchOutcome t = searchFrame(o, false, 1.0, &frames_lost, &ga, toyFitness(target), {},
                                      std::chrono::steady_clock::now());
  EXPECT_GT(t.generations, 1);
}

// --- Refinement: the keep-or-drop rule. ---

RefineResult refinedTo(double dx_mm, std::vector<int> views, double rms_px) {
  RefineResult r;
  r.iterations = 5;
  r.T_left_marker = Eigen::Isometry3d::Identity();
  r.T_left_marker.translation() = Eigen::Vector3d(dx_mm, 0, 600);
  r.sphere_views = std::move(views);
  r.rms_px = rms_px;
  return r;
}

TEST(RmgaRefinementStage, KeepOrDropRule) {
  const RefinementOptions o;
  const DetectionOptions d;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 600);
  bool confirmed = true;
  // The silhouette refiner (not on rims): F may drop by 0.05 at most.
  EXPECT_TRUE(keepRefinedPose(o, d, T, 0.6, refinedTo(3, {}, 0), false, 0.56, &confirmed));
  EXPECT_FALSE(confirmed);
  EXPECT_FALSE(keepRefinedPose(o, d, T, 0.6, refinedTo(3, {}, 0), false, 0.54));
  // A rim fit that does not confirm (one sphere on both rims): 0.15.
  EXPECT_TRUE(keepRefinedPose(o, d, T, 0.6, refinedTo(3, {2, 1, 0}, 1.0), true, 0.46));
  EXPECT_FALSE(keepRefinedPose(o, d, T, 0.6, refinedTo(3, {2, 1, 0}, 1.0), true, 0.44));
  // ... and moves of max_move_mm or more are slides onto clutter.
  EXPECT_FALSE(keepRefinedPose(o, d, T, 0.6, refinedTo(50, {2, 1, 0}, 1.0), true, 0.6));
  EXPECT_TRUE(keepRefinedPose(o, d, T, 0.6, refinedTo(49, {2, 1, 0}, 1.0), true, 0.6));
  // A confirming rim fit (two spheres on both rims, 1 px, F >= 0.15) is trusted whatever
  // F dropped and however far it moved.
  EXPECT_TRUE(keepRefinedPose(o, d, T, 0.9, refinedTo(120, {2, 2, 0}, 1.0), true, 0.2, &confirmed));
  EXPECT_TRUE(confirmed);
  // Not with too large a residual, nor with the rim confirmation off.
  EXPECT_FALSE(keepRefinedPose(o, d, T, 0.9, refinedTo(120, {2, 2, 0}, 2.5), true, 0.2));
  DetectionOptions off = d;
  off.rim_confirm_rms_px = 0;
  EXPECT_FALSE(keepRefinedPose(o, off, T, 0.9, refinedTo(120, {2, 2, 0}, 1.0), true, 0.2));
  // A refiner that did not run is never kept.
  RefineResult none = refinedTo(0, {2, 2, 2}, 0.5);
  none.iterations = 0;
  EXPECT_FALSE(keepRefinedPose(o, d, T, 0.6, none, true, 0.9));
  // The knobs are the rule's: a tighter move limit drops what the default kept.
  RefinementOptions tight = o;
  tight.max_move_mm = 10;
  EXPECT_FALSE(keepRefinedPose(tight, d, T, 0.6, refinedTo(20, {2, 1, 0}, 1.0), true, 0.6));
}

// --- Detection decision. ---

TEST(RmgaDetectionStage, ThresholdRimsAndLocatedCentresConfirm) {
  const DetectionOptions o;
  PoseState p;
  p.f.total = 0.45;
  EXPECT_TRUE(decideDetection(o, p).detected);
  p.f.total = 0.3;
  DetectionDecision d = decideDetection(o, p);
  EXPECT_FALSE(d.detected);
  EXPECT_NE(d.reason.find("below the threshold"), std::string::npos);
  p.rim_views = {2, 2, 0};
  p.rim_rms_px = 1.5;
  EXPECT_TRUE(decideDetection(o, p).detected);  // confirmed by two spheres' rims
  p.rim_views = {};
  p.located = true;
  p.located_rms_px = 1.0;
  EXPECT_TRUE(decideDetection(o, p).detected);  // confirmed by the located centres
  p.observable = false;
  d = decideDetection(o, p);
  EXPECT_FALSE(d.detected);
  EXPECT_NE(d.reason.find("not observable"), std::string::npos);
}

// --- Tracking: motion, region of interest, re-acquisition. ---

TEST(RmgaTrackingStage, ConstantVelocityAcrossConsecutiveDetections) {
  const TrackingOptions o;
  TrackState s;
  EXPECT_TRUE(s.lost());
  Eigen::Isometry3d T1 = Eigen::Isometry3d::Identity(), T2 = T1;
  T1.translation() = Eigen::Vector3d(0, 0, 800);
  T2.translation() = Eigen::Vector3d(5, 0, 780);
  s.cold = false;
  recordFrame(o, true, T1, 0.8, true, &s);
  EXPECT_FALSE(s.lost());
  EXPECT_FALSE(s.have_velocity);
  EXPECT_FALSE(predictTrack(o, &s));
  recordFrame(o, true, T2, 0.8, true, &s);
  ASSERT_TRUE(s.have_velocity);
  ASSERT_TRUE(predictTrack(o, &s));  // last_T moved on by the same step
  EXPECT_NEAR((s.last_T.translation() - Eigen::Vector3d(10, 0, 760)).norm(), 0, 1e-9);
  EXPECT_NE(s.rotationPrior(), nullptr);
  recordFrame(o, false, T2, 0.1, false, &s);
  EXPECT_EQ(s.frames_lost, 1);
  EXPECT_FALSE(s.have_velocity);
  EXPECT_EQ(s.rotationPrior(), nullptr);
  EXPECT_TRUE(shouldReacquire(o, true, 0.5, 0.8));
  EXPECT_FALSE(shouldReacquire(o, true, 0.7, 0.8));
  EXPECT_FALSE(shouldReacquire(o, false, 0.1, 0.8));
}

TEST(RmgaTrackingStage, RegionCoversTheSpheresAndIsTheWholeImageWhenTooClose) {
  const StereoRig rig = testing::exampleRig();
  const MarkerModel model = seedMarker();
  const TrackingOptions o;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 700);
  const cv::Rect roi = trackingRegion(rig.left, model, T, o);
  EXPECT_LT(roi.area(), rig.left.width() * rig.left.height());
  for (const auto& sphere : model.spheres) {
    const Eigen::Vector2d uv = rig.left.project(T * sphere.center_mm);
    EXPECT_TRUE(roi.contains(cv::Point(static_cast<int>(uv.x()), static_cast<int>(uv.y()))));
  }
  TrackingOptions wider = o;
  wider.roi_margin_px = 2 * o.roi_margin_px;
  EXPECT_GT(trackingRegion(rig.left, model, T, wider).area(), roi.area());
  T.translation() = Eigen::Vector3d(0, 0, 10);
  EXPECT_EQ(trackingRegion(rig.left, model, T, o),
            cv::Rect(0, 0, rig.left.width(), rig.left.height()));
}

}  // namespace
}  // namespace vdock
