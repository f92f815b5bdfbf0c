#pragma once
// Unobservable-rotation stage of the RM-GA: the rotation about the axis through two
// spheres, which two spheres alone leave open.
//
// Takes the refined pose and its rim views. (1) With exactly two spheres on both rims, the
// rotation about their axis is searched on the fitness (bestRotationAboutSphereAxis) and
// taken when it gains search_min_gain. (2) The spheres seen at the pose (seenSpheres) set
// `observable` (>= 2 seen) and `fully_seen`. (3) With the frames and the rotation open,
// the other spheres are looked for by their contrast in linear light
// (rotationAboutSphereAxisByContrast, sphere_axis_rotation.h); where found in both views
// the pose fitted to every located centre is taken. (4) Otherwise, with exactly two seen,
// the rotation is set by the prior (rotationByPrior). Poses in T_left_marker, mm.
// Evidence: docs/estimator.md, "Unobservable rotation".

#include <string>
#include <vector>

#include "estimate/rmga/rmga_stage.h"
#include "estimate/rmga/sphere_axis_rotation.h"

namespace vdock {

struct RotationOptions {
  bool resolve = true;                   // run this stage at all
  double seen_score = 0.15;              // a sphere's view is seen when it scores this (hue or
                                         // brightness), [0, 1]
  double search_min_gain = 0.1;          // F gain a rotation about the rims' axis must bring, >= 0
  bool contrast_search = true;           // look for the other spheres by contrast on the frames
                                         // (also fits the blob-consistency pose to located centres)
  AxisContrastOptions contrast;          // the contrast search's tests (sphere_axis_rotation.h)
  double contrast_min_move_radii = 1.0;  // with every sphere seen, the contrast's pose is
                                         // taken only if it moves a sphere farther than this
                                         // many of its radii, >= 0

  std::string validate() const;  // "" or "field must be ..." (field relative to rotation.)
};

// The indices of the spheres seen at pose T: a view fully inside its image, scoring at
// least seen_score, and not lying over another sphere's disk that matches its hue as well.
std::vector<int> seenSpheres(const StereoRig& rig, const MarkerModel& model,
                             const MarkerFitness& fitness, const Eigen::Isometry3d& T,
                             double seen_score);

// T turned about the axis through the centres of spheres a and b (1 degree steps) to the
// prior: nearest the rotation of `last_fully_seen` when given, else the marker's front
// face (-z of the marker frame) turned as directly toward the camera as the axis allows.
Eigen::Isometry3d rotationByPrior(const MarkerModel& model, const Eigen::Isometry3d& T, int a,
                                  int b, const Eigen::Isometry3d* last_fully_seen);

// The stage: updates pose->T, F, observable, fully_seen, located, located_rms_px and
// on_located_centres; carries every pose it takes. `last_fully_seen` as above.
void resolveUnobservableRotation(const StageFrame& frame, const RotationOptions& options,
                                 const Eigen::Isometry3d* last_fully_seen, PoseState* pose);

}  // namespace vdock
