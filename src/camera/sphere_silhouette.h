#pragma once
// The silhouette of a sphere seen from a camera centre: the circle where the viewing
// cone touches the sphere. For a sphere of radius r whose centre c is at distance
// d = |c| from the camera, the circle lies in the plane normal to c, centred at
// c (1 - r^2 / d^2), with radius r sqrt(d^2 - r^2) / d. Projecting its points through
// the camera model (distortion included) gives the exact image outline.

#include <Eigen/Core>

namespace vdock {

struct SphereSilhouette {
  Eigen::Vector3d center;  // camera frame
  double radius = 0.0;
  Eigen::Vector3d e1, e2;  // orthonormal basis of the circle's plane

  // Point at `fraction` of the radius (1 = on the outline) and angle `angle` (rad).
  Eigen::Vector3d point(double fraction, double angle) const;
};

// False when the camera centre is inside or too close to the sphere (d <= r * 1.05).
bool sphereSilhouette(const Eigen::Vector3d& center_cam, double radius,
                      SphereSilhouette* silhouette);

}  // namespace vdock
