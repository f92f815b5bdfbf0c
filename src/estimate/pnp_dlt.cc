#include "estimate/pnp_dlt.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace vdock {

int pnpDlt(const std::vector<Eigen::Vector2d>& x_norm, const std::vector<Eigen::Vector3d>& p_obj,
           Eigen::Isometry3d* T_cam_obj) {
  const int n = static_cast<int>(p_obj.size());
  if (n < 6 || static_cast<int>(x_norm.size()) != n) return 0;

  // Hartley normalisation: centroids to the origin, mean distances sqrt(2) and sqrt(3).
  Eigen::Vector2d cx = Eigen::Vector2d::Zero();
  Eigen::Vector3d cX = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    cx += x_norm[i];
    cX += p_obj[i];
  }
  cx /= n;
  cX /= n;
  double sx = 0.0, sX = 0.0;
  for (int i = 0; i < n; ++i) {
    sx += (x_norm[i] - cx).norm();
    sX += (p_obj[i] - cX).norm();
  }
  if (sx <= 0.0 || sX <= 0.0) return 0;
  sx = std::sqrt(2.0) * n / sx;
  sX = std::sqrt(3.0) * n / sX;

  // The normal equations A^T A (12 x 12) accumulated row by row: after the
  // normalisation their conditioning is good enough, and this is ~10x faster than an
  // SVD of the 2n x 12 matrix.
  Eigen::Matrix<double, 12, 12> AtA = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 1, 12> row;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d x = sx * (x_norm[i] - cx);
    Eigen::Matrix<double, 1, 4> X;
    X << (sX * (p_obj[i] - cX)).transpose(), 1.0;
    row << X, Eigen::Matrix<double, 1, 4>::Zero(), -x.x() * X;
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(row.transpose());
    row << Eigen::Matrix<double, 1, 4>::Zero(), X, -x.y() * X;
    AtA.selfadjointView<Eigen::Lower>().rankUpdate(row.transpose());
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(
      AtA.selfadjointView<Eigen::Lower>());
  const auto& ev = eig.eigenvalues();  // ascending: sigma_i^2 of A
  // A second null direction means the pose is not determined (e.g. coplanar points).
  if (!(ev(1) > 1e-10 * ev(11))) return 0;
  const Eigen::Matrix<double, 12, 1> f = eig.eigenvectors().col(0);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn.row(0) = f.segment<4>(0).transpose();
  Pn.row(1) = f.segment<4>(4).transpose();
  Pn.row(2) = f.segment<4>(8).transpose();

  // Undo the normalisation: P = Tx^-1 Pn TX.
  Eigen::Matrix3d Tx_inv = Eigen::Matrix3d::Identity();
  Tx_inv.topLeftCorner<2, 2>() /= sx;
  Tx_inv.topRightCorner<2, 1>() = cx;
  Eigen::Matrix4d TX = Eigen::Matrix4d::Identity();
  TX.topLeftCorner<3, 3>() *= sX;
  TX.topRightCorner<3, 1>() = -sX * cX;
  Eigen::Matrix<double, 3, 4> P = Tx_inv * Pn * TX;

  Eigen::Matrix3d M = P.leftCols<3>();
  if (M.determinant() < 0.0) {
    P = -P;
    M = -M;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svdM(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sM = svdM.singularValues();
  const double scale = (sM(0) + sM(1) + sM(2)) / 3.0;
  if (!(scale > 0.0)) return 0;
  Eigen::Matrix3d R = svdM.matrixU() * svdM.matrixV().transpose();
  Eigen::Vector3d t = P.col(3) / scale;
  if ((R * cX + t).z() < 0.0) return 0;  // cannot happen with det(M) > 0 and points ahead
  T_cam_obj->setIdentity();
  T_cam_obj->linear() = R;
  T_cam_obj->translation() = t;
  return 1;
}

}  // namespace vdock
