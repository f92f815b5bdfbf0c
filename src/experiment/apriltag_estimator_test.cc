// The AprilTag baseline on a simulated render (here because it needs the simulator,
// which comes after the estimate layer).

#include <gtest/gtest.h>

#include "estimate/apriltag_estimator.h"
#include "geometry/se3.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock {
namespace {

TEST(AprilTagEstimator, RecoversTheMarkerPoseOfAClearRender) {
  const sim::Scene scene = sim::parseScene(
      "marker: {apriltag: {id: 5, size_mm: 50}}\n"
      "frames: [{T_left_marker: {position_mm: [70, 10, 550], ypr_deg: [8, -5, 3]}}]\n",
      "t.yaml", ".");
  sim::StereoRenderer r(scene);
  const sim::RenderedPair pair = r.render(scene.frames[0], 0);
  AprilTagOptions o;
  o.tag_id = 5;
  o.tag_size_mm = 50;
  AprilTagEstimator tag(scene.rig, scene.marker, o);
  const PoseEstimate e = tag.estimate(pair.left, pair.right);
  ASSERT_TRUE(e.detected);
  const Eigen::Isometry3d T = scene.frames[0].T_left_marker();
  EXPECT_LT((e.T_left_marker.translation() - T.translation()).norm(), 3.0);
  EXPECT_LT(rotationAngleBetween(e.T_left_marker, T), 3.0 * 3.14159265 / 180.0);
  o.tag_id = 6;  // another id is not this marker
  AprilTagEstimator other(scene.rig, scene.marker, o);
  EXPECT_FALSE(other.estimate(pair.left, pair.right).detected);
}

}  // namespace
}  // namespace vdock
