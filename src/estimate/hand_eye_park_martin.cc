#include "estimate/hand_eye_park_martin.h"

#include <Eigen/Eigenvalues>

namespace vdock {

int handEyeParkMartin(const std::vector<HandEyeMotion>& motions, Eigen::Isometry3d* X) {
  if (motions.size() < 2) return 0;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const auto& m : motions) {
    const Eigen::AngleAxisd a(m.A.linear()), b(m.B.linear());
    M += (b.angle() * b.axis()) * (a.angle() * a.axis()).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M.transpose() * M);
  const Eigen::Vector3d ev = eig.eigenvalues();
  // Parallel rotation axes leave M^T M rank-deficient.
  if (!(ev(0) > 1e-10 * ev(2))) return 0;
  const Eigen::Matrix3d inv_sqrt = eig.eigenvectors() * ev.cwiseSqrt().cwiseInverse().asDiagonal() *
                                   eig.eigenvectors().transpose();
  const Eigen::Matrix3d R = inv_sqrt * M.transpose();
  X->setIdentity();
  X->linear() = R;
  X->translation() = handEyeTranslation(motions, R);
  return 1;
}

}  // namespace vdock
