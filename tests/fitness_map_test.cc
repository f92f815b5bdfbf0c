// The fitness map (estimate/rmga/fitness_map.h): its axes parse and build the poses they
// name, and on a rendered pair (the simulator places the marker; the truth is used only
// for that and to score) the map's peak lands at the true pose.

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "core/error.h"
#include "estimate/rmga/fitness_map.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d markerPose(double x, double y, double z, double yaw_deg, double pitch_deg,
                             double roll_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(yaw_deg * kDeg, pitch_deg * kDeg, roll_deg * kDeg);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(PoseAxisParsing, NamesTheSixCoordinatesAndSphereAxesByColourOrIndex) {
  const MarkerModel model = seedMarker();
  const auto xy = parsePoseAxisPair("x,y", model, "--axes");
  EXPECT_EQ(xy[0].kind, PoseAxis::Kind::kX);
  EXPECT_EQ(xy[1].kind, PoseAxis::Kind::kY);
  EXPECT_EQ(xy[0].columnName(), "x_mm");
  const auto yt = parsePoseAxisPair("yaw,red-green", model, "--axes");
  EXPECT_EQ(yt[0].kind, PoseAxis::Kind::kYaw);
  EXPECT_EQ(yt[0].columnName(), "yaw_deg");
  ASSERT_EQ(yt[1].kind, PoseAxis::Kind::kTurn);
  EXPECT_EQ(yt[1].sphere_a, 0);  // the seed marker: red, green, blue
  EXPECT_EQ(yt[1].sphere_b, 1);
  EXPECT_EQ(yt[1].columnName(), "turn_red_green_deg");
  EXPECT_TRUE(yt[1].isAngle());
  const PoseAxis by_index = parsePoseAxis("0-2", model, "--axes");
  EXPECT_EQ(by_index.kind, PoseAxis::Kind::kTurn);
  EXPECT_EQ(by_index.sphere_a, 0);
  EXPECT_EQ(by_index.sphere_b, 2);
  for (const char* t : {"pitch", "roll", "z"})
    EXPECT_FALSE(parsePoseAxis(t, model, "--axes").kind == PoseAxis::Kind::kTurn) << t;
}

TEST(PoseAxisParsing, RefusesWhatIsNotTwoDifferentKnownAxesNamingTheOption) {
  const MarkerModel model = seedMarker();
  for (const char* bad : {"x", "x,x", "x,y,z", "q,y", "x,", ",y", "red-red,x", "red-purple,x",
                          "7-1,x", "x,-green", "X,y", "red-green,green-red-blue"}) {
    try {
      parsePoseAxisPair(bad, model, "--axes");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "--axes") << bad;
      EXPECT_NE(std::string(e.what()).find("--axes"), std::string::npos) << bad;
    }
  }
  EXPECT_NO_THROW(parsePoseAxisPair("red-green,green-blue", model, "--axes"));
}

TEST(FitnessMapSpec, RefusesBadRangesAndStepsNamingTheField) {
  const MarkerModel model = seedMarker();
  FitnessMapSpec spec;
  spec.T_centre = markerPose(60, 0, 600, 0, 0, 0);
  spec.axes = parsePoseAxisPair("x,y", model, "--axes");
  std::string field, error;
  ASSERT_TRUE(spec.isValid(model, &field, &error)) << error;
  EXPECT_EQ(spec.count(0), 101);
  spec.step[1] = 0.3;
  EXPECT_EQ(spec.count(1), 2 * 166 + 1);
  const auto expectInvalid = [&](FitnessMapSpec s, const std::string& f) {
    std::string got_field, got_error;
    EXPECT_FALSE(s.isValid(model, &got_field, &got_error)) << f;
    EXPECT_EQ(got_field, f) << got_error;
    EXPECT_FALSE(got_error.empty());
  };
  FitnessMapSpec s = spec;
  s.step[0] = -1;
  expectInvalid(s, "step");
  s = spec;
  s.step[0] = NAN;
  expectInvalid(s, "step");
  s = spec;
  s.step[1] = 0.001;  // 100001 values
  expectInvalid(s, "step");
  s = spec;
  s.step[0] = 150;  // wider than the whole range
  expectInvalid(s, "step");
  s = spec;
  s.half_range[1] = 0;
  expectInvalid(s, "half_range");
  s = spec;
  s.axes[1] = s.axes[0];
  expectInvalid(s, "axes");
}

// Every grid pose's coordinates on the map (fitnessMapCoordinates) are the centre's plus
// the offsets (a turn: the offset), for every kind of pair.
TEST(FitnessMapPose, PutsTheGridPointWhereItsAxesSay) {
  const MarkerModel model = seedMarker();
  const Eigen::Isometry3d centre = markerPose(40, -25, 620, 12, -8, 5);
  const char* pairs[] = {"x,y",         "z,x",          "yaw,pitch",      "roll,z",
                         "red-green,x", "z,green-blue", "yaw,green-blue", "red-blue,roll"};
  for (const char* p : pairs) {
    FitnessMapSpec spec;
    spec.T_centre = centre;
    spec.axes = parsePoseAxisPair(p, model, "--axes");
    const Eigen::Vector2d c0 = fitnessMapCoordinates(spec, model, centre);
    for (int k = 0; k < 2; ++k)
      if (spec.axes[k].kind == PoseAxis::Kind::kTurn) {
        EXPECT_NEAR(c0[k], 0.0, 1e-9) << p;
      }
    for (double du : {-30.0, 0.0, 7.5, 45.0})
      for (double dv : {-12.0, 0.0, 33.0}) {
        const Eigen::Isometry3d T = fitnessMapPose(spec, model, du, dv);
        ASSERT_TRUE(isValidPose(T)) << p;
        const Eigen::Vector2d c = fitnessMapCoordinates(spec, model, T);
        EXPECT_NEAR(c[0], c0[0] + du, 1e-5) << p << " " << du << " " << dv;
        EXPECT_NEAR(c[1], c0[1] + dv, 1e-5) << p << " " << du << " " << dv;
        // A turn keeps both spheres' centres where they were, shifted by the translation.
        for (int k = 0; k < 2; ++k) {
          const PoseAxis& a = spec.axes[k];
          if (a.kind != PoseAxis::Kind::kTurn || spec.axes[1 - k].isAngle()) continue;
          Eigen::Vector3d shift = Eigen::Vector3d::Zero();
          shift[static_cast<int>(spec.axes[1 - k].kind)] = k == 0 ? dv : du;
          for (int s : {a.sphere_a, a.sphere_b})
            EXPECT_LT((T * model.spheres[s].center_mm - centre * model.spheres[s].center_mm - shift)
                          .norm(),
                      1e-6)
                << p;
        }
        // The coordinates the map does not move stay the centre's.
        if (spec.axes[0].isAngle() || spec.axes[1].isAngle()) continue;
        EXPECT_LT(rotationAngleBetween(T, centre), 1e-9) << p;
      }
  }
}

// Facing the camera, the red-green axis is the marker's x axis, about which roll turns:
// every turn fits a pose on that line, and the smallest (none) is taken.
TEST(FitnessMapPose, TakesNoTurnWhereTheTurnIsTheEulerAngleItself) {
  const MarkerModel model = seedMarker();
  FitnessMapSpec spec;
  spec.T_centre = markerPose(60, 0, 600, 0, 0, 0);
  spec.axes = parsePoseAxisPair("roll,red-green", model, "--axes");
  const Eigen::Vector2d c = fitnessMapCoordinates(spec, model, spec.T_centre);
  EXPECT_NEAR(c[0], 0.0, 1e-9);
  EXPECT_NEAR(c[1], 0.0, 1e-9);
  const Eigen::Vector2d r = fitnessMapCoordinates(spec, model, markerPose(60, 0, 600, 0, 0, 20));
  EXPECT_NEAR(r[0], 20.0, 1e-6);
  EXPECT_NEAR(r[1], 0.0, 1e-9);
}

// The simulator's default scene (clear water, 1280 lx, the seed's LED currents) with the
// marker at a tilted pose 600 mm ahead.
struct RenderedPair {
  sim::Scene scene = sim::parseScene("", "fitness map test", ".");
  Eigen::Isometry3d truth = markerPose(70, 15, 610, 10, -12, 6);
  LabelMap left, right;
  std::unique_ptr<MarkerFitness> fitness;
  RenderedPair() {
    sim::StereoRenderer renderer(scene);
    const sim::RenderedPair pair = renderer.render(scene.frames[0].T_world_left, truth, 0);
    const ColorClassifier classifier(scene.marker.colors);
    computeLabelMap(pair.left, classifier, {}, &left);
    computeLabelMap(pair.right, classifier, {}, &right);
    fitness = std::make_unique<MarkerFitness>(scene.rig, scene.marker);
    fitness->setFrame(&left, &right);
  }
};

const RenderedPair& renderedPair() {
  static const RenderedPair p;
  return p;
}

TEST(FitnessMapOnARenderedPair, PeaksAtTheTruePositionFromAnOffCentre) {
  const RenderedPair& p = renderedPair();
  FitnessMapSpec spec;
  spec.axes = parsePoseAxisPair("x,y", p.scene.marker, "--axes");
  // Centred 12 mm and -9 mm off the truth, the other coordinates true.
  spec.T_centre = p.truth;
  spec.T_centre.translation() += Eigen::Vector3d(12, -9, 0);
  spec.half_range = {40, 40};
  spec.step = {1, 1};
  const FitnessMap map = computeFitnessMap(*p.fitness, spec);
  ASSERT_EQ(map.u.size(), 81u);
  // Within 4 mm (~4.6 px): F's top is a few mm wide on these renders (the peak of an x-y
  // map lay 0-3.5 mm off the truth on each axis over 4 poses at 500-650 mm, 2 noise
  // draws, day and night: bench/fitness_map_peaks).
  EXPECT_NEAR(map.u[map.peak_i], p.truth.translation().x(), 4.0);
  EXPECT_NEAR(map.v[map.peak_j], p.truth.translation().y(), 4.0);
  EXPECT_GT(map.peak.total, 0.9);
  EXPECT_LT((map.T_peak.translation() - p.truth.translation()).norm(), 4.0);
  // A peak, not a plateau: 20 mm off it the fitness has fallen by more than half.
  EXPECT_LT(map.at(map.peak_i + 20 < 81 ? map.peak_i + 20 : map.peak_i - 20, map.peak_j).total,
            0.5 * map.peak.total);
}

// Depth is F's weak axis: its top is 20-40 mm wide (the peak of a depth-x map lay 15.5 mm
// closer to 26.5 mm farther than the truth over 4 poses at 500-650 mm, 2 noise draws, day
// and night: bench/fitness_map_peaks), so the depth is held to 20 mm, half the centre's
// offset; the turn to 4 deg (-3.5..+4 deg in the same scan of pitch and the turn).
TEST(FitnessMapOnARenderedPair, PeaksNearTheTrueDepthAndAtTheTrueTurn) {
  const RenderedPair& p = renderedPair();
  FitnessMapSpec spec;
  spec.axes = parsePoseAxisPair("z,red-green", p.scene.marker, "--axes");
  spec.T_centre = p.truth;
  spec.T_centre.translation().z() += 40;
  spec.half_range = {80, 90};
  spec.step = {2, 2};
  const FitnessMap map = computeFitnessMap(*p.fitness, spec);
  EXPECT_NEAR(map.u[map.peak_i], p.truth.translation().z(), 20.0);
  EXPECT_NEAR(map.v[map.peak_j], 0.0, 4.0);
  EXPECT_GT(map.peak.total, 0.9);
}

}  // namespace
}  // namespace vdock
