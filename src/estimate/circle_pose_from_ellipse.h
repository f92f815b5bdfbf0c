#pragma once
// Pose of a circle of known radius from its image, an ellipse: the two candidates.
//
// Citation: R. Safaee-Rad, I. Tchoukanov, K. C. Smith, B. Benhabib, "Three-dimensional
// location estimation of circular features for machine vision", IEEE Trans. Robot.
// Autom. 8(5), 1992; Y. C. Shiu, S. Ahmad, "3D location of circular and spherical
// features by monocular model-based vision", IEEE SMC 1989.
//
// The ellipse, as a conic C in normalised coordinates (x^T C x = 0, x = (X/Z, Y/Z, 1)),
// is the cone p^T C p = 0 with apex at the camera. With C = V diag(l1, l2, l3) V^T
// scaled so that l1 >= l2 > 0 > l3, C - l2 I = diag(l1 - l2, 0, l3 - l2) factors into
// two planes (u x - v z)(u x + v z), u = sqrt(l1 - l2), v = sqrt(l2 - l3); a plane
// parallel to either cuts the cone in a circle. So the supporting plane's normal is
//   n = V (u, 0, +-v)^T / sqrt(l1 - l3)
// and for a circle of radius r the plane a.p = k, a = (u, 0, +-v), has
//   k^2 = r^2 l2^2 (l1 - l3) / (-l1 l3),
// centre c = s + (k (l1 + l3) / (2 l2 (l1 - l3))) a with s = -(k / (2 l2)) b, b the
// other factor. Each sign gives one candidate; only extra information (slots, depth,
// a second circle) tells which is real. When l1 = l2 (the circle faces the camera)
// both coincide.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdock {

struct CirclePose {
  Eigen::Vector3d center_cam;  // mm, camera frame
  Eigen::Vector3d normal_cam;  // unit, pointing away from the camera (n . c > 0)

  // A frame on the circle: origin at the centre, z = normal, x the camera x axis
  // projected onto the circle's plane (the circle's own roll is not observable).
  Eigen::Isometry3d T_cam_circle() const;
};

// Conic of the ellipse with centre (cx, cy), semi-axes (a, b) and rotation angle
// (rad, of the a axis from the image x axis), as x^T C x = 0 with x = (u, v, 1).
Eigen::Matrix3d conicFromEllipse(const Eigen::Vector2d& center, double semi_major,
                                 double semi_minor, double angle);

// Maps a pixel conic to normalised coordinates: C_norm = K^T C_pixel K. Distortion
// must have been removed from the ellipse beforehand (fit it to undistorted points).
// With a distorted camera it is simpler to map the rim edge points through
// PinholeCamera::pixelToNormalized, fit the ellipse there and skip this step.
Eigen::Matrix3d normalizeConic(const Eigen::Matrix3d& C_pixel, const Eigen::Matrix3d& K);

// Returns the number of candidates (2, or 0 if the conic is not an ellipse seen from
// outside it) and writes them to *poses.
int circlePoseFromEllipse(const Eigen::Matrix3d& C_norm, double radius_mm,
                          std::array<CirclePose, 2>* poses);

}  // namespace vdock
