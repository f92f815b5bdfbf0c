// The RM-GA on rendered turbid scenes where only two of the seed marker's three spheres
// can be seen: the rotation about the axis through them is not observable, and the
// estimator must not report the arbitrary (flipped) rotations the GA settles on.

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "control/docking_scenario.h"
#include "estimate/rmga/rmga_estimator.h"
#include "experiment/accuracy_sweep.h"
#include "experiment/rendered_stereo_perception.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

// 40 FTU by day, 900 mm from the marker, the vehicle 307 mm below it (where the docking
// runs first detected it after sinking in Search): the blue sphere is above the image,
// red and green at its top edge. Before the observability check the reported rotation
// flipped by 110-180 deg about the red-green axis within a few frames; now the prior
// leaves 20-45 deg (the marker face assumed turned toward the camera).
TEST(MarkerObservability, TwoSpheresAtTheImageEdgeAt900mmIn40FtuDoNotGiveFlippedRotations) {
  DockingScenario sc =
      readDockingScenario(std::string(VDOCK_SOURCE_DIR) + "/data/scenarios/pool_40ftu_1280lx.json");
  const sim::Scene scene = dockingScene(sc);
  sim::StereoRenderer renderer(scene);
  const Eigen::Isometry3d T_pool_world = sc.rovWorldInPool();
  const Eigen::Isometry3d T_pool_marker = T_pool_world * sc.T_world_marker();
  const Eigen::Vector3d p_marker = sc.T_world_marker().translation();
  const VehicleState vehicle =
      vehicleStateAt(p_marker + Eigen::Vector3d(-250.0 - 900.0, 40.0, 307.0), 5.0 * kRadPerDeg);
  sim::FramePoses poses;
  poses.T_world_left = T_pool_world * vehicle.T_world_vehicle() * sc.T_vehicle_left;
  poses.T_world_marker = T_pool_marker;
  const Eigen::Isometry3d T_truth = poses.T_world_left.inverse() * T_pool_marker;
  int reported = 0;
  for (uint64_t seed : {1000u, 1002u, 1003u}) {
    RmgaOptions options;
    options.search.generations = sc.generations_per_frame;
    options.search.seed = seed;
    RmgaEstimator estimator(scene.rig, scene.marker, options);
    for (int frame = 0; frame < 8; ++frame) {
      const sim::RenderedPair pair = renderer.render(poses, 100 * seed + frame);
      const PoseEstimate e = estimator.estimate(pair.left, pair.right);
      if (!e.detected) continue;
      ++reported;
      EXPECT_LT(rotationAngleBetween(e.T_left_marker, T_truth) / kRadPerDeg, 60.0)
          << "seed " << seed << " frame " << frame;
    }
  }
  EXPECT_GE(reported, 10);  // the position is still reported (the controller can rise)
}

// 35 FTU by night (80 lx, LEDs 7/11/2 mA), pose 17 of the accuracy sweep (783 mm): the
// 2 mA blue sphere is too dim to label, and the GA laid it over the red sphere's glow
// (rotation error 126 deg, 59 mm, reported detected). It must not be reported wrong.
TEST(MarkerObservability, DimBlueSphereAt35FtuNightIsNotReportedWithAFlippedPose) {
  experiment::AccuracySweepOptions o;
  std::ostringstream yaml;
  yaml << "marker: {apriltag: {id: 0, size_mm: 50}}\n";
  const sim::Scene scene = sim::parseScene(yaml.str(), "test", ".");
  sim::StereoRenderer renderer(scene);
  renderer.setWater(sim::Water{35.0});
  sim::Light light = scene.light;
  light.ambient_lux = 80.0;
  renderer.setLight(light);
  const Eigen::Isometry3d T_truth = experiment::sweepPoses(o)[17];
  int wrong = 0;
  for (uint64_t seed : {1u, 2u, 3u}) {
    RmgaOptions options;
    options.search.seed = seed;
    RmgaEstimator estimator(scene.rig, scene.marker, options);
    for (int frame = 0; frame < 3; ++frame) {
      const sim::RenderedPair pair =
          renderer.render(scene.frames[0].T_world_left, T_truth, 10 * seed + frame);
      const PoseEstimate e = estimator.estimate(pair.left, pair.right);
      const double error_mm = (e.T_left_marker.translation() - T_truth.translation()).norm();
      wrong += e.detected && (error_mm > 20.0 ||
                              rotationAngleBetween(e.T_left_marker, T_truth) / kRadPerDeg > 45.0);
    }
  }
  EXPECT_LE(wrong, 1);
}

// 40 FTU by night, pose 19 of the accuracy sweep (451 mm): without the blob
// consistency check 8 of these 9 frames were reported detected more than 20 mm off; the
// three triangulated sphere centres put the pose right.
TEST(MarkerObservability, BlobTriangulationOverridesAWrongGaPoseAt40FtuNight) {
  experiment::AccuracySweepOptions o;
  std::ostringstream yaml;
  yaml << "marker: {apriltag: {id: 0, size_mm: 50}}\n";
  const sim::Scene scene = sim::parseScene(yaml.str(), "test", ".");
  sim::StereoRenderer renderer(scene);
  renderer.setWater(sim::Water{40.0});
  sim::Light light = scene.light;
  light.ambient_lux = 80.0;
  renderer.setLight(light);
  const Eigen::Isometry3d T_truth = experiment::sweepPoses(o)[19];
  int wrong = 0, right = 0;
  for (uint64_t seed : {1u, 2u, 3u}) {
    RmgaOptions options;
    options.search.seed = seed;
    RmgaEstimator estimator(scene.rig, scene.marker, options);
    for (int frame = 0; frame < 3; ++frame) {
      const sim::RenderedPair pair =
          renderer.render(scene.frames[0].T_world_left, T_truth, 10 * seed + frame);
      const PoseEstimate e = estimator.estimate(pair.left, pair.right);
      const double error_mm = (e.T_left_marker.translation() - T_truth.translation()).norm();
      wrong += e.detected && error_mm > 20.0;
      right += e.detected && error_mm <= 20.0;
    }
  }
  EXPECT_LE(wrong, 2);
  EXPECT_GE(right, 6);
}

}  // namespace
}  // namespace vdock
