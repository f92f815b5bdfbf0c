#include "estimate/hand_eye_tsai.h"

#include <cmath>

#include <Eigen/Dense>

#include "geometry/se3.h"

namespace vdock {
namespace {

Eigen::Vector3d modifiedRodrigues(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return 2.0 * std::sin(aa.angle() / 2.0) * aa.axis();
}

}  // namespace

int handEyeTsai(const std::vector<HandEyeMotion>& motions, Eigen::Isometry3d* X) {
  if (motions.size() < 2) return 0;
  Eigen::Matrix3d StS = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Stb = Eigen::Vector3d::Zero();
  for (const auto& m : motions) {
    const Eigen::Vector3d pa = modifiedRodrigues(m.A.linear());
    const Eigen::Vector3d pb = modifiedRodrigues(m.B.linear());
    const Eigen::Matrix3d S = skew(pa + pb);
    StS += S.transpose() * S;
    Stb += S.transpose() * (pb - pa);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(StS);
  if (!(eig.eigenvalues()(0) > 1e-10 * eig.eigenvalues()(2))) return 0;
  const Eigen::Vector3d p_prime = StS.ldlt().solve(Stb);
  const Eigen::Vector3d p = 2.0 * p_prime / std::sqrt(1.0 + p_prime.squaredNorm());
  const double p2 = p.squaredNorm();
  const Eigen::Matrix3d R = (1.0 - p2 / 2.0) * Eigen::Matrix3d::Identity() +
                            0.5 * (p * p.transpose() + std::sqrt(4.0 - p2) * skew(p));
  X->setIdentity();
  X->linear() = R;
  X->translation() = handEyeTranslation(motions, R);
  return 1;
}

}  // namespace vdock
