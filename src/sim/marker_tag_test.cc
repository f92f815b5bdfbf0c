// The AprilTag on the marker box face: rendered where its corners project.

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "geometry/se3.h"
#include "sim/apriltag_bitmap.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"

namespace vdock::sim {
namespace {

TEST(AprilTagBitmap, Tag36h11HasWhiteBorderAndBlackRing) {
  const cv::Mat b = aprilTagBitmap("tag36h11", 3);
  ASSERT_EQ(b.rows, 10);
  ASSERT_EQ(b.cols, 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(b.at<uint8_t>(0, i), 255);
    EXPECT_EQ(b.at<uint8_t>(9, i), 255);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(b.at<uint8_t>(1, i), 0);
    EXPECT_EQ(b.at<uint8_t>(i, 8), 0);
  }
  EXPECT_THROW(aprilTagBitmap("tag36h11", 587), InputError);
}

TEST(MarkerTag, SceneRejectsTagLargerThanFace) {
  EXPECT_THROW(parseScene("marker: {apriltag: {size_mm: 90}}", "t.yaml", "."), InputError);
  EXPECT_THROW(parseScene("marker: {apriltag: {id: 1.5}}", "t.yaml", "."), InputError);
  EXPECT_THROW(parseScene("marker: {apriltag: {family: tag16h5}}", "t.yaml", "."), InputError);
}

TEST(MarkerTag, DetectedCornersMatchProjectedCorners) {
  Scene scene = parseScene(
      "marker: {apriltag: {id: 7, size_mm: 50}}\n"
      "frames: [{T_left_marker: {position_mm: [40, -10, 600], ypr_deg: [10, -8, 3]}}]\n",
      "t.yaml", ".");
  StereoRenderer r(scene);
  const RenderedPair pair = r.render(scene.frames[0], 0);
  // Undistort to the pinhole model K (lines stay straight for the detector).
  const PinholeCamera& cam = scene.rig.left;
  cv::Mat K(3, 3, CV_64F), D(1, 8, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K.at<double>(i, j) = cam.K()(i, j);
  for (int i = 0; i < 8; ++i) D.at<double>(0, i) = cam.distortion().coeffs[i];
  cv::Mat gray, und;
  cv::cvtColor(pair.left, gray, cv::COLOR_BGR2GRAY);
  cv::undistort(gray, und, K, D, K);

  apriltag_family_t* tf = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);
  td->quad_decimate = 1.0;
  image_u8_t im{und.cols, und.rows, static_cast<int32_t>(und.step), und.data};
  zarray_t* dets = apriltag_detector_detect(td, &im);
  ASSERT_EQ(zarray_size(dets), 1);
  apriltag_detection_t* det;
  zarray_get(dets, 0, &det);
  EXPECT_EQ(det->id, 7);
  // AprilTag's corner order: (-1, 1), (1, 1), (1, -1), (-1, -1) in tag units with y
  // up in its own convention, i.e. bottom-left, bottom-right, top-right, top-left in
  // the image for an upright tag; tag frame = marker frame (x right, y down).
  const Eigen::Isometry3d T_left_tag = scene.frames[0].T_left_marker() * T_marker_tag(scene.marker);
  const double h = 25.0;
  const Eigen::Vector3d corners[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = T_left_tag * corners[i];
    const Eigen::Vector3d uv = cam.K() * (p / p.z());
    EXPECT_NEAR(det->p[i][0], uv.x(), 1.0) << "corner " << i;
    EXPECT_NEAR(det->p[i][1], uv.y(), 1.0) << "corner " << i;
  }
  apriltag_detections_destroy(dets);
  apriltag_detector_destroy(td);
  tag36h11_destroy(tf);
}

}  // namespace
}  // namespace vdock::sim
