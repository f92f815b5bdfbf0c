#pragma once
// Closed-form inverse kinematics of the Aubo-i10 (a UR-style arm: shoulder, elbow and
// first wrist axes parallel, three wrist axes mutually perpendicular), all solutions.
//
// Citation: the geometric solution of UR-family arms, K. P. Hawkins, "Analytic Inverse
// Kinematics for the Universal Robots UR-5/UR-10 Arms", Georgia Tech, 2013; adapted to
// the Aubo table of aubo_i10.h. Since Rz(t) Rx(pi) = Rx(pi) Rz(-t) and Rx(pi) commutes
// with Tx(a), the Aubo links 2 and 3 (alpha = pi) equal links with alpha = 0 and the
// joint angle th3 = -q3; the remaining chain is then solved as:
//   p5 = p_flange - d6 z_flange                          (origin of frame 5)
//   p5 . z1(th1) = d4,  z1 = (sin th1, -cos th1, 0)      -> two th1
//   z_flange . z1(th1) = cos th5                         -> two th5
//   R_flange^T z1 = (-s5 c6, s5 s6, c5)                  -> th6
//   planar two-link arm a2, a3 to the origin of frame 4  -> two (th2, th3)
// which gives up to 8 solutions; those outside the joint limits are dropped.
//
// Solves for q such that: forwardKinematics(arm.dh, q) = T_base_flange,
// q_min <= q <= q_max. At a wrist singularity (sin th5 = 0) th6 is set to 0.

#include <vector>

#include "vehicle/aubo_i10.h"

namespace vdock {

struct InverseKinematicsOptions {
  // Polish each closed-form solution with damped least squares (see
  // damped_least_squares_ik.h); costs about as much as the closed form.
  bool polish = true;
  // Solutions whose flange pose misses the target by more than this are dropped.
  double max_position_error_mm = 1e-6;
  double max_rotation_error = 1e-9;
};

// Appends the solutions to *solutions (cleared first); returns their number (0..8).
int solveAuboI10InverseKinematics(const ArmModel& arm, const Eigen::Isometry3d& T_base_flange,
                                  std::vector<JointVector>* solutions,
                                  const InverseKinematicsOptions& options = {});

// The solution nearest to q_reference in the joint-space max norm; returns false when
// there is none.
bool nearestInverseKinematics(const ArmModel& arm, const Eigen::Isometry3d& T_base_flange,
                              const JointVector& q_reference, JointVector* q);

}  // namespace vdock
