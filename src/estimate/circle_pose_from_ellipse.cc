#include "estimate/circle_pose_from_ellipse.h"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace vdock {

Eigen::Isometry3d CirclePose::T_cam_circle() const {
  const Eigen::Vector3d z = normal_cam.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z.x() * z;
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitY() - z.y() * z;
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, z.cross(x), z;
  T.translation() = center_cam;
  return T;
}

Eigen::Matrix3d conicFromEllipse(const Eigen::Vector2d& center, double semi_major,
                                 double semi_minor, double angle) {
  // (R^T (u - c))^T diag(1/a^2, 1/b^2) (R^T (u - c)) = 1
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
  const Eigen::Matrix2d A =
      R *
      Eigen::Vector2d(1.0 / (semi_major * semi_major), 1.0 / (semi_minor * semi_minor))
          .asDiagonal() *
      R.transpose();
  Eigen::Matrix3d C;
  C.topLeftCorner<2, 2>() = A;
  C.topRightCorner<2, 1>() = -A * center;
  C.bottomLeftCorner<1, 2>() = (-A * center).transpose();
  C(2, 2) = center.dot(A * center) - 1.0;
  return C;
}

Eigen::Matrix3d normalizeConic(const Eigen::Matrix3d& C_pixel, const Eigen::Matrix3d& K) {
  return K.transpose() * C_pixel * K;
}

int circlePoseFromEllipse(const Eigen::Matrix3d& C_norm, double radius_mm,
                          std::array<CirclePose, 2>* poses) {
  Eigen::Matrix3d C = 0.5 * (C_norm + C_norm.transpose());
  C /= C.norm();
  // A real ellipse: definite upper-left block, and det(C) of the opposite sign.
  const Eigen::Matrix2d A = C.topLeftCorner<2, 2>();
  if (!(A.determinant() > 0.0) || !(A(0, 0) * C.determinant() < 0.0)) return 0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  Eigen::Vector3d l = eig.eigenvalues();  // ascending
  Eigen::Matrix3d V = eig.eigenvectors();
  // An ellipse has two eigenvalues of one sign and one of the other; make two positive.
  int positive = (l.array() > 0).count();
  if (positive == 1) {
    l = -l;
    V = V.rowwise().reverse().eval();
    l = l.reverse().eval();
    positive = 2;
  }
  if (positive != 2 || l(0) >= 0.0) return 0;
  // Now l(0) < 0 < l(1) <= l(2): l1 = l(2), l2 = l(1), l3 = l(0).
  const double l1 = l(2), l2 = l(1), l3 = l(0);
  Eigen::Matrix3d Vc;  // columns: axes of l1, l2, l3
  Vc << V.col(2), V.col(1), V.col(0);
  if (Vc.determinant() < 0) Vc.col(1) = -Vc.col(1);
  const double u = std::sqrt(std::max(l1 - l2, 0.0));
  const double v = std::sqrt(l2 - l3);
  const double m = l1 - l3;
  const double k_abs = radius_mm * l2 * std::sqrt(m / (-l1 * l3));
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d a(u, 0.0, sign * v);
    const Eigen::Vector3d b(u, 0.0, -sign * v);
    Eigen::Vector3d c_can = Eigen::Vector3d::Zero();
    for (double k : {k_abs, -k_abs}) {
      const Eigen::Vector3d sphere = -(k / (2.0 * l2)) * b;
      c_can = sphere + (k * (l1 + l3) / (2.0 * l2 * m)) * a;
      if ((Vc * c_can).z() > 0.0) break;
    }
    CirclePose& pose = (*poses)[s];
    pose.center_cam = Vc * c_can;
    pose.normal_cam = (Vc * a).normalized();
    if (pose.normal_cam.dot(pose.center_cam) < 0.0) pose.normal_cam = -pose.normal_cam;
  }
  return 2;
}

}  // namespace vdock
