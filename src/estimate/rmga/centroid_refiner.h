#pragma once
// Sub-pixel refinement of the GA's pose on the spheres' rims (vdock's default
// refinement, beyond the seeds).
//
// The GA's fitness is flat near its optimum (nearest-pixel samples score F = 1 over a
// plateau a fraction of a radius wide), and the required accuracy (1 degree over a
// 100 mm marker is 0.4 px of disparity at 600 mm) is far finer. Starting from the GA's
// pose:
//   1. for each sphere and view, 32 spokes from the predicted image centre; on each,
//      the rim: where the frame's colour (sRGB decoded to linear light, projected on
//      the difference between the sphere just inside its predicted rim and the
//      background just outside) falls fastest, the first such step outward (a face of
//      the box beyond the rim makes a second one). A symmetric blur (forward scatter)
//      leaves a step's steepest point in place, an additive veil or a slowly varying
//      glow do not move it, and a grey box behind the rim or the sphere's own shading
//      do not either, unlike a centroid or a threshold of the colour membership, which
//      the glow halo spreads over dark water but not over the bright box (at 15-20 FTU
//      by day that pushed the red and green spheres' centroids apart by 1-2 px and the
//      pose 3-8 mm too close). Spokes whose rim the marker box hides (the box's front
//      edge covers the lower rim of the seed marker's blue sphere, which moved its
//      centroid up by 1-2 px: the clear-water rotation error of ~1.2 degrees), near
//      another sphere, or without the sphere's colour inside are left out; a view needs
//      a quarter of its spokes and no gap of more than half the outline. "The sphere's
//      colour inside" is the label map's membership; when that leaves fewer than two
//      spheres measured in both views, the round is measured again taking also the
//      spokes whose inside-outside colour difference (from which an additive veil
//      cancels) has the sphere's hue: the daylit veil of turbid water greys a far
//      sphere's pixels out of its hue window long before its rim fades;
//   2. the pose minimising the rim points' distances from the predicted outlines (the
//      exact image conic of each sphere, first-order distance, in normalised
//      coordinates) less one offset per sphere (blur and glow dilate its image evenly;
//      eliminated in closed form), by Levenberg-Marquardt over the 6 pose parameters,
//      numeric Jacobian;
//   3. steps 1-2 again with the spokes re-centred on the new pose, until it stops moving.
// Without the frames (refine() on label maps alone) the rim is where the colour
// membership crosses half-way between inside and outside, which the glow biases.
// Requires at least two spheres measured in both views (with only two, the rotation
// about the axis through them is left as given); otherwise the pose is returned
// unchanged (iterations = 0).
// Before step 1 (pull_in, default on), the pose is pulled onto the spheres' colour
// blobs (sphere_centre_pull_in.h), which brings a sphere the GA misplaced by up to
// about a radius (turbid water) within the rim search's reach; when the rim fit then
// cannot run, the pulled-in pose is returned if it rests on five or more views.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "estimate/rmga/pose_refiner.h"
#include "estimate/rmga/sphere_centre_pull_in.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

class CentroidRefiner {
 public:
  CentroidRefiner(const StereoRig& rig, const MarkerModel& model, bool pull_in = true,
                  const PullInOptions& pull_in_options = {});

  // left_bgr / right_bgr: the frames the label maps were computed from (8-bit BGR,
  // sRGB); without them the rim is located on the colour membership instead.
  RefineResult refine(const LabelMap& left, const LabelMap& right, const Eigen::Isometry3d& T_init,
                      const cv::Mat* left_bgr = nullptr, const cv::Mat* right_bgr = nullptr) const;

  // Predicted silhouette centre of sphere `s` seen by the left (right = false) or
  // right camera; false when the sphere is behind the camera.
  bool predictCentre(const Eigen::Isometry3d& T_left_marker, int s, bool right, Eigen::Vector2d* uv,
                     double* radius_px) const;

 private:
  StereoRig rig_;
  MarkerModel model_;
  bool pull_in_ = true;
  PullInOptions pull_in_options_;
};

}  // namespace vdock
