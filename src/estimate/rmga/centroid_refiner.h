#pragma once
// Sub-pixel refinement of the GA's pose by windowed centroids (vdock's default
// refinement, beyond the seeds).
//
// The GA's fitness is flat near its optimum (nearest-pixel samples score F = 1 over a
// plateau a fraction of a radius wide), and the required accuracy (1 degree over a
// 100 mm marker is 0.4 px of disparity at 600 mm) is far finer. A sphere's image is a
// nearly symmetric blob, whose membership-weighted centroid averages a thousand pixels
// and is located to a small fraction of a pixel. So, starting from the GA's pose:
//   1. for each sphere and view, the centroid of the colour membership inside a disk of
//      1.3 projected radii around the predicted silhouette (skipped when the disk leaves
//      the image, overlaps another sphere's disk, or holds too little of the colour);
//   2. the pose minimising the distance between those centroids and the predicted
//      silhouette centres (mean of the exact silhouette outline projected through the
//      full camera model, which is where a blob's centroid lies for an off-axis sphere)
//      by Levenberg-Marquardt over the 6 pose parameters, numeric Jacobian;
//   3. steps 1-2 once more with windows re-centred on the new pose.
// Requires at least two spheres measured in both views and five views in all;
// otherwise the pose is returned unchanged.

#include <Eigen/Geometry>

#include "camera/stereo_rig.h"
#include "estimate/rmga/pose_refiner.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock {

class CentroidRefiner {
 public:
  CentroidRefiner(const StereoRig& rig, const MarkerModel& model);

  RefineResult refine(const LabelMap& left, const LabelMap& right,
                      const Eigen::Isometry3d& T_init) const;

  // Predicted silhouette centre of sphere `s` seen by the left (right = false) or
  // right camera; false when the sphere is behind the camera.
  bool predictCentre(const Eigen::Isometry3d& T_left_marker, int s, bool right, Eigen::Vector2d* uv,
                     double* radius_px) const;

 private:
  StereoRig rig_;
  MarkerModel model_;
};

}  // namespace vdock
