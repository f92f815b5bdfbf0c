#pragma once
// The seed-faithful fitness, FROZEN: seed 000/002's matching score, written once here
// for calibrating the simulator's water (seed 000 Fig. 9) so that later changes to
// vdock's estimators never move that calibration. Do not tune it; it is not used for
// estimation.
//
// For each sphere and each camera, the sphere is projected at the given pose: points
// inside its projected disk (37 points on rings at 0, 0.3, 0.6, 0.85 r) count for a
// match, points on a ring outside it (36 points at 1.25 r and 1.5 r) count against:
//   F_hue = mean over spheres and cameras of clip(in_hue - out_hue, 0, 1),
//     with a point matching when its hue is within the colour's fixed window
//     (red 0 +- 30, green 120 +- 40, blue 230 +- 35 deg), S >= 0.3 and V >= 0.15;
//   F_Bd  = the same with "bright" (luma Y' = 0.299 R + 0.587 G + 0.114 B >= 0.55)
//     in place of the hue match;
//   F = F_hue + F_Bd - F_hue F_Bd   (seed 002, Eq. 1).

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock::sim {

struct SeedFitness {
  double hue = 0, brightness = 0, combined = 0;
};

// Images are 8-bit BGR. The marker's sphere colours must be red, green or blue.
SeedFitness seedFitness(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const StereoRig& rig,
                        const MarkerModel& marker, const Eigen::Isometry3d& T_left_marker);

}  // namespace vdock::sim
