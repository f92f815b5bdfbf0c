#include "estimate/hand_eye_tcp_touch.h"

#include <cmath>

#include <Eigen/SVD>

namespace vdock {

int handEyeTcpTouch(const std::vector<Eigen::Vector3d>& p_camera,
                    const std::vector<Eigen::Vector3d>& p_base, Eigen::Isometry3d* T_base_camera,
                    double* rms_mm) {
  const size_t n = p_camera.size();
  if (n < 3 || p_base.size() != n) return 0;
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mc += p_camera[i];
    mb += p_base[i];
  }
  mc /= static_cast<double>(n);
  mb /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) H += (p_camera[i] - mc) * (p_base[i] - mb).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  // Collinear points leave the rotation about their line free.
  if (!(s(1) > 1e-9 * s(0))) return 0;
  const Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = V * D * U.transpose();
  T_base_camera->setIdentity();
  T_base_camera->linear() = R;
  T_base_camera->translation() = mb - R * mc;
  if (rms_mm) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) sum += (p_base[i] - *T_base_camera * p_camera[i]).squaredNorm();
    *rms_mm = std::sqrt(sum / static_cast<double>(n));
  }
  return 1;
}

}  // namespace vdock
