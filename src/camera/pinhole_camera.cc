#include "camera/pinhole_camera.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace vdock {

bool Distortion::isZero() const {
  return std::all_of(coeffs.begin(), coeffs.end(), [](double c) { return c == 0.0; });
}

PinholeCamera::PinholeCamera(int width, int height, const Eigen::Matrix3d& K, const Distortion& D)
    : width_(width), height_(height), K_(K), D_(D) {}

Eigen::Vector2d PinholeCamera::normalizedToPixel(const Eigen::Vector2d& xy) const {
  const auto& c = D_.coeffs;
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double num = 1.0 + r2 * (c[0] + r2 * (c[1] + r2 * c[4]));
  const double den = 1.0 + r2 * (c[5] + r2 * (c[6] + r2 * c[7]));
  const double radial = num / den;
  const double xd = x * radial + 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + c[2] * (r2 + 2.0 * y * y) + 2.0 * c[3] * x * y;
  return {K_(0, 0) * xd + K_(0, 1) * yd + K_(0, 2), K_(1, 1) * yd + K_(1, 2)};
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p) const {
  const double iz = 1.0 / p.z();
  return normalizedToPixel({p.x() * iz, p.y() * iz});
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p,
                                       Eigen::Matrix<double, 2, 3>* J) const {
  const auto& c = D_.coeffs;
  const double iz = 1.0 / p.z();
  const double x = p.x() * iz, y = p.y() * iz;
  const double r2 = x * x + y * y;
  const double num = 1.0 + r2 * (c[0] + r2 * (c[1] + r2 * c[4]));
  const double den = 1.0 + r2 * (c[5] + r2 * (c[6] + r2 * c[7]));
  const double dnum = c[0] + r2 * (2.0 * c[1] + 3.0 * r2 * c[4]);  // d num / d r2
  const double dden = c[5] + r2 * (2.0 * c[6] + 3.0 * r2 * c[7]);
  const double radial = num / den;
  const double drad = (dnum * den - num * dden) / (den * den);  // d radial / d r2
  const double xd = x * radial + 2.0 * c[2] * x * y + c[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + c[2] * (r2 + 2.0 * y * y) + 2.0 * c[3] * x * y;

  // d(xd, yd) / d(x, y)
  const double dxd_dx = radial + x * drad * 2.0 * x + 2.0 * c[2] * y + c[3] * 6.0 * x;
  const double dxd_dy = x * drad * 2.0 * y + 2.0 * c[2] * x + c[3] * 2.0 * y;
  const double dyd_dx = y * drad * 2.0 * x + c[2] * 2.0 * x + 2.0 * c[3] * y;
  const double dyd_dy = radial + y * drad * 2.0 * y + c[2] * 6.0 * y + 2.0 * c[3] * x;

  Eigen::Matrix2d duv_dd;
  duv_dd << K_(0, 0), K_(0, 1), 0.0, K_(1, 1);
  Eigen::Matrix2d dd_dxy;
  dd_dxy << dxd_dx, dxd_dy, dyd_dx, dyd_dy;
  Eigen::Matrix<double, 2, 3> dxy_dp;
  dxy_dp << iz, 0.0, -x * iz, 0.0, iz, -y * iz;
  *J = duv_dd * dd_dxy * dxy_dp;
  return {K_(0, 0) * xd + K_(0, 1) * yd + K_(0, 2), K_(1, 1) * yd + K_(1, 2)};
}

Eigen::Vector2d PinholeCamera::pixelToNormalized(const Eigen::Vector2d& uv) const {
  // Undo K, then invert the distortion by fixed-point iteration refined with Newton
  // steps; converges for any calibration whose distortion is invertible in view.
  const double yd = (uv.y() - K_(1, 2)) / K_(1, 1);
  const double xd = (uv.x() - K_(0, 2) - K_(0, 1) * yd) / K_(0, 0);
  if (D_.isZero()) return {xd, yd};
  Eigen::Vector2d xy(xd, yd);
  const Eigen::Vector2d target = uv;
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix<double, 2, 3> J;
    const Eigen::Vector2d f = project(Eigen::Vector3d(xy.x(), xy.y(), 1.0), &J);
    const Eigen::Vector2d r = f - target;
    if (r.squaredNorm() < 1e-20) break;
    const Eigen::Matrix2d Jxy = J.leftCols<2>();  // at z = 1, d/dx = d/dX
    xy -= Jxy.partialPivLu().solve(r);
  }
  return xy;
}

Eigen::Vector3d PinholeCamera::pixelToRay(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d xy = pixelToNormalized(uv);
  return {xy.x(), xy.y(), 1.0};
}

bool PinholeCamera::inImage(const Eigen::Vector2d& uv, double margin) const {
  return uv.x() >= -0.5 + margin && uv.y() >= -0.5 + margin && uv.x() <= width_ - 0.5 - margin &&
         uv.y() <= height_ - 0.5 - margin;
}

}  // namespace vdock
