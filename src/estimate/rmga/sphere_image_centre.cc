#include "estimate/rmga/sphere_image_centre.h"

#include <cmath>

#include <Eigen/LU>

namespace vdock {

bool sphereImageEllipseCentre(const Eigen::Vector3d& c, double r, Eigen::Vector2d* centre) {
  const double k = c.squaredNorm() - r * r;
  if (k <= 0.0) return false;
  // C = c c^T - k I; its upper-left 2x2 block A and b = C(0:2, 2). For an ellipse A is
  // definite (negative here): z^2 > r^2, i.e. the whole sphere in front of the camera.
  Eigen::Matrix2d A;
  A << c.x() * c.x() - k, c.x() * c.y(), c.x() * c.y(), c.y() * c.y() - k;
  const Eigen::Vector2d b(c.x() * c.z(), c.y() * c.z());
  const double det = A.determinant();
  if (!(det > 0.0) || !(A(0, 0) < 0.0)) return false;
  *centre = -A.inverse() * b;
  return centre->allFinite();
}

bool sphereImageCentreInView(const StereoRig& rig, const MarkerSphere& sphere,
                             const Eigen::Isometry3d& T_left_marker, bool right,
                             Eigen::Vector2d* uv, Eigen::Vector3d* center_cam) {
  const Eigen::Vector3d c_left = T_left_marker * sphere.center_mm;
  const Eigen::Vector3d c = right ? Eigen::Vector3d(rig.T_right_left * c_left) : c_left;
  Eigen::Vector2d n;
  if (c.z() <= 1.2 * sphere.radius_mm || !sphereImageEllipseCentre(c, sphere.radius_mm, &n))
    return false;
  *uv = (right ? rig.right : rig.left).normalizedToPixel(n);
  *center_cam = c;
  return true;
}

}  // namespace vdock
