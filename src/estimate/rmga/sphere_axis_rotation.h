#pragma once
// The one rotation a two-sphere rim fit leaves open, searched on the image.
//
// With exactly two spheres measured on their rims (CentroidRefiner) the rotation of
// the marker about the axis through their centres moves no rim point: the fit keeps it
// as the GA gave it. When the GA's pose is turned about that axis (a local optimum of
// the fitness: clear water at 490 mm, the pose turned 60-70 degrees with the blue
// sphere in view but not where the turned pose puts it, the marker origin 30 mm too
// close), nothing else corrects it. This searches that rotation on the frame: a whole
// turn in 5 degree steps, then 1 degree steps around the best, among the rotations
// that put another sphere's centre in a view (where nothing can show the third sphere
// the rotation is left to the estimator's prior), scored by the fitness.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/rmga/marker_fitness.h"
#include "target/marker_model.h"

namespace vdock {

// T turned by angle_rad about the axis (unit vector) through pivot, both in T's output frame.
Eigen::Isometry3d turnedAboutAxis(const Eigen::Isometry3d& T, const Eigen::Vector3d& pivot,
                                  const Eigen::Vector3d& axis, double angle_rad);

// T turned about the axis through the centres of spheres a and b (which stay where T
// puts them) to the rotation of highest fitness, when that beats T's own fitness by at
// least min_gain; otherwise T. The fitness must have its frame set.
Eigen::Isometry3d bestRotationAboutSphereAxis(const MarkerFitness& fitness, const StereoRig& rig,
                                              const MarkerModel& model,
                                              const Eigen::Isometry3d& T_left_marker, int a, int b,
                                              double min_gain);

// Where sphere s's image lies at pose T_left_marker: its projected centre and its
// radius f r / sqrt(d^2 - r^2) in pixels; false when it is behind the camera (within 1.2
// radii of its plane) or its centre leaves the image.
bool sphereImageInView(const StereoRig& rig, const MarkerModel& model,
                       const Eigen::Isometry3d& T_left_marker, int s, bool right,
                       Eigen::Vector2d* uv, double* radius_px);

// The same rotation found from the other spheres' contrast on the frames
// (sphere_contrast.h) instead of the label maps' fitness. When a sphere is too faint for
// its pixels' hue (the fitness scores it 0-0.26, the seen test fails) the estimator
// otherwise takes the rotation from a prior, which by night at 35-40 FTU left the
// 2 mA blue LED, clearly in the frames, 35-80 degrees off (origin 20-37 mm off).
struct AxisContrastOptions {
  // Each view's evidence must reach this many noise sigmas (5: a one-sided false alarm
  // of 3e-7 per place, ~20 places per view along the circle) with the sphere's colour
  // (contrastColourMembership >= min_colour, the rim fit's test of the same difference).
  double min_significance = 5.0;
  double min_colour = 0.5;
};

struct AxisContrastResult {
  bool found = false;
  Eigen::Isometry3d T_left_marker = Eigen::Isometry3d::Identity();  // the fitted pose
  double fit_rms_px = 0.0;    // of the image centres the pose was then fitted to
  double significance = 0.0;  // at the fitted pose: the weaker view's, summed over spheres
  // A fit resting on another place of the sphere than the best fit's that also passed
  // (then found is false: two places show the sphere).
  double rival_significance = 0.0;
};

// Turns T about the axis through spheres a and b (they stay where T puts them) a whole
// turn in 5 degree steps and scores each turn by the contrast of the other spheres at
// the places it puts them: per sphere the weaker view's significance, counted only where
// both views show the sphere's colour and its ring clears every other sphere's image.
// Turns whose every other sphere passes min_significance in both views are candidates
// (the best, and up to two more that put the other spheres 4 radii from every earlier
// candidate's places: where the circle of places is seen edge-on it crosses the sphere's
// image twice). From each, every sphere's image is located on the frames (the most
// contrast within a radius of where the turn puts it) and the pose fitted to those
// centres in both views (the axis' direction in depth from a two-sphere rim fit can be
// 40 degrees off at 850 mm; the located centres fix it), kept when the other spheres
// still pass at the fitted pose. Found when one fit remains, or all fits rest on the same
// places (within a radius in every view); the fit of smallest residual is returned.
// Otherwise (two places show a sphere) not found, and rival_significance says so.
AxisContrastResult rotationAboutSphereAxisByContrast(const StereoRig& rig, const MarkerModel& model,
                                                     const Eigen::Isometry3d& T_left_marker, int a,
                                                     int b, const cv::Mat& left_bgr,
                                                     const cv::Mat& right_bgr,
                                                     const AxisContrastOptions& options = {});

// The pose fitted to every sphere's centre located on the frames near where T_start
// puts it (as above, without the turn); found when every sphere is located in both views
// at min_significance with its colour. The blob triangulation's pose is biased toward
// the camera by the glow by night (28 mm at 35 FTU, 798 mm); the located centres are not.
AxisContrastResult fitToLocatedSphereCentres(const StereoRig& rig, const MarkerModel& model,
                                             const Eigen::Isometry3d& T_start,
                                             const cv::Mat& left_bgr, const cv::Mat& right_bgr,
                                             const AxisContrastOptions& options = {});

}  // namespace vdock
