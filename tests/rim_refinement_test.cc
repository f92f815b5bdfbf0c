// The RM-GA's final refinement on rendered turbid frames (CentroidRefiner's rim fit)
// and the image-centre geometry it relies on. Renders with the simulator (the truth is
// used only to place the marker and to score).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <limits>

#include <gtest/gtest.h>

#include "camera/sphere_silhouette.h"
#include "core/testing.h"
#include "estimate/rmga/centroid_refiner.h"
#include "estimate/rmga/rmga_estimator.h"
#include "estimate/rmga/sphere_axis_rotation.h"
#include "estimate/rmga/sphere_centre_pull_in.h"
#include "estimate/rmga/sphere_contrast.h"
#include "estimate/rmga/sphere_image_centre.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(SphereImageEllipseCentre, IsTheCentroidOfTheFilledImageNotTheProjectedCentre) {
  // A sphere well off-axis: fill its image (the rays inside the tangent cone) on a fine
  // grid of normalised coordinates and take the centroid.
  const Eigen::Vector3d c(150.0, -100.0, 600.0);
  const double r = 20.0;
  Eigen::Vector2d centre;
  ASSERT_TRUE(sphereImageEllipseCentre(c, r, &centre));
  const double k = c.squaredNorm() - r * r;
  const Eigen::Vector2d proj = c.head<2>() / c.z();
  double sx = 0, sy = 0, n = 0;
  const double h = 2e-5;  // 0.014 px at f = 700
  for (double y = proj.y() - 0.05; y <= proj.y() + 0.05; y += h)
    for (double x = proj.x() - 0.05; x <= proj.x() + 0.05; x += h) {
      const Eigen::Vector3d X(x, y, 1.0);
      const double xc = X.dot(c);
      if (xc > 0 && xc * xc >= k * X.squaredNorm()) sx += x, sy += y, ++n;
    }
  const Eigen::Vector2d centroid(sx / n, sy / n);
  const double f = 700.0;
  EXPECT_LT(f * (centroid - centre).norm(), 0.01);
  // The projected centre and the mean of the tangent circle's outline (the refiner's
  // former prediction) are 0.2 and 0.1 px off: the test would see either.
  EXPECT_GT(f * (centroid - proj).norm(), 0.15);
  SphereSilhouette sil;
  ASSERT_TRUE(sphereSilhouette(c, r, &sil));
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p = sil.point(1.0, 2.0 * M_PI * i / 8);
    mean += p.head<2>() / p.z() / 8.0;
  }
  EXPECT_GT(f * (centroid - mean).norm(), 0.08);
}

TEST(SphereImageEllipseCentre, RefusesASphereReachingBehindTheCamera) {
  Eigen::Vector2d centre;
  EXPECT_FALSE(sphereImageEllipseCentre({0, 0, 10}, 20, &centre));
  EXPECT_FALSE(sphereImageEllipseCentre({0, 0, 0}, 20, &centre));
}

// The accuracy sweep's scene (seed marker with its tag, built-in rig) and 600 mm poses
// like the sweep's: marker centred between the cameras, tilted.
struct RenderedCase {
  sim::Scene scene;
  Eigen::Isometry3d T_world_left;
  std::unique_ptr<sim::StereoRenderer> renderer;
  RenderedCase(double ftu, double lux,
               const std::vector<std::pair<std::string, double>>* leds_ma = nullptr) {
    scene = sim::parseScene("marker: {apriltag: {id: 0, size_mm: 50}}\n", "test", ".");
    T_world_left = scene.frames[0].T_world_left;
    renderer = std::make_unique<sim::StereoRenderer>(scene);
    renderer->setWater(sim::Water{ftu});
    sim::Light light = scene.light;
    light.ambient_lux = lux;
    if (leds_ma) light.led_current_ma = *leds_ma;
    renderer->setLight(light);
  }
};

// T_left_marker from yaw, pitch, roll (deg) and a translation (mm).
Eigen::Isometry3d markerPose(const double (&ypr_deg)[3], const double (&xyz_mm)[3]) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(ypr_deg[0] * kDeg, ypr_deg[1] * kDeg, ypr_deg[2] * kDeg);
  T.translation() = Eigen::Vector3d(xyz_mm[0], xyz_mm[1], xyz_mm[2]);
  return T;
}

std::vector<Eigen::Isometry3d> posesAt600mm() {
  std::vector<Eigen::Isometry3d> poses;
  const double yaw_pitch_roll[3][3] = {{12, -15, 4}, {-20, 8, -6}, {5, 20, 9}};
  const double xy[3][2] = {{40, 20}, {110, -30}, {70, 35}};
  for (int i = 0; i < 3; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotationFromYawPitchRoll(yaw_pitch_roll[i][0] * kDeg, yaw_pitch_roll[i][1] * kDeg,
                                          yaw_pitch_roll[i][2] * kDeg);
    T.translation() = Eigen::Vector3d(xy[i][0], xy[i][1], 590.0 + 15.0 * i);
    poses.push_back(T);
  }
  return poses;
}

// From the truth, the rim fit must stay at the truth: any bias of the measurement
// model shows here (the former windowed centroids moved 3-6 mm toward the camera at
// 15 FTU by day and ~1.3 degrees in clear water, where the box hides the blue sphere's
// lower rim).
void expectRefinedAtTruth(double ftu, double lux, double max_mm, double max_deg) {
  RenderedCase rc(ftu, lux);
  const ColorClassifier classifier(rc.scene.marker.colors);
  const CentroidRefiner refiner(rc.scene.rig, rc.scene.marker);
  int frame = 0;
  for (const auto& T : posesAt600mm()) {
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
    LabelMap L, R;
    computeLabelMap(pair.left, classifier, {}, &L);
    computeLabelMap(pair.right, classifier, {}, &R);
    const RefineResult r = refiner.refine(L, R, T, &pair.left, &pair.right);
    ASSERT_GT(r.iterations, 0) << "pose " << frame - 1;
    EXPECT_LE((r.T_left_marker.translation() - T.translation()).norm(), max_mm)
        << "pose " << frame - 1;
    EXPECT_LE(rotationAngleBetween(r.T_left_marker, T) / kDeg, max_deg) << "pose " << frame - 1;
  }
}

TEST(CentroidRefiner, StaysAtTheTruthInClearWaterWhereTheBoxHidesTheBlueSpheresRim) {
  expectRefinedAtTruth(0.0, 1280.0, 1.0, 0.5);
}

TEST(CentroidRefiner, StaysAtTheTruthAt15FtuByDayDespiteTheGlowHalo) {
  expectRefinedAtTruth(15.0, 1280.0, 1.5, 0.6);
}

TEST(CentroidRefiner, StaysAtTheTruthAt20FtuByNightWithTheLedsOn) {
  expectRefinedAtTruth(20.0, 80.0, 1.5, 0.6);
}

// The whole estimator with the sweep's protocol (cold start, two tracking frames):
// issue 3's figure at 600 mm and <= 20 FTU is a median within 3 mm and 1 degree; here
// every pose must be.
TEST(RmgaEstimator, RenderedAt600mmAnd20FtuByDayIsWithinThreeMillimetresAndOneDegree) {
  RenderedCase rc(20.0, 1280.0);
  RmgaOptions options;
  options.search.seed = testing::seedFromTestName();
  RmgaEstimator estimator(rc.scene.rig, rc.scene.marker, options);
  uint64_t frame = 0;
  for (const auto& T : posesAt600mm()) {
    estimator.reset();
    PoseEstimate e;
    for (int f = 0; f < 3; ++f) {
      const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
      e = estimator.estimate(pair.left, pair.right);
    }
    EXPECT_TRUE(e.detected);
    EXPECT_TRUE(e.refined);
    EXPECT_LE((e.T_left_marker.translation() - T.translation()).norm(), 3.0);
    EXPECT_LE(rotationAngleBetween(e.T_left_marker, T) / kDeg, 1.0);
  }
}

// At 40 FTU the narrow forward-scatter lobe spreads each rim over 4-5 px (a fall of
// ~0.1 of the contrast per pixel, below the 1-pixel step test): the rim is then found
// on a wider window. Before, no spoke passed and the refiner returned the pose as given.
// (5 mm: the fit's standard error here is 8-10 mm in translation, 0.8-0.9 deg; the rim
// re-centring stops once a round moves less than that, which left pose 2 at 4.06 mm
// where eight rounds had wandered to 3.40.)
TEST(CentroidRefiner, StaysAtTheTruthAt40FtuByNightWhereForwardScatterBlursTheRims) {
  expectRefinedAtTruth(40.0, 80.0, 5.0, 2.0);
}

// Turbid daylight far away (40 FTU, 1280 lx, LEDs at 16 mA, three of the accuracy
// sweep's poses at 842-862 mm): the veil greys the pixels' hue out of the colour
// classes' windows, so the label map's membership inside the red and green spheres
// falls under the spoke test's 0.4 and the rim fit measured no sphere at all (the
// estimator fell back on the silhouette refiner and left these frames undetected). The
// inside-outside colour difference, from which the veil cancels, still carries the
// spheres' hue: measured again with it (when the label map left fewer than two spheres)
// the rim fit takes two spheres in both views and puts the pose near the truth from a
// start 8 mm too far (before: 0 of 6 frames measured).
// Refines the three far poses (two frames each) from a start `start_off_mm` too far along
// the line of sight; returns the position errors of the frames where two spheres were
// measured in both views, and checks each frame's residual.
std::vector<double> refineFarPoses(double start_off_mm, double max_error_mm, int* frames) {
  const std::vector<std::pair<std::string, double>> leds{{"red", 16}, {"green", 16}, {"blue", 16}};
  RenderedCase rc(40.0, 1280.0, &leds);
  const ColorClassifier classifier(rc.scene.marker.colors);
  const CentroidRefiner refiner(rc.scene.rig, rc.scene.marker);
  const double ypr_deg[3][3] = {
      {-10.84, 19.27, -4.76}, {12.46, 13.18, 9.74}, {-6.51, -22.62, 0.26}};
  const double xyz[3][3] = {{-32.3, -12.9, 844.2}, {113.0, -47.6, 861.9}, {104.6, 15.8, 841.4}};
  std::vector<double> errors_mm;
  uint64_t frame = 0;
  *frames = 0;
  for (int p = 0; p < 3; ++p) {
    const Eigen::Isometry3d T = markerPose(ypr_deg[p], xyz[p]);
    Eigen::Isometry3d T_start = T;
    T_start.translation() *= (T.translation().norm() + start_off_mm) / T.translation().norm();
    for (int f = 0; f < 2; ++f, ++*frames) {
      const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
      LabelMap L, R;
      computeLabelMap(pair.left, classifier, {}, &L);
      computeLabelMap(pair.right, classifier, {}, &R);
      const RefineResult r = refiner.refine(L, R, T_start, &pair.left, &pair.right);
      const long both = std::count(r.sphere_views.begin(), r.sphere_views.end(), 2);
      if (both < 2) continue;
      const double error_mm = (r.T_left_marker.translation() - T.translation()).norm();
      errors_mm.push_back(error_mm);
      EXPECT_LT(error_mm, max_error_mm) << "pose " << p << " frame " << f;
      EXPECT_LT(r.rms_px, 2.0) << "pose " << p << " frame " << f;
    }
  }
  return errors_mm;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(CentroidRefiner, MeasuresFarRimsWhoseHueTheDaylitVeilWashedOut) {
  int frames = 0;
  const std::vector<double> errors_mm = refineFarPoses(8.0, 25.0, &frames);
  EXPECT_GE(errors_mm.size(), 5u) << "of " << frames << " frames";
  // Two blurred rims 850 mm away fix the depth to ~10 mm (disparity ~11 mm a pixel
  // there): measured 7.5-23 mm off, median ~10.
  EXPECT_LT(median(errors_mm), 15.0);
}

// The same rims from a start 30 mm too far: the result rests on the rims, not on the
// start (a refiner that did nothing would stay 30 mm off). Measured: median 9.8 mm, two
// of six frames 35-37 mm off (the rims' depth ambiguity at this range).
TEST(CentroidRefiner, FarRimsPullAStartThirtyMillimetresTooFarBackToTheirDepth) {
  int frames = 0;
  const std::vector<double> errors_mm = refineFarPoses(30.0, 45.0, &frames);
  EXPECT_GE(errors_mm.size(), 5u) << "of " << frames << " frames";
  EXPECT_LT(median(errors_mm), 15.0);
}

// The GA's pose in turbid water can put a sphere a radius off its blob (the fitness
// saturates over the glow halo). Here the marker is turned 12 degrees about its z axis
// and shifted 20 mm sideways and toward the camera (spheres 20-35 px, about a radius,
// off their blobs at 600 mm): the
// pull-in brings every sphere back onto its blob and the rim fit then ends at the
// truth; without the pull-in the rim search (0.8-1.25 radii around the prediction)
// misses it.
TEST(CentroidRefiner, PullsAPoseThatMisplacesASphereByARadiusBackOntoTheBlobs) {
  RenderedCase rc(40.0, 80.0);
  const ColorClassifier classifier(rc.scene.marker.colors);
  const CentroidRefiner with(rc.scene.rig, rc.scene.marker);
  const CentroidRefiner without(rc.scene.rig, rc.scene.marker, /*pull_in=*/false);
  int frame = 0;
  double worst_with = 0.0, best_without = 1e9;
  for (const auto& T : posesAt600mm()) {
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
    LabelMap L, R;
    computeLabelMap(pair.left, classifier, {}, &L);
    computeLabelMap(pair.right, classifier, {}, &R);
    Eigen::Isometry3d T_off = T;
    T_off.linear() = T.linear() * Eigen::AngleAxisd(12.0 * kDeg, Eigen::Vector3d::UnitZ());
    T_off.translation() += Eigen::Vector3d(20.0, 0.0, -20.0);
    const PullInResult p =
        pullInOnBlobs(rc.scene.rig, rc.scene.marker, L, R, T_off, {}, &pair.left, &pair.right);
    EXPECT_TRUE(p.moved);
    EXPECT_GE(p.views, 5);
    EXPECT_GT(p.largest_shift_px, 10.0);
    EXPECT_LT(p.rms_after_px, 2.0);
    EXPECT_LT((p.T_left_marker.translation() - T.translation()).norm(), 8.0);
    const RefineResult a = with.refine(L, R, T_off, &pair.left, &pair.right);
    const RefineResult b = without.refine(L, R, T_off, &pair.left, &pair.right);
    worst_with = std::max(worst_with, (a.T_left_marker.translation() - T.translation()).norm());
    EXPECT_LE(rotationAngleBetween(a.T_left_marker, T) / kDeg, 2.5) << "pose " << frame - 1;
    best_without = std::min(best_without, (b.T_left_marker.translation() - T.translation()).norm());
  }
  EXPECT_LE(worst_with, 5.0);
  EXPECT_GT(best_without, 15.0);  // the rim fit alone finds no rim and returns the pose
}

// With only two spheres measured (the marker high in the image, its blue sphere above
// the frame) the rotation about the axis through the other two moves no rim point. The
// fit must correct what it can see and leave that rotation as it was given (for the
// estimator's observability check), not drift along it.
TEST(CentroidRefiner, LeavesTheUnobservableRotationOfATwoSphereFitAsGiven) {
  RenderedCase rc(10.0, 80.0);
  const ColorClassifier classifier(rc.scene.marker.colors);
  const CentroidRefiner refiner(rc.scene.rig, rc.scene.marker);
  const auto& red = rc.scene.marker.spheres[0];
  const auto& green = rc.scene.marker.spheres[1];
  ASSERT_EQ(rc.scene.marker.colors[red.color].name, "red");
  ASSERT_EQ(rc.scene.marker.colors[green.color].name, "green");
  int frame = 0;
  for (const double yaw_deg : {-10.0, 0.0, 12.0}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotationFromYawPitchRoll(yaw_deg * kDeg, 5.0 * kDeg, 0.0);
    T.translation() = Eigen::Vector3d(60.0, -175.0, 600.0);
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
    LabelMap L, R;
    computeLabelMap(pair.left, classifier, {}, &L);
    computeLabelMap(pair.right, classifier, {}, &R);
    // Turned 10 degrees about the red-green axis (marker frame), then shifted 4 mm.
    const Eigen::Vector3d axis = (green.center_mm - red.center_mm).normalized();
    Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
    turn.linear() = Eigen::AngleAxisd(10.0 * kDeg, axis).toRotationMatrix();
    turn.translation() = red.center_mm - turn.linear() * red.center_mm;
    Eigen::Isometry3d T_start = T * turn;
    T_start.translation() += Eigen::Vector3d(3.0, -2.0, 2.0);
    const RefineResult r = refiner.refine(L, R, T_start, &pair.left, &pair.right);
    ASSERT_GT(r.iterations, 0) << "pose " << frame - 1;
    ASSERT_EQ(r.sphere_views.size(), 3u);
    EXPECT_EQ(r.sphere_views[2], 0) << "the blue sphere is outside the frames";
    // The seen spheres are back in place ...
    for (const auto* s : {&red, &green})
      EXPECT_LE((r.T_left_marker * s->center_mm - T * s->center_mm).norm(), 1.5)
          << "pose " << frame - 1;
    // ... and the rotation about their axis is still the given one.
    const Eigen::Isometry3d rest = T.inverse() * r.T_left_marker;
    const Eigen::AngleAxisd aa(rest.linear());
    EXPECT_NEAR(aa.angle() / kDeg, 10.0, 0.5) << "pose " << frame - 1;
    EXPECT_GT(std::abs(aa.axis().dot(axis)), 0.99) << "pose " << frame - 1;
  }
}

// A two-sphere rim fit leaves the rotation about the red-green axis as the GA gave it.
// Clear water at 490 mm (the docking approach's range): the truth turned 65 degrees
// about that axis keeps red and green in place and puts the blue sphere beside its
// image; the search on the image turns it back (within 2 degrees), and leaves the
// truth itself as it is.
TEST(SphereAxisRotation, TurnsATwoSphereFitBackOntoTheThirdSphereInView) {
  RenderedCase rc(0.0, 1280.0);
  const MarkerModel& model = rc.scene.marker;
  const ColorClassifier classifier(model.colors);
  MarkerFitness fitness(rc.scene.rig, model);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(2.0 * kDeg, -3.0 * kDeg, 1.0 * kDeg);
  T.translation() = Eigen::Vector3d(16.0, -25.0, 490.0);
  const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, 0);
  LabelMap L, R;
  computeLabelMap(pair.left, classifier, {}, &L);
  computeLabelMap(pair.right, classifier, {}, &R);
  fitness.setFrame(&L, &R);
  const int red = 0, green = 1;
  ASSERT_EQ(model.colors[model.spheres[red].color].name, "red");
  ASSERT_EQ(model.colors[model.spheres[green].color].name, "green");
  const Eigen::Vector3d ca = T * model.spheres[red].center_mm;
  const Eigen::Vector3d cb = T * model.spheres[green].center_mm;
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = Eigen::AngleAxisd(65.0 * kDeg, (cb - ca).normalized()).toRotationMatrix();
  turn.translation() = 0.5 * (ca + cb) - turn.linear() * (0.5 * (ca + cb));
  const Eigen::Isometry3d T_turned = turn * T;
  ASSERT_GT((T_turned.translation() - T.translation()).norm(), 20.0);
  const Eigen::Isometry3d back = bestRotationAboutSphereAxis(
      fitness, rc.scene.rig, model, T_turned, red, green, RmgaOptions{}.rotation.search_min_gain);
  EXPECT_LT(rotationAngleBetween(back, T) / kDeg, 2.0);
  EXPECT_LT((back.translation() - T.translation()).norm(), 2.0);
  const Eigen::Isometry3d kept = bestRotationAboutSphereAxis(
      fitness, rc.scene.rig, model, T, red, green, RmgaOptions{}.rotation.search_min_gain);
  EXPECT_TRUE(kept.isApprox(T));
}

// Turbid daylight far away (40 FTU, 1280 lx, ~850 mm, LEDs at 16 mA): the veil washes
// the hue out of the seeds' fitness (F 0.2-0.35, under the 0.4 threshold) while the red
// and green rims still stand out and the rim fit puts the pose within ~10-20 mm. Those
// frames are detected by the rim confirmation (two spheres on both rims), and by F alone
// they are not. Since the spokes also take the colour of the inside-outside difference
// (MeasuresFarRimsWhoseHueTheDaylitVeilWashedOut) 8 of the 9 frames are confirmed (4
// before); the two blurred rims fix the depth to ~10 mm, and one frame is 24 mm off.
TEST(RmgaEstimator, TwoSpheresOnTheirRimsConfirmAFarMarkerInTurbidDaylight) {
  const std::vector<std::pair<std::string, double>> leds{{"red", 16}, {"green", 16}, {"blue", 16}};
  RenderedCase rc(40.0, 1280.0, &leds);
  RmgaOptions with;
  with.search.seed = testing::seedFromTestName();
  RmgaOptions without = with;
  without.detection.rim_confirm_rms_px = 0.0;
  RmgaEstimator confirmed(rc.scene.rig, rc.scene.marker, with);
  RmgaEstimator by_fitness(rc.scene.rig, rc.scene.marker, without);
  const double ypr_deg[3][3] = {{-10.8, 19.3, -4.8}, {12.5, 13.2, 9.7}, {-5.0, -12.0, 3.0}};
  const double xyz[3][3] = {{-32.3, -12.9, 844.2}, {113.0, -47.6, 861.9}, {40.0, 20.0, 830.0}};
  int confirmed_only = 0, frames = 0, beyond_20mm = 0;
  uint64_t frame = 0;
  for (int p = 0; p < 3; ++p) {
    const Eigen::Isometry3d T = markerPose(ypr_deg[p], xyz[p]);
    for (int f = 0; f < 3; ++f, ++frames) {
      const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame++);
      confirmed.reset();
      by_fitness.reset();
      const PoseEstimate a = confirmed.estimate(pair.left, pair.right);
      const PoseEstimate b = by_fitness.estimate(pair.left, pair.right);
      const double error_mm = (a.T_left_marker.translation() - T.translation()).norm();
      if (a.detected) {
        EXPECT_LT(error_mm, 30.0) << "pose " << p << " frame " << f;
        beyond_20mm += error_mm >= 20.0;
      }
      if (b.detected) {
        EXPECT_GE(b.fitness, with.detection.threshold);
      }
      if (a.detected && !b.detected) {
        EXPECT_LT(a.fitness, with.detection.threshold);
        ++confirmed_only;
      }
    }
  }
  EXPECT_GE(confirmed_only, 6) << "of " << frames << " frames";
  EXPECT_LE(beyond_20mm, 1) << "of " << frames << " frames";
  std::printf("rim-confirmed only: %d of %d frames\n", confirmed_only, frames);
}

// By night in turbid water the glow biases the blob triangulation toward the camera; the
// blob-consistency check then replaced a pose on good rims by the blob pose. The case is
// the accuracy sweep's (30 FTU, 80 lx, seed 002's 7/11/2 mA, its pose 8 at 836 mm, render
// frame ids 1584-1586, GA seed 1; from a fresh renderer, so the auto-exposure differs a
// little from the sweep's): on the third frame the rim fit from the GA had 838 mm with
// two spheres on both rims and the blob pose, refined on two spheres too, 802 mm (34 mm
// off) and was taken. A blob pose now wins only with more spheres on both rims, or all
// of them with a smaller residual.
TEST(RmgaEstimator, KeepsAPoseOnGoodRimsAgainstAGlowBiasedBlobTriangulation) {
  const std::vector<std::pair<std::string, double>> leds{{"red", 7}, {"green", 11}, {"blue", 2}};
  RenderedCase rc(30.0, 80.0, &leds);
  RmgaOptions options;  // blob_consistency on (the default)
  options.search.seed = 1;
  ASSERT_TRUE(options.blob_consistency.enabled);
  RmgaEstimator estimator(rc.scene.rig, rc.scene.marker, options);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(-0.284436 * kDeg, 2.53933 * kDeg, 4.57677 * kDeg);
  T.translation() = Eigen::Vector3d(119.142, -33.7932, 836.161);
  for (uint64_t frame = 1584; frame <= 1586; ++frame) {
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame);
    const PoseEstimate e = estimator.estimate(pair.left, pair.right);
    EXPECT_TRUE(e.detected) << "frame " << frame;
    EXPECT_LT((e.T_left_marker.translation() - T.translation()).norm(), 10.0) << "frame " << frame;
  }
}

// The contrast measure on a synthetic frame with known answers: a disc 15 px in radius
// whose blue channel is 0.02 (linear) above a background of 0.1, under independent pixel
// noise of 0.014 per channel (the 35 FTU night frames' figures), encoded to 8-bit sRGB.
// Its significance is the contrast over the noise of the difference of the two means
// (~0.0196 / (0.014 sqrt(1/346 + 1/1096)) = 23), its colour is blue and not green; a
// green disc has no blue colour, and empty water stays within noise.
TEST(SphereContrast, SignificanceOfAFaintDiscIsItsContrastOverTheNoiseOfTheMeans) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::normal_distribution<double> noise(0.0, 0.014);
  const auto encode = [](double linear) {
    linear = std::clamp(linear, 0.0, 1.0);
    const double v =
        linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
    return static_cast<uint8_t>(std::lround(255.0 * v));
  };
  const Eigen::Vector2d centre(100.0, 100.0);
  const double radius_px = 15.0;
  const auto frame = [&](const Eigen::Vector3d& disc_bgr) {
    cv::Mat img(200, 200, CV_8UC3);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const bool inside = std::hypot(x - centre.x(), y - centre.y()) <= radius_px;
        for (int c = 0; c < 3; ++c)
          img.at<cv::Vec3b>(y, x)[c] = encode(0.1 + (inside ? disc_bgr[c] : 0.0) + noise(rng));
      }
    return img;
  };
  const ColorClass blue = *defaultColorClass("blue"), green = *defaultColorClass("green");
  SphereContrast c;
  ASSERT_TRUE(measureSphereContrast(frame({0.02, 0.0, 0.0}), centre, radius_px, blue, &c));
  EXPECT_NEAR(c.significance(), 23.0, 4.0);
  EXPECT_NEAR(c.signal, 0.0196, 0.002);
  EXPECT_GE(c.colour, 0.5);
  EXPECT_LT(contrastColourMembership(green, c.difference_bgr), 0.5);
  ASSERT_TRUE(measureSphereContrast(frame({0.0, 0.02, 0.0}), centre, radius_px, blue, &c));
  EXPECT_LT(c.colour, 0.5);
  const cv::Mat water = frame({0.0, 0.0, 0.0});
  ASSERT_TRUE(measureSphereContrast(water, centre, radius_px, blue, &c));
  EXPECT_LT(std::abs(c.significance()), 4.0);
  // From 7 px off the disc is found, but only within the plateau of the measure: for a
  // sharp uniform disc the inside (0.7 radii) and the ring (1.3-1.8) stay on their sides
  // for any offset up to 0.3 radii (4.5 px here), so the place is that uncertain (the
  // blurred, glowing spheres of the turbid frames give a peak instead: 0.1-1 px for the
  // bright ones there).
  Eigen::Vector2d found;
  ASSERT_TRUE(locateSphereByContrast(frame({0.02, 0.0, 0.0}), centre + Eigen::Vector2d(6, -4),
                                     radius_px, blue, radius_px, &found, &c));
  EXPECT_LT((found - centre).norm(), 0.3 * radius_px + 1.0);
  EXPECT_GT(c.significance(), 15.0);
  // A disc leaving the image is not measured.
  EXPECT_FALSE(measureSphereContrast(water, Eigen::Vector2d(5.0, 100.0), radius_px, blue, &c));
}

// By night (seed 002's currents red 7, green 11, blue 2 mA) at 35 FTU, ~800 mm, the blue
// LED is too faint for its pixels' hue (fitness scores 0-0.26 where it is, the seen test
// fails) while its disc stands 35-45 noise sigmas above the water around it in linear
// light. The case is the accuracy sweep's 35 FTU night pose 2 (render frame ids 1806-1808,
// GA seed 1, a cold start and two tracking frames as the sweep runs it): without the
// contrast search the rotation about the red-green axis came from the prior and the last
// frame was 37 mm / 78 degrees off (measured); with it every frame is within 3 mm and
// 2 degrees (measured 1.2-1.6 mm, 0.7-0.8 degrees).
const double kSweep35NightPose2Ypr[3] = {-12.5111, -10.4068, 6.06473};
const double kSweep35NightPose2Xyz[3] = {43.7337, -27.8366, 794.826};
const std::vector<std::pair<std::string, double>> kNightLedsMa{
    {"red", 7}, {"green", 11}, {"blue", 2}};

TEST(RmgaEstimator, FindsTheFaintBlueLedByItsContrastAt35FtuByNight) {
  RenderedCase rc(35.0, 80.0, &kNightLedsMa);
  const Eigen::Isometry3d T = markerPose(kSweep35NightPose2Ypr, kSweep35NightPose2Xyz);
  RmgaOptions with;
  with.search.seed = 1;
  RmgaOptions without = with;
  without.rotation.contrast_search = false;
  // Blob triangulation on the blobs' bright cores finds this blue LED as well (3.8 mm off
  // in the last frame, measured): off, so that the case tests the search alone.
  without.blob_cores = false;
  RmgaEstimator searched(rc.scene.rig, rc.scene.marker, with);
  RmgaEstimator by_prior(rc.scene.rig, rc.scene.marker, without);
  double last_without_mm = 0.0;
  for (uint64_t frame = 1806; frame <= 1808; ++frame) {
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, frame);
    const PoseEstimate a = searched.estimate(pair.left, pair.right);
    const PoseEstimate b = by_prior.estimate(pair.left, pair.right);
    EXPECT_TRUE(a.detected) << "frame " << frame;
    EXPECT_LT((a.T_left_marker.translation() - T.translation()).norm(), 3.0) << "frame " << frame;
    EXPECT_LT(rotationAngleBetween(a.T_left_marker, T) / kDeg, 2.0) << "frame " << frame;
    last_without_mm = (b.T_left_marker.translation() - T.translation()).norm();
  }
  // The case still holds what it guards: by the prior the last frame is a wrong report.
  EXPECT_GT(last_without_mm, 20.0);
}

// The search itself on the first of those frames: from the truth turned 60 degrees about
// the red-green axis (blue then on empty water, the origin 26 mm off) it comes back
// within 3 mm and 2 degrees. With the blue LED off the blue sphere is not in the frame
// (a passive sphere by 80 lx through 35 FTU): nothing passes, not found, and the
// estimator falls back on its prior rather than on a place of noise.
TEST(SphereAxisRotation, FindsTheThirdSphereByContrastOnlyWhereTheFrameShowsIt) {
  const Eigen::Isometry3d T = markerPose(kSweep35NightPose2Ypr, kSweep35NightPose2Xyz);
  const int red = 0, green = 1, blue = 2;
  for (const bool blue_on : {true, false}) {
    std::vector<std::pair<std::string, double>> leds = kNightLedsMa;
    if (!blue_on) leds.back().second = 0.0;
    RenderedCase rc(35.0, 80.0, &leds);
    const MarkerModel& model = rc.scene.marker;
    ASSERT_EQ(model.colors[model.spheres[blue].color].name, "blue");
    const sim::RenderedPair pair = rc.renderer->render(rc.T_world_left, T, 1806);
    // At the truth: the blue disc against its ring, in the weaker view.
    double weaker = 1e9;
    for (bool right : {false, true}) {
      Eigen::Vector2d uv;
      double radius_px;
      ASSERT_TRUE(sphereImageInView(rc.scene.rig, model, T, blue, right, &uv, &radius_px));
      SphereContrast c;
      ASSERT_TRUE(measureSphereContrast(right ? pair.right : pair.left, uv, radius_px,
                                        model.colors[model.spheres[blue].color], &c));
      weaker = std::min(weaker, c.colour >= 0.5 ? c.significance() : 0.0);
    }
    const Eigen::Vector3d ca = T * model.spheres[red].center_mm;
    const Eigen::Vector3d cb = T * model.spheres[green].center_mm;
    const Eigen::Isometry3d T_turned =
        turnedAboutAxis(T, 0.5 * (ca + cb), (cb - ca).normalized(), 60.0 * kDeg);
    ASSERT_GT((T_turned.translation() - T.translation()).norm(), 20.0);
    const AxisContrastResult r = rotationAboutSphereAxisByContrast(
        rc.scene.rig, model, T_turned, red, green, pair.left, pair.right);
    if (blue_on) {
      EXPECT_GT(weaker, 20.0);  // measured 34-45
      ASSERT_TRUE(r.found);
      EXPECT_LT((r.T_left_marker.translation() - T.translation()).norm(), 3.0);
      EXPECT_LT(rotationAngleBetween(r.T_left_marker, T) / kDeg, 2.0);
    } else {
      EXPECT_LT(weaker, 5.0);
      EXPECT_FALSE(r.found);
    }
    std::printf("blue LED %s: weaker view %.1f sigma at the truth, found %d\n",
                blue_on ? "2 mA" : "off", weaker, r.found);
  }
}

}  // namespace
}  // namespace vdock
