#include "vehicle/rov_dynamics.h"

#include <cmath>

namespace vdock {

Eigen::Isometry3d VehicleState::T_world_vehicle() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p_world_m * 1000.0;
  return T;
}

VehicleState vehicleStateAt(const Eigen::Vector3d& p_world_mm, double yaw, double time_s) {
  VehicleState s;
  s.p_world_m = p_world_mm / 1000.0;
  s.yaw = yaw;
  s.time_s = time_s;
  return s;
}

Eigen::Matrix4d RovConfig::defaultAllocation() {
  Eigen::Matrix4d B = Eigen::Matrix4d::Zero();
  B(0, kSurgeChannel) = 1.0;  // surge force per N
  B(1, kSwayChannel) = 1.0;   // sway force per N
  B(2, kHeaveChannel) = 1.0;  // heave force per N
  B(3, kYawChannel) = 0.2;    // yaw moment (N m) per N, estimate
  return B;
}

RovDynamics::RovDynamics(const RovConfig& config, const VehicleState& initial)
    : config_(config), total_mass_(config.body.totalMass()), state_(initial), rng_(config.seed) {}

Eigen::Vector4d RovDynamics::generalizedForce(const ThrusterVoltages& voltages_v) const {
  Eigen::Vector4d thrust;
  for (int i = 0; i < 4; ++i) thrust[i] = config_.thruster.thrustN(voltages_v[i]);
  return config_.allocation * thrust;
}

// x = (x, y, z [m world], yaw, u, v, w [m/s body, over ground], r).
RovDynamics::Vector8d RovDynamics::derivative(const Vector8d& x, const Eigen::Vector4d& tau) const {
  const RovParameters& p = config_.body;
  const double yaw = x[3], u = x[4], v = x[5], w = x[6], r = x[7];
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d& vc = config_.current_world_mps;
  // Current in the body frame and its rate of change as the body turns under it.
  const double uc = c * vc.x() + s * vc.y();
  const double vcb = -s * vc.x() + c * vc.y();
  const double wc = vc.z();
  const double ur = u - uc, vr = v - vcb, wr = w - wc;
  const double m11 = total_mass_[0], m22 = total_mass_[1], m33 = total_mass_[2],
               m66 = total_mass_[3];
  const Eigen::Vector4d& dl = p.linear_damping;
  const Eigen::Vector4d& dq = p.quadratic_damping;

  const double dur = (tau[0] + m22 * vr * r - (dl[0] + dq[0] * std::abs(ur)) * ur) / m11;
  const double dvr = (tau[1] - m11 * ur * r - (dl[1] + dq[1] * std::abs(vr)) * vr) / m22;
  const double dwr = (tau[2] + p.netWeightN() - (dl[2] + dq[2] * std::abs(wr)) * wr) / m33;
  const double dr = (tau[3] - (m22 - m11) * ur * vr - (dl[3] + dq[3] * std::abs(r)) * r) / m66;

  Vector8d dx;
  dx[0] = c * u - s * v;
  dx[1] = s * u + c * v;
  dx[2] = w;
  dx[3] = r;
  // d/dt (R^T v_c) = (r * vcb, -r * uc, 0) for a current constant in the world.
  dx[4] = dur + r * vcb;
  dx[5] = dvr - r * uc;
  dx[6] = dwr;
  dx[7] = dr;
  return dx;
}

void RovDynamics::step(const ThrusterVoltages& voltages_v, double dt_s) {
  Eigen::Vector4d thrust;
  for (int i = 0; i < 4; ++i) {
    thrust[i] = config_.thruster.thrustN(voltages_v[i]);
    if (config_.thrust_noise_fraction > 0)
      thrust[i] *= 1.0 + config_.thrust_noise_fraction * normal_(rng_);
  }
  const Eigen::Vector4d tau = config_.allocation * thrust;

  Vector8d x;
  x << state_.p_world_m, state_.yaw, state_.velocity_mps, state_.yaw_rate_radps;
  const Vector8d k1 = derivative(x, tau);
  const Vector8d k2 = derivative(x + 0.5 * dt_s * k1, tau);
  const Vector8d k3 = derivative(x + 0.5 * dt_s * k2, tau);
  const Vector8d k4 = derivative(x + dt_s * k3, tau);
  x += dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

  state_.p_world_m = x.head<3>();
  state_.yaw = std::remainder(x[3], 2.0 * M_PI);
  state_.velocity_mps = x.segment<3>(4);
  state_.yaw_rate_radps = x[7];
  state_.time_s += dt_s;
  if (config_.limits.enabled) {
    const double c = std::cos(state_.yaw), s = std::sin(state_.yaw);
    const Eigen::Vector3d& b = state_.velocity_mps;
    Eigen::Vector3d v_world(c * b.x() - s * b.y(), s * b.x() + c * b.y(), b.z());
    bool contact = false;
    for (int i = 0; i < 3; ++i) {
      if (state_.p_world_m[i] < config_.limits.min_m[i]) {
        state_.p_world_m[i] = config_.limits.min_m[i];
        v_world[i] = std::max(0.0, v_world[i]);
        contact = true;
      } else if (state_.p_world_m[i] > config_.limits.max_m[i]) {
        state_.p_world_m[i] = config_.limits.max_m[i];
        v_world[i] = std::min(0.0, v_world[i]);
        contact = true;
      }
    }
    if (contact) {
      ++contact_steps_;
      state_.velocity_mps = Eigen::Vector3d(c * v_world.x() + s * v_world.y(),
                                            -s * v_world.x() + c * v_world.y(), v_world.z());
    }
  }
}

}  // namespace vdock
