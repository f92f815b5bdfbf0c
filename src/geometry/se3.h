#pragma once
// Rigid transforms on Eigen. A pose T_a_b maps points of frame b into frame a:
// x_a = T_a_b * x_b. Millimetres and radians throughout.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdock {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The cross-product matrix: skew(v) * w = v x w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// T from a unit quaternion (w, x, y, z) and a translation.
Eigen::Isometry3d makePose(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);

// The exponential map of se(3) as used here: delta = (rho, phi), rotation by the
// rotation vector phi and translation rho applied on the left:
// exp(delta) * T = [R(phi) * R_T | R(phi) * t_T + rho]. Small-step perturbations
// for local refinement, where this decoupled form conditions better than the full
// SE(3) exponential.
Eigen::Isometry3d perturbLeft(const Eigen::Isometry3d& T, const Vector6d& delta);

// Angle (rad, in [0, pi]) of the rotation that takes a's orientation to b's.
double rotationAngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// Same for two rotations.
double rotationAngleBetween(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb);

// Z-Y-X (yaw, pitch, roll) Euler angles of R = Rz(yaw) * Ry(pitch) * Rx(roll), radians.
Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R);

// R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromYawPitchRoll(double yaw, double pitch, double roll);

// True when every coefficient of T is finite and its rotation is orthonormal to tol.
bool isValidPose(const Eigen::Isometry3d& T, double tol = 1e-6);

}  // namespace vdock
