#include "camera/sphere_silhouette.h"

#include <cmath>

#include <Eigen/Geometry>

namespace vdock {

Eigen::Vector3d SphereSilhouette::point(double fraction, double angle) const {
  return center + fraction * radius * (std::cos(angle) * e1 + std::sin(angle) * e2);
}

bool sphereSilhouette(const Eigen::Vector3d& c, double r, SphereSilhouette* s) {
  const double d2 = c.squaredNorm();
  if (d2 <= 1.1025 * r * r) return false;
  s->center = c * (1.0 - r * r / d2);
  s->radius = r * std::sqrt(d2 - r * r) / std::sqrt(d2);
  const Eigen::Vector3d dir = c.normalized();
  const Eigen::Vector3d helper =
      std::abs(dir.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  s->e1 = dir.cross(helper).normalized();
  s->e2 = dir.cross(s->e1);
  return true;
}

}  // namespace vdock
