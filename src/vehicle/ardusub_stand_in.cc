#include "vehicle/ardusub_stand_in.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace vdock {

using namespace mavlink;

namespace {

bool standInFliesMode(uint32_t mode) {
  return mode == kSubManual || mode == kSubStabilize || mode == kSubAcro || mode == kSubAltHold;
}

double standInWrapPi(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

std::string ArduSubStandInConfig::validate() const {
  if (!(pilot_input_timeout_s > 0)) return "pilot_input_timeout_s: expected > 0 s";
  if (!(heartbeat_period_s > 0 && attitude_period_s > 0 && pressure_period_s > 0 &&
        local_position_period_s > 0))
    return "heartbeat_period_s: every telemetry period must be > 0 s";
  if (!standInFliesMode(initial_mode)) return "initial_mode: expected 0, 1, 2 or 19";
  if (alt_hold_deadband < 0 || alt_hold_deadband > 500) return "alt_hold_deadband: expected 0..500";
  if (!(depth_hold_v_per_mm >= 0)) return "depth_hold_v_per_mm: expected >= 0";
  const std::string v = voltages.validate();
  return v.empty() ? "" : "voltages." + v;
}

ArduSubStandIn::ArduSubStandIn(const ArduSubStandInConfig& config)
    : config_(config), mode_(config.initial_mode) {
  throwIfInvalid(config_.validate(), "ArduSub stand-in", "");
}

template <class M>
std::vector<uint8_t> ArduSubStandIn::frame(const M& message) {
  return encodeMessage(message, sequence_++, config_.system_id, config_.component_id);
}

std::vector<std::vector<uint8_t>> ArduSubStandIn::receive(const Frame& f, double t_s,
                                                          const VehicleState& state) {
  std::vector<std::vector<uint8_t>> out;
  switch (f.message_id) {
    case ManualControl::kId: {
      const ManualControl m = ManualControl::decode(f.payload);
      if (f.system_id != config_.gcs_system_id || m.target != config_.system_id) {
        ++manual_ignored_;
        break;
      }
      ++manual_accepted_;
      last_manual_s_ = t_s;
      last_axes_ = {m.x, m.y, m.z, m.r};
      break;
    }
    case CommandLong::kId: {
      const CommandLong c = CommandLong::decode(f.payload);
      if (c.target_system != config_.system_id && c.target_system != 0) break;
      CommandAck ack;
      ack.command = c.command;
      if (c.command == kCmdComponentArmDisarm) {
        const bool arm = c.param[0] > 0.5f;
        if (arm && !armed_) last_manual_s_ = t_s;  // the failsafe timer starts at arming
        armed_ = arm;
        holding_ = false;
        ack.result = kResultAccepted;
      } else if (c.command == kCmdDoSetMode) {
        const uint32_t mode = static_cast<uint32_t>(std::lround(c.param[1]));
        if (standInFliesMode(mode)) {
          mode_ = mode;
          holding_ = false;
          ack.result = kResultAccepted;
        } else {
          ack.result = kResultFailed;
        }
      } else {
        ack.result = kResultUnsupported;
      }
      out.push_back(frame(ack));
      break;
    }
    case SetMode::kId: {
      const SetMode s = SetMode::decode(f.payload);
      if (s.target_system == config_.system_id && standInFliesMode(s.custom_mode)) {
        mode_ = s.custom_mode;
        holding_ = false;
      }
      break;
    }
    default:
      break;
  }
  (void)state;
  return out;
}

std::vector<std::vector<uint8_t>> ArduSubStandIn::telemetry(double t_s, const VehicleState& s) {
  std::vector<std::vector<uint8_t>> out;
  const uint32_t boot_ms = static_cast<uint32_t>(std::max(0.0, t_s) * 1000);
  const double depth_m = s.p_world_m.z();
  if (t_s >= next_heartbeat_s_) {
    Heartbeat hb;
    hb.type = kMavTypeSubmarine;
    hb.autopilot = kMavAutopilotArdupilotmega;
    hb.base_mode = kModeFlagCustomModeEnabled | (armed_ ? kModeFlagSafetyArmed : 0);
    hb.custom_mode = mode_;
    hb.system_status = armed_ ? kMavStateActive : kMavStateStandby;
    out.push_back(frame(hb));
    next_heartbeat_s_ = t_s + config_.heartbeat_period_s;
  }
  if (t_s >= next_attitude_s_) {
    Attitude a;
    a.time_boot_ms = boot_ms;
    a.yaw = static_cast<float>(standInWrapPi(s.yaw));
    a.yawspeed = static_cast<float>(s.yaw_rate_radps);
    out.push_back(frame(a));
    next_attitude_s_ = t_s + config_.attitude_period_s;
  }
  if (t_s >= next_pressure_s_) {
    ScaledPressure2 p;
    p.time_boot_ms = boot_ms;
    p.press_abs = static_cast<float>(config_.surface_pressure_hpa +
                                     config_.water_density_kg_m3 * 9.80665 * depth_m / 100.0);
    p.temperature = 1500;
    out.push_back(frame(p));
    VfrHud h;
    h.alt = static_cast<float>(-depth_m);
    double heading_deg = std::fmod(s.yaw * 180 / M_PI, 360.0);
    if (heading_deg < 0) heading_deg += 360;
    h.heading = static_cast<int16_t>(std::lround(heading_deg) % 360);
    h.groundspeed = static_cast<float>(s.velocity_mps.head<2>().norm());
    h.climb = static_cast<float>(-s.velocity_mps.z());
    out.push_back(frame(h));
    next_pressure_s_ = t_s + config_.pressure_period_s;
  }
  if (config_.send_local_position && t_s >= next_local_s_) {
    LocalPositionNed l;
    l.time_boot_ms = boot_ms;
    l.x = static_cast<float>(s.p_world_m.x());
    l.y = static_cast<float>(s.p_world_m.y());
    l.z = static_cast<float>(s.p_world_m.z());
    const Eigen::Vector3d v_world =
        Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()) * s.velocity_mps;
    l.vx = static_cast<float>(v_world.x());
    l.vy = static_cast<float>(v_world.y());
    l.vz = static_cast<float>(v_world.z());
    out.push_back(frame(l));
    next_local_s_ = t_s + config_.local_position_period_s;
  }
  return out;
}

bool ArduSubStandIn::pilotInputFailsafe(double t_s) const {
  return armed_ && t_s - last_manual_s_ > config_.pilot_input_timeout_s;
}

ThrusterVoltages ArduSubStandIn::thrusterVoltages(double t_s, const VehicleState& state) {
  const double neutral = config_.voltages.neutral_v;
  if (!armed_) return neutralVoltages(neutral);
  ManualControlAxes axes = pilotInputFailsafe(t_s) ? ManualControlAxes{} : last_axes_;
  ThrusterVoltages v = voltagesFromManualControl(axes, config_.voltages);
  const double depth_mm = 1000 * state.p_world_m.z();
  if (mode_ == kSubAltHold && std::abs(axes.z - 500) <= config_.alt_hold_deadband) {
    if (!holding_) {
      holding_ = true;
      hold_depth_mm_ = depth_mm;
    }
    v[kHeaveChannel] =
        std::clamp(neutral + config_.depth_hold_v_per_mm * (hold_depth_mm_ - depth_mm),
                   config_.voltages.min_v, config_.voltages.max_v);
  } else {
    holding_ = false;
  }
  return v;
}

}  // namespace vdock
