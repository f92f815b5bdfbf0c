#include "vehicle/mavlink_vehicle.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace vdock {

using namespace mavlink;

std::string MavlinkVehicleConfig::validate() const {
  if (target_system < 0 || target_system > 255) return "target_system: expected 0..255";
  if (!(heartbeat_period_s > 0 && heartbeat_period_s <= 5))
    return "heartbeat_period_s: expected (0, 5] s";
  if (!(manual_control_period_s > 0 && manual_control_period_s <= 0.1))
    return "manual_control_period_s: expected (0, 0.1] s (MANUAL_CONTROL at >= 10 Hz)";
  if (!(vehicle_timeout_s > 0)) return "vehicle_timeout_s: expected > 0 s";
  if (!(connect_timeout_s > 0)) return "connect_timeout_s: expected > 0 s";
  if (!(command_timeout_s > 0)) return "command_timeout_s: expected > 0 s";
  if (!(shutdown_neutral_s >= 0)) return "shutdown_neutral_s: expected >= 0 s";
  if (!(surface_pressure_hpa > 0)) return "surface_pressure_hpa: expected > 0 hPa";
  if (!(water_density_kg_m3 > 0)) return "water_density_kg_m3: expected > 0";
  if (!(navigation_max_age_s > 0)) return "navigation_max_age_s: expected > 0 s";
  const std::string v = voltages.validate();
  return v.empty() ? "" : "voltages." + v;
}

MavlinkVehicle::MavlinkVehicle(std::unique_ptr<ByteLink> link, const MavlinkVehicleConfig& config)
    : link_(std::move(link)), config_(config) {
  throwIfInvalid(config_.validate(), "MAVLink vehicle", "");
  start_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  thread_ = std::thread([this] { run(); });
}

MavlinkVehicle::~MavlinkVehicle() { shutdown(); }

double MavlinkVehicle::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
             .count() -
         start_s_;
}

template <class M>
void MavlinkVehicle::send(const M& message) {  // mutex_ held
  link_->send(encodeMessage(message, sequence_++, config_.system_id, config_.component_id));
  status_.send_failures = link_->sendFailures();
}

void MavlinkVehicle::sendCommandLong(uint16_t command, float p1, float p2) {  // mutex_ held
  CommandLong c;
  c.command = command;
  c.param[0] = p1;
  c.param[1] = p2;
  c.target_system = static_cast<uint8_t>(status_.vehicle_system);
  c.target_component = static_cast<uint8_t>(status_.vehicle_component);
  send(c);
}

void MavlinkVehicle::run() {
  FrameParser parser(knownCrcExtra);
  double next_heartbeat = 0, next_manual = 0;
  std::vector<uint8_t> bytes;
  while (!stop_) {
    if (link_->receive(&bytes, 5)) {
      parser.push(bytes.data(), bytes.size());
      Frame f;
      std::lock_guard<std::mutex> lock(mutex_);
      while (parser.next(&f)) handle(f, now());
      status_.bad_checksums = parser.counters().bad_checksum;
    }
    const double t = now();
    std::lock_guard<std::mutex> lock(mutex_);
    if (t >= next_heartbeat) {
      Heartbeat hb;
      hb.type = kMavTypeGcs;
      hb.autopilot = kMavAutopilotInvalid;
      hb.system_status = kMavStateActive;
      send(hb);
      ++status_.heartbeats_sent;
      next_heartbeat = t + config_.heartbeat_period_s;
    }
    if (streaming_ && t >= next_manual) {
      ManualControl mc;
      mc.target = static_cast<uint8_t>(status_.vehicle_system);
      mc.x = axes_.x;
      mc.y = axes_.y;
      mc.z = axes_.z;
      mc.r = axes_.r;
      send(mc);
      ++status_.manual_control_sent;
      status_.last_sent = axes_;
      // Keep the rate even if a cycle was late; never burst to catch up.
      next_manual = std::max(next_manual + config_.manual_control_period_s, t);
    }
  }
}

void MavlinkVehicle::handle(const Frame& f, double t) {  // mutex_ held
  ++status_.frames_received;
  if (f.system_id == config_.system_id) return;  // another GCS instance of ours, or an echo
  const bool from_vehicle = status_.connected && f.system_id == status_.vehicle_system;
  if (f.message_id == Heartbeat::kId) {
    const Heartbeat hb = Heartbeat::decode(f.payload);
    if (hb.type == kMavTypeGcs) return;
    if (!status_.connected) {
      if (config_.target_system != 0 && f.system_id != config_.target_system) return;
      status_.connected = true;
      status_.vehicle_system = f.system_id;
      status_.vehicle_component = f.component_id;
    } else if (f.system_id != status_.vehicle_system) {
      return;
    }
    status_.custom_mode = hb.custom_mode;
    status_.armed = (hb.base_mode & kModeFlagSafetyArmed) != 0;
    ++status_.heartbeats_received;
    last_heartbeat_s_ = t;
    changed_.notify_all();
    return;
  }
  if (!from_vehicle) return;
  switch (f.message_id) {
    case CommandAck::kId: {
      const CommandAck ack = CommandAck::decode(f.payload);
      last_ack_command_ = ack.command;
      last_ack_result_ = ack.result;
      changed_.notify_all();
      break;
    }
    case Attitude::kId:
      attitude_ = Attitude::decode(f.payload);
      attitude_s_ = t;
      break;
    case VfrHud::kId:
      vfr_alt_m_ = VfrHud::decode(f.payload).alt;
      vfr_s_ = t;
      break;
    case ScaledPressure2::kId:
      pressure_hpa_ = ScaledPressure2::decode(f.payload).press_abs;
      pressure_s_ = t;
      break;
    case ScaledPressure::kId:
      if (t - pressure_s_ > config_.navigation_max_age_s) {  // only without the external one
        pressure_hpa_ = ScaledPressure::decode(f.payload).press_abs;
        pressure_s_ = t;
      }
      break;
    case LocalPositionNed::kId:
      status_.local_position = LocalPositionNed::decode(f.payload);
      status_.has_local_position = true;
      local_s_ = t;
      break;
    default:
      break;
  }
}

template <class Request, class Done>
bool MavlinkVehicle::requestUntil(Request request, Done done, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  const double deadline = now() + timeout_s;
  while (now() < deadline) {
    request();
    const double until = std::min(deadline, now() + 1.0);
    while (now() < until) {
      if (done()) return true;
      changed_.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  return done();
}

void MavlinkVehicle::connect() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const double deadline = now() + config_.connect_timeout_s;
    while (!status_.connected && now() < deadline)
      changed_.wait_for(lock, std::chrono::milliseconds(50));
    if (!status_.connected)
      throw DeviceError(link_->describe() + ": no vehicle heartbeat within " +
                        std::to_string(config_.connect_timeout_s).substr(0, 4) + " s");
    streaming_ = true;  // neutral from now on: the pilot-input failsafe stays quiet
  }
  auto ackText = [this] {
    return last_ack_result_ < 0 ? std::string("no COMMAND_ACK")
                                : "MAV_RESULT " + std::to_string(last_ack_result_);
  };
  auto clearAck = [this] {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ack_result_ = -1;
  };
  // ArduSub acknowledges DO_SET_MODE and COMPONENT_ARM_DISARM after acting on them, so an
  // ACCEPTED acknowledgement confirms as the next heartbeat would; a refusal ends the wait.
  auto acked = [this](uint16_t command) {
    return last_ack_command_ == command && last_ack_result_ == kResultAccepted;
  };
  if (config_.set_mode) {
    clearAck();
    const bool ok = requestUntil(
        [&] {
          sendCommandLong(kCmdDoSetMode, kModeFlagCustomModeEnabled,
                          static_cast<float>(config_.mode));
        },
        [&] {
          return status_.custom_mode == config_.mode ||
                 (last_ack_command_ == kCmdDoSetMode && last_ack_result_ >= 0);
        },
        config_.command_timeout_s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (ok && acked(kCmdDoSetMode)) status_.custom_mode = config_.mode;
    if (!ok || status_.custom_mode != config_.mode)
      throw DeviceError(link_->describe() + ": the vehicle did not enter mode " +
                        std::to_string(config_.mode) + " (" + ackText() + ")");
  }
  if (config_.arm) {
    clearAck();
    const bool ok = requestUntil(
        [&] { sendCommandLong(kCmdComponentArmDisarm, 1, 0); },
        [&] {
          return status_.armed ||
                 (last_ack_command_ == kCmdComponentArmDisarm && last_ack_result_ >= 0);
        },
        config_.command_timeout_s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (ok && acked(kCmdComponentArmDisarm)) status_.armed = true;
    if (!ok || !status_.armed)
      throw DeviceError(link_->describe() + ": the vehicle did not arm (" + ackText() + ")");
    status_.armed_by_us = true;
  }
}

void MavlinkVehicle::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shut_down_) return;
    shut_down_ = true;
    axes_ = ManualControlAxes{};  // neutral
    if (streaming_) {
      ManualControl mc;
      mc.target = static_cast<uint8_t>(status_.vehicle_system);
      mc.z = 500;
      send(mc);  // at once, not at the next stream tick
      ++status_.manual_control_sent;
      status_.last_sent = axes_;
    }
  }
  if (streaming_ && config_.shutdown_neutral_s > 0)
    std::this_thread::sleep_for(std::chrono::duration<double>(config_.shutdown_neutral_s));
  bool armed_by_us;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    armed_by_us = status_.armed_by_us;
  }
  if (armed_by_us) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_ack_result_ = -1;
    }
    // Confirmed by the heartbeat or by an ACCEPTED acknowledgement (a vehicle that goes
    // quiet right after disarming leaves no heartbeat to show it).
    requestUntil([&] { sendCommandLong(kCmdComponentArmDisarm, 0, 0); },
                 [&] {
                   return !status_.armed || (last_ack_command_ == kCmdComponentArmDisarm &&
                                             last_ack_result_ == kResultAccepted);
                 },
                 config_.command_timeout_s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_ack_command_ == kCmdComponentArmDisarm && last_ack_result_ == kResultAccepted)
      status_.armed = false;
    if (!status_.armed) status_.armed_by_us = false;
  }
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void MavlinkVehicle::command(const ThrusterVoltages& voltages_v) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (shut_down_) return;
  axes_ = manualControlFromVoltages(voltages_v, config_.voltages);
}

NavigationReading MavlinkVehicle::navigation() {
  std::lock_guard<std::mutex> lock(mutex_);
  const double t = now();
  const double max_age = config_.navigation_max_age_s;
  NavigationReading n;
  if (t - attitude_s_ <= max_age) {
    n.has_heading = true;
    n.heading = attitude_.yaw;
    n.yaw_rate_radps = attitude_.yawspeed;
  }
  if (t - vfr_s_ <= max_age) {
    n.has_depth = true;
    n.depth_mm = -1000.0 * vfr_alt_m_;
  } else if (t - pressure_s_ <= max_age) {
    n.has_depth = true;
    n.depth_mm = 1000.0 * (pressure_hpa_ - config_.surface_pressure_hpa) * 100.0 /
                 (config_.water_density_kg_m3 * 9.80665);
  }
  return n;
}

bool MavlinkVehicle::alive() {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_.connected && now() - last_heartbeat_s_ <= config_.vehicle_timeout_s;
}

MavlinkVehicleStatus MavlinkVehicle::status() {
  std::lock_guard<std::mutex> lock(mutex_);
  MavlinkVehicleStatus s = status_;
  const double t = now();
  s.heartbeat_age_s = status_.connected ? t - last_heartbeat_s_ : 1e9;
  s.alive = status_.connected && s.heartbeat_age_s <= config_.vehicle_timeout_s;
  s.local_position_age_s = status_.has_local_position ? t - local_s_ : 1e9;
  s.send_failures = link_->sendFailures();
  return s;
}

std::string MavlinkVehicle::statusLine() {
  const MavlinkVehicleStatus s = status();
  char line[200];
  std::snprintf(
      line, sizeof line, "link %s (hb %.1f s ago) mode %u %s  MC x %d y %d z %d r %d  (%llu sent)",
      s.alive ? "up" : (s.connected ? "LOST" : "waiting"), s.connected ? s.heartbeat_age_s : 0.0,
      s.custom_mode, s.armed ? "armed" : "disarmed", s.last_sent.x, s.last_sent.y, s.last_sent.z,
      s.last_sent.r, static_cast<unsigned long long>(s.manual_control_sent));
  return line;
}

}  // namespace vdock
