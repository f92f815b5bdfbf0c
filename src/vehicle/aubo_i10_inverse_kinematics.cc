#include "vehicle/aubo_i10_inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vehicle/damped_least_squares_ik.h"

namespace vdock {
namespace {

double wrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

int solveAuboI10InverseKinematics(const ArmModel& arm, const Eigen::Isometry3d& T_base_flange,
                                  std::vector<JointVector>* solutions,
                                  const InverseKinematicsOptions& options) {
  solutions->clear();
  const DhTable& dh = arm.dh;
  const double d1 = dh[0].d_mm, a2 = dh[1].a_mm, a3 = dh[2].a_mm;
  const double d4 = dh[3].d_mm, d5 = dh[4].d_mm, d6 = dh[5].d_mm;
  // The equivalent chain with alpha2 = alpha3 = 0 (see header).
  const DhLink L1{d1, 0.0, std::numbers::pi / 2, 0.0};
  const DhLink L4{d4, 0.0, -std::numbers::pi / 2, 0.0};
  const DhLink L5{d5, 0.0, std::numbers::pi / 2, 0.0};
  const DhLink L6{d6, 0.0, 0.0, 0.0};

  const Eigen::Matrix3d R = T_base_flange.linear();
  const Eigen::Vector3d z6 = R.col(2);
  const Eigen::Vector3d p5 = T_base_flange.translation() - d6 * z6;
  const double r = std::hypot(p5.x(), p5.y());
  if (r < std::abs(d4) || r < 1e-12) return 0;
  const double phi = std::atan2(p5.y(), p5.x());
  const double psi = std::asin(std::clamp(d4 / r, -1.0, 1.0));

  for (double th1 : {phi + psi, phi + std::numbers::pi - psi}) {
    const Eigen::Vector3d z1(std::sin(th1), -std::cos(th1), 0.0);
    const double c5 = std::clamp(z6.dot(z1), -1.0, 1.0);
    const Eigen::Vector3d w = R.transpose() * z1;
    for (double sign5 : {1.0, -1.0}) {
      const double th5 = sign5 * std::acos(c5);
      const double s5 = std::sin(th5);
      const double th6 = std::abs(s5) < 1e-12 ? 0.0 : std::atan2(w.y() / s5, -w.x() / s5);
      const Eigen::Isometry3d T14 = dhLinkTransform(L1, th1).inverse() * T_base_flange *
                                    (dhLinkTransform(L5, th5) * dhLinkTransform(L6, th6)).inverse();
      const double px = T14.translation().x(), py = T14.translation().y();
      const double c3 = (px * px + py * py - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
      if (std::abs(c3) > 1.0 + 1e-12) continue;
      const Eigen::Matrix3d M = T14.linear() * dhLinkTransform(L4, 0.0).linear().transpose();
      const double sum234 = std::atan2(M(1, 0), M(0, 0));
      for (double sign3 : {1.0, -1.0}) {
        const double th3 = sign3 * std::acos(std::clamp(c3, -1.0, 1.0));
        const double th2 =
            std::atan2(py, px) - std::atan2(a3 * std::sin(th3), a2 + a3 * std::cos(th3));
        const double th4 = sum234 - th2 - th3;
        JointVector q;
        q << th1 - dh[0].theta_offset, th2 - dh[1].theta_offset, -th3 - dh[2].theta_offset,
            th4 - dh[3].theta_offset, th5 - dh[4].theta_offset, th6 - dh[5].theta_offset;
        if (options.polish) refineInverseKinematics(dh, T_base_flange, &q);
        for (int i = 0; i < 6; ++i) q[i] = wrapAngle(q[i]);
        const auto e = flangePoseError(dh, T_base_flange, q);
        if (e.head<3>().norm() > options.max_position_error_mm ||
            e.tail<3>().norm() > options.max_rotation_error)
          continue;
        if (!arm.withinLimits(q)) continue;
        const bool duplicate =
            std::any_of(solutions->begin(), solutions->end(),
                        [&](const JointVector& s) { return (s - q).cwiseAbs().maxCoeff() < 1e-9; });
        if (!duplicate) solutions->push_back(q);
      }
    }
  }
  return static_cast<int>(solutions->size());
}

bool nearestInverseKinematics(const ArmModel& arm, const Eigen::Isometry3d& T_base_flange,
                              const JointVector& q_reference, JointVector* q) {
  std::vector<JointVector> solutions;
  if (solveAuboI10InverseKinematics(arm, T_base_flange, &solutions) == 0) return false;
  double best = 1e300;
  for (const auto& s : solutions) {
    const double d = (s - q_reference).cwiseAbs().maxCoeff();
    if (d < best) {
      best = d;
      *q = s;
    }
  }
  return true;
}

}  // namespace vdock
