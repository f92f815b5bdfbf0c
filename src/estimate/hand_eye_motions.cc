#include "estimate/hand_eye_motions.h"

#include <cmath>

#include <Eigen/Dense>

#include "geometry/se3.h"

namespace vdock {

int handEyeMotionPairs(const std::vector<Eigen::Isometry3d>& T_base_flange,
                       const std::vector<Eigen::Isometry3d>& T_camera_target,
                       std::vector<HandEyeMotion>* motions, const HandEyeMotionOptions& options) {
  motions->clear();
  const size_t n = std::min(T_base_flange.size(), T_camera_target.size());
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      HandEyeMotion m{T_base_flange[j].inverse() * T_base_flange[i],
                      T_camera_target[j] * T_camera_target[i].inverse()};
      const double angle_a = rotationAngleBetween(I, m.A);
      const double angle_b = rotationAngleBetween(I, m.B);
      if (angle_a < options.min_rotation || angle_b < options.min_rotation) continue;
      if (std::abs(angle_a - angle_b) > options.max_angle_mismatch) continue;
      motions->push_back(m);
    }
  }
  return static_cast<int>(motions->size());
}

Eigen::Vector3d handEyeTranslation(const std::vector<HandEyeMotion>& motions,
                                   const Eigen::Matrix3d& R_X) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (const auto& m : motions) {
    const Eigen::Matrix3d C = m.A.linear() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d d = R_X * m.B.translation() - m.A.translation();
    AtA += C.transpose() * C;
    Atb += C.transpose() * d;
  }
  return AtA.ldlt().solve(Atb);
}

void handEyeResidual(const std::vector<HandEyeMotion>& motions, const Eigen::Isometry3d& X,
                     double* rotation_rms, double* translation_rms_mm) {
  double r2 = 0.0, t2 = 0.0;
  for (const auto& m : motions) {
    const Eigen::Isometry3d E = (m.A * X).inverse() * (X * m.B);
    const double a = rotationAngleBetween(Eigen::Isometry3d::Identity(), E);
    r2 += a * a;
    t2 += E.translation().squaredNorm();
  }
  const double n = std::max<double>(1.0, static_cast<double>(motions.size()));
  *rotation_rms = std::sqrt(r2 / n);
  *translation_rms_mm = std::sqrt(t2 / n);
}

}  // namespace vdock
