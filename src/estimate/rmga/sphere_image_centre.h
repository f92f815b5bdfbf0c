#pragma once
// Where the centroid of a sphere's image lies.
//
// Under a pinhole projection the image of a sphere (centre c, radius r, camera frame)
// is the ellipse of the viewing cone's rays x with (x . c)^2 = |x|^2 (|c|^2 - r^2), the
// conic C = c c^T - (|c|^2 - r^2) I in normalised coordinates. The centroid of a
// uniformly filled ellipse is its centre, which for an off-axis sphere is NOT the
// projection of the sphere's centre, nor the mean of outline points taken at equal
// angles around the 3D tangent circle (that mean lies half-way between the two): for a
// 20 mm sphere at 600 mm depth, 250 mm off-axis, f = 700 px, the ellipse centre is
// 0.2 px further out than the projected centre and 0.1 px beyond the outline mean, and
// the direction is away from each camera's principal point, opposite in the two views
// of a stereo pair, so the error enters the disparity and the depth.
//
// The ellipse centre is mapped to pixels through the camera's distortion; a blob's
// centroid moves with the local distortion by a further O(radius^2 x its second
// derivative), under 0.01 px for the seed rig.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/stereo_rig.h"
#include "target/marker_model.h"

namespace vdock {

// Centre of the sphere's image ellipse in normalised coordinates (X/Z, Y/Z); false when
// the camera is inside the sphere or the image is not an ellipse (the sphere reaches
// behind the camera's image plane).
bool sphereImageEllipseCentre(const Eigen::Vector3d& center_cam, double radius,
                              Eigen::Vector2d* center_normalised);

// The same in pixels for a marker sphere at pose T_left_marker, seen by the rig's left
// (right = false) or right camera; *center_cam: the sphere's centre in that camera's
// frame. False when the sphere is within 1.2 radii of the camera plane or its image is
// not an ellipse.
bool sphereImageCentreInView(const StereoRig& rig, const MarkerSphere& sphere,
                             const Eigen::Isometry3d& T_left_marker, bool right,
                             Eigen::Vector2d* uv, Eigen::Vector3d* center_cam);

}  // namespace vdock
