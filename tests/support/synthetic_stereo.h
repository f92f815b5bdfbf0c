#pragma once
// Test fixture: stereo pairs of the marker drawn directly at its projected position,
// with shading, anti-aliased edges, a textured background, clutter and noise. Not a
// simulator (that is src/sim): it exists so that estimator tests know the exact truth
// and do not depend on the renderer.

#include <cstdint>
#include <utility>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock::testing {

struct SyntheticOptions {
  uint64_t seed = 1;
  double noise_sigma = 3.0;  // Gaussian noise per channel, 8-bit levels
  int clutter = 8;           // random near-neutral rectangles on a backdrop
  bool distractor = false;   // adds a saturated red bar (same hue as the red sphere)
  cv::Scalar background_bgr{95, 105, 70};
  double sphere_value = 220.0;  // brightness of a lit sphere's colour (0..255)
  double glow_px = 0.0;         // Gaussian glow around each sphere (0 = none)
};

// Draws the marker posed by T_cam_marker into `bgr` (8-bit, already holding a background).
void paintMarker(const PinholeCamera& camera, const Eigen::Isometry3d& T_cam_marker,
                 const MarkerModel& model, double sphere_value, cv::Mat* bgr);

std::pair<cv::Mat, cv::Mat> synthesizeStereoPair(const StereoRig& rig, const MarkerModel& model,
                                                 const Eigen::Isometry3d& T_left_marker,
                                                 const SyntheticOptions& options);

// A 640x480 rig with 120 mm baseline, fx = 700 px and mild distortion.
StereoRig exampleRig();

}  // namespace vdock::testing
