#pragma once
// Pull-in of a marker pose onto the spheres' colour blobs, before the rim fit.
//
// The rim fit (CentroidRefiner) searches each rim within 0.8-1.25 radii of where the
// pose puts it, so it cannot repair a pose that misplaces a sphere by more than a
// fraction of its radius. The GA does that in turbid water: at 40 FTU the glow halo
// spreads a sphere's colour over several radii, the fitness saturates over the whole
// halo and the GA's pose may put a sphere 1-1.5 radii off its blob (the rim fit then
// fits the other two spheres, leaves the rotation about their axis wrong and moves the
// range by 20 mm to reconcile). Starting from the predicted centres, each sphere-view
// is moved by mean shift (the weighted centroid in a disc of the predicted radius,
// repeated until it stops) with the weight the sphere's colour membership times the
// pixel's brightest channel in linear light: the membership alone saturates over the
// glow-dilated blob, a plateau on which mean shift stops wherever it starts, while the
// light of an LED (and of its halo) falls off from its disc, so the weighted shift climbs
// from anywhere on the halo to the sphere; without frames the membership alone is used.
// The pose is then fitted to the blob centres in both views
// (Levenberg-Marquardt on the reprojected sphere centres, numeric Jacobian). The
// centroid is biased by an occluding box or an uneven halo by a pixel or two, which the
// rim fit that follows removes; this stage only has to bring every sphere within its
// rim fit's reach.
//
// A sphere-view takes part when its predicted centre lies in the image and the disc
// around the converged centre holds a mean membership of at least min_mean_membership.
// Needs two spheres in both views. With only two, the rotation about their axis moves no
// blob centre; the damped step is not kept off it exactly (unlike the rim fit's), but the
// rim fit that follows leaves that rotation alone and step 7 of the estimator resolves it.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

struct PullInOptions {
  double min_mean_membership = 0.3;
  int max_shift_iterations = 12;
  double window_radii = 1.0;  // mean-shift disc radius, in predicted sphere radii
};

struct PullInResult {
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();
  int views = 0;                  // sphere-views whose blob centre was found
  int spheres_in_both = 0;        // spheres found in both views
  double rms_before_px = 0.0;     // predicted vs blob centres at the given pose
  double rms_after_px = 0.0;      // ... at the fitted pose
  double largest_shift_px = 0.0;  // largest blob-centre offset from its prediction
  bool moved = false;             // T_left_marker differs from the given pose
};

// left_bgr / right_bgr: the frames of the label maps (8-bit BGR, sRGB), or null.
PullInResult pullInOnBlobs(const StereoRig& rig, const MarkerModel& model, const LabelMap& left,
                           const LabelMap& right, const Eigen::Isometry3d& T_left_marker,
                           const PullInOptions& options = {}, const cv::Mat* left_bgr = nullptr,
                           const cv::Mat* right_bgr = nullptr);

}  // namespace vdock
