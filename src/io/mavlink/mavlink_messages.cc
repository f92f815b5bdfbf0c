#include "io/mavlink/mavlink_messages.h"

#include <bit>
#include <cstring>
#include <utility>

namespace vdock::mavlink {
namespace {

// Little-endian payload writing and reading (MAVLink is little-endian on the wire).
class PayloadWriter {
 public:
  template <class T>
  PayloadWriter& put(T v) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
    return *this;
  }
  std::vector<uint8_t> bytes;
};

class PayloadReader {
 public:
  explicit PayloadReader(const std::vector<uint8_t>& payload) : payload_(payload) {}
  template <class T>
  T get() {
    uint8_t raw[sizeof(T)] = {};
    for (size_t i = 0; i < sizeof(T); ++i, ++pos_)
      raw[i] = pos_ < payload_.size() ? payload_[pos_] : 0;  // truncated: zero
    if constexpr (std::endian::native == std::endian::big)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }

 private:
  const std::vector<uint8_t>& payload_;
  size_t pos_ = 0;
};

}  // namespace

// ---- HEARTBEAT (minimal.xml) ----
std::vector<FieldDefinition> Heartbeat::definition() {
  return {{"uint8_t", "type"},          {"uint8_t", "autopilot"},
          {"uint8_t", "base_mode"},     {"uint32_t", "custom_mode"},
          {"uint8_t", "system_status"}, {"uint8_t", "mavlink_version"}};
}
std::vector<uint8_t> Heartbeat::encode() const {
  PayloadWriter w;
  w.put(custom_mode)
      .put(type)
      .put(autopilot)
      .put(base_mode)
      .put(system_status)
      .put(mavlink_version);
  return w.bytes;
}
Heartbeat Heartbeat::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  Heartbeat m;
  m.custom_mode = r.get<uint32_t>();
  m.type = r.get<uint8_t>();
  m.autopilot = r.get<uint8_t>();
  m.base_mode = r.get<uint8_t>();
  m.system_status = r.get<uint8_t>();
  m.mavlink_version = r.get<uint8_t>();
  return m;
}

// ---- SET_MODE ----
std::vector<FieldDefinition> SetMode::definition() {
  return {{"uint8_t", "target_system"}, {"uint8_t", "base_mode"}, {"uint32_t", "custom_mode"}};
}
std::vector<uint8_t> SetMode::encode() const {
  PayloadWriter w;
  w.put(custom_mode).put(target_system).put(base_mode);
  return w.bytes;
}
SetMode SetMode::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  SetMode m;
  m.custom_mode = r.get<uint32_t>();
  m.target_system = r.get<uint8_t>();
  m.base_mode = r.get<uint8_t>();
  return m;
}

// ---- SCALED_PRESSURE, SCALED_PRESSURE2 ----
std::vector<FieldDefinition> ScaledPressure::definition() {
  return {{"uint32_t", "time_boot_ms"},
          {"float", "press_abs"},
          {"float", "press_diff"},
          {"int16_t", "temperature"},
          {"int16_t", "temperature_press_diff", 0, true}};
}
std::vector<uint8_t> ScaledPressure::encode() const {
  PayloadWriter w;
  w.put(time_boot_ms).put(press_abs).put(press_diff).put(temperature).put(int16_t{0});
  return w.bytes;
}
ScaledPressure ScaledPressure::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  ScaledPressure m;
  m.time_boot_ms = r.get<uint32_t>();
  m.press_abs = r.get<float>();
  m.press_diff = r.get<float>();
  m.temperature = r.get<int16_t>();
  return m;
}
ScaledPressure2 ScaledPressure2::decode(const std::vector<uint8_t>& payload) {
  ScaledPressure2 m;
  static_cast<ScaledPressure&>(m) = ScaledPressure::decode(payload);
  return m;
}

// ---- ATTITUDE ----
std::vector<FieldDefinition> Attitude::definition() {
  return {
      {"uint32_t", "time_boot_ms"}, {"float", "roll"},       {"float", "pitch"},   {"float", "yaw"},
      {"float", "rollspeed"},       {"float", "pitchspeed"}, {"float", "yawspeed"}};
}
std::vector<uint8_t> Attitude::encode() const {
  PayloadWriter w;
  w.put(time_boot_ms).put(roll).put(pitch).put(yaw).put(rollspeed).put(pitchspeed).put(yawspeed);
  return w.bytes;
}
Attitude Attitude::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  Attitude m;
  m.time_boot_ms = r.get<uint32_t>();
  m.roll = r.get<float>();
  m.pitch = r.get<float>();
  m.yaw = r.get<float>();
  m.rollspeed = r.get<float>();
  m.pitchspeed = r.get<float>();
  m.yawspeed = r.get<float>();
  return m;
}

// ---- LOCAL_POSITION_NED ----
std::vector<FieldDefinition> LocalPositionNed::definition() {
  return {{"uint32_t", "time_boot_ms"},
          {"float", "x"},
          {"float", "y"},
          {"float", "z"},
          {"float", "vx"},
          {"float", "vy"},
          {"float", "vz"}};
}
std::vector<uint8_t> LocalPositionNed::encode() const {
  PayloadWriter w;
  w.put(time_boot_ms).put(x).put(y).put(z).put(vx).put(vy).put(vz);
  return w.bytes;
}
LocalPositionNed LocalPositionNed::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  LocalPositionNed m;
  m.time_boot_ms = r.get<uint32_t>();
  m.x = r.get<float>();
  m.y = r.get<float>();
  m.z = r.get<float>();
  m.vx = r.get<float>();
  m.vy = r.get<float>();
  m.vz = r.get<float>();
  return m;
}

// ---- MANUAL_CONTROL ----
std::vector<FieldDefinition> ManualControl::definition() {
  return {{"uint8_t", "target"},
          {"int16_t", "x"},
          {"int16_t", "y"},
          {"int16_t", "z"},
          {"int16_t", "r"},
          {"uint16_t", "buttons"},
          {"uint16_t", "buttons2", 0, true},
          {"uint8_t", "enabled_extensions", 0, true},
          {"int16_t", "s", 0, true},
          {"int16_t", "t", 0, true},
          {"int16_t", "aux1", 0, true},
          {"int16_t", "aux2", 0, true},
          {"int16_t", "aux3", 0, true},
          {"int16_t", "aux4", 0, true},
          {"int16_t", "aux5", 0, true},
          {"int16_t", "aux6", 0, true}};
}
std::vector<uint8_t> ManualControl::encode() const {
  PayloadWriter w;
  w.put(x).put(y).put(z).put(r).put(buttons).put(target);
  // Extensions (buttons2, enabled_extensions, s, t, aux1..aux6): unused, zero.
  w.put(uint16_t{0}).put(uint8_t{0});
  for (int i = 0; i < 8; ++i) w.put(int16_t{0});
  return w.bytes;
}
ManualControl ManualControl::decode(const std::vector<uint8_t>& payload) {
  PayloadReader rd(payload);
  ManualControl m;
  m.x = rd.get<int16_t>();
  m.y = rd.get<int16_t>();
  m.z = rd.get<int16_t>();
  m.r = rd.get<int16_t>();
  m.buttons = rd.get<uint16_t>();
  m.target = rd.get<uint8_t>();
  return m;
}

// ---- VFR_HUD ----
std::vector<FieldDefinition> VfrHud::definition() {
  return {{"float", "airspeed"},    {"float", "groundspeed"}, {"int16_t", "heading"},
          {"uint16_t", "throttle"}, {"float", "alt"},         {"float", "climb"}};
}
std::vector<uint8_t> VfrHud::encode() const {
  PayloadWriter w;
  w.put(airspeed).put(groundspeed).put(alt).put(climb).put(heading).put(throttle);
  return w.bytes;
}
VfrHud VfrHud::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  VfrHud m;
  m.airspeed = r.get<float>();
  m.groundspeed = r.get<float>();
  m.alt = r.get<float>();
  m.climb = r.get<float>();
  m.heading = r.get<int16_t>();
  m.throttle = r.get<uint16_t>();
  return m;
}

// ---- COMMAND_LONG ----
std::vector<FieldDefinition> CommandLong::definition() {
  return {{"uint8_t", "target_system"}, {"uint8_t", "target_component"},
          {"uint16_t", "command"},      {"uint8_t", "confirmation"},
          {"float", "param1"},          {"float", "param2"},
          {"float", "param3"},          {"float", "param4"},
          {"float", "param5"},          {"float", "param6"},
          {"float", "param7"}};
}
std::vector<uint8_t> CommandLong::encode() const {
  PayloadWriter w;
  for (float p : param) w.put(p);
  w.put(command).put(target_system).put(target_component).put(confirmation);
  return w.bytes;
}
CommandLong CommandLong::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  CommandLong m;
  for (float& p : m.param) p = r.get<float>();
  m.command = r.get<uint16_t>();
  m.target_system = r.get<uint8_t>();
  m.target_component = r.get<uint8_t>();
  m.confirmation = r.get<uint8_t>();
  return m;
}

// ---- COMMAND_ACK ----
std::vector<FieldDefinition> CommandAck::definition() {
  return {{"uint16_t", "command"},
          {"uint8_t", "result"},
          {"uint8_t", "progress", 0, true},
          {"int32_t", "result_param2", 0, true},
          {"uint8_t", "target_system", 0, true},
          {"uint8_t", "target_component", 0, true}};
}
std::vector<uint8_t> CommandAck::encode() const {
  PayloadWriter w;
  w.put(command).put(result).put(uint8_t{0}).put(int32_t{0}).put(uint8_t{0}).put(uint8_t{0});
  return w.bytes;
}
CommandAck CommandAck::decode(const std::vector<uint8_t>& payload) {
  PayloadReader r(payload);
  CommandAck m;
  m.command = r.get<uint16_t>();
  m.result = r.get<uint8_t>();
  return m;
}

bool knownCrcExtra(uint32_t id, uint8_t* crc_extra) {
  switch (id) {
    case Heartbeat::kId:
      *crc_extra = Heartbeat::kCrcExtra;
      return true;
    case SetMode::kId:
      *crc_extra = SetMode::kCrcExtra;
      return true;
    case ScaledPressure::kId:
      *crc_extra = ScaledPressure::kCrcExtra;
      return true;
    case ScaledPressure2::kId:
      *crc_extra = ScaledPressure2::kCrcExtra;
      return true;
    case Attitude::kId:
      *crc_extra = Attitude::kCrcExtra;
      return true;
    case LocalPositionNed::kId:
      *crc_extra = LocalPositionNed::kCrcExtra;
      return true;
    case ManualControl::kId:
      *crc_extra = ManualControl::kCrcExtra;
      return true;
    case VfrHud::kId:
      *crc_extra = VfrHud::kCrcExtra;
      return true;
    case CommandLong::kId:
      *crc_extra = CommandLong::kCrcExtra;
      return true;
    case CommandAck::kId:
      *crc_extra = CommandAck::kCrcExtra;
      return true;
    default:
      return false;
  }
}

const char* messageName(uint32_t id) {
  switch (id) {
    case Heartbeat::kId:
      return Heartbeat::name();
    case SetMode::kId:
      return SetMode::name();
    case ScaledPressure::kId:
      return ScaledPressure::name();
    case ScaledPressure2::kId:
      return ScaledPressure2::name();
    case Attitude::kId:
      return Attitude::name();
    case LocalPositionNed::kId:
      return LocalPositionNed::name();
    case ManualControl::kId:
      return ManualControl::name();
    case VfrHud::kId:
      return VfrHud::name();
    case CommandLong::kId:
      return CommandLong::name();
    case CommandAck::kId:
      return CommandAck::name();
    default:
      return "";
  }
}

}  // namespace vdock::mavlink
