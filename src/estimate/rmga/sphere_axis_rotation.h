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

}  // namespace vdock
