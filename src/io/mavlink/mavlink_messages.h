#pragma once
// The MAVLink messages vdock speaks (common.xml / minimal.xml of mavlink/mavlink,
// message_definitions/v1.0), each a plain struct with its id, its CRC_EXTRA and its
// payload in wire order (mavlink_frame.h: largest type first, extensions last).
//
// kCrcExtra is the value the generated tables list (mavlink-mappings 1.0.21 of ArduPilot's
// node-mavlink: HEARTBEAT 50, SET_MODE 89, SCALED_PRESSURE 115, ATTITUDE 39,
// LOCAL_POSITION_NED 185, MANUAL_CONTROL 243, VFR_HUD 20, COMMAND_LONG 152, COMMAND_ACK 143,
// SCALED_PRESSURE2 195); mavlink_messages_test.cc recomputes each from definition() with
// crcExtraFromDefinition, so a wrong field list fails there.
//
// encode() gives the full payload (encodeFrame truncates it); decode() accepts a truncated
// payload (missing bytes are zero) and ignores bytes beyond the fields listed here.
// Extension fields vdock does not use are not listed in the structs (they go out as zero,
// so truncation drops them) but are in definition() for the wire order.
// Units are MAVLink's: angles rad, rates rad/s, pressure hPa, temperature cdegC,
// positions m (NED), altitude m.

#include <cstdint>
#include <string>
#include <vector>

#include "io/mavlink/mavlink_frame.h"

namespace vdock::mavlink {

// Enumerations used (common.xml / minimal.xml / ardupilotmega.xml).
enum MavType : uint8_t { kMavTypeGcs = 6, kMavTypeSubmarine = 12 };
enum MavAutopilot : uint8_t { kMavAutopilotArdupilotmega = 3, kMavAutopilotInvalid = 8 };
enum MavModeFlag : uint8_t { kModeFlagCustomModeEnabled = 1, kModeFlagSafetyArmed = 128 };
enum MavState : uint8_t { kMavStateStandby = 3, kMavStateActive = 4 };
enum MavCmd : uint16_t { kCmdDoSetMode = 176, kCmdComponentArmDisarm = 400 };
enum MavResult : uint8_t {
  kResultAccepted = 0,
  kResultTemporarilyRejected = 1,
  kResultDenied = 2,
  kResultUnsupported = 3,
  kResultFailed = 4
};
// ArduSub's flight modes (ardupilot ArduSub/mode.h, enum class Mode::Number): the
// custom_mode of its HEARTBEAT and of SET_MODE / DO_SET_MODE.
enum ArduSubMode : uint32_t { kSubStabilize = 0, kSubAcro = 1, kSubAltHold = 2, kSubManual = 19 };

struct Heartbeat {
  static constexpr uint32_t kId = 0;
  static constexpr uint8_t kCrcExtra = 50;
  static const char* name() { return "HEARTBEAT"; }
  static std::vector<FieldDefinition> definition();
  uint32_t custom_mode = 0;
  uint8_t type = 0;
  uint8_t autopilot = 0;
  uint8_t base_mode = 0;
  uint8_t system_status = 0;
  uint8_t mavlink_version = 3;
  std::vector<uint8_t> encode() const;
  static Heartbeat decode(const std::vector<uint8_t>& payload);
};

struct SetMode {
  static constexpr uint32_t kId = 11;
  static constexpr uint8_t kCrcExtra = 89;
  static const char* name() { return "SET_MODE"; }
  static std::vector<FieldDefinition> definition();
  uint32_t custom_mode = 0;
  uint8_t target_system = 0;
  uint8_t base_mode = 0;
  std::vector<uint8_t> encode() const;
  static SetMode decode(const std::vector<uint8_t>& payload);
};

// SCALED_PRESSURE (29) and SCALED_PRESSURE2 (137) share their fields; ArduSub reports its
// external depth sensor (a Bar30) as the second barometer.
struct ScaledPressure {
  static constexpr uint32_t kId = 29;
  static constexpr uint8_t kCrcExtra = 115;
  static const char* name() { return "SCALED_PRESSURE"; }
  static std::vector<FieldDefinition> definition();
  uint32_t time_boot_ms = 0;
  float press_abs = 0;      // hPa
  float press_diff = 0;     // hPa
  int16_t temperature = 0;  // cdegC
  std::vector<uint8_t> encode() const;
  static ScaledPressure decode(const std::vector<uint8_t>& payload);
};
struct ScaledPressure2 : ScaledPressure {
  static constexpr uint32_t kId = 137;
  static constexpr uint8_t kCrcExtra = 195;
  static const char* name() { return "SCALED_PRESSURE2"; }
  static ScaledPressure2 decode(const std::vector<uint8_t>& payload);
};

struct Attitude {
  static constexpr uint32_t kId = 30;
  static constexpr uint8_t kCrcExtra = 39;
  static const char* name() { return "ATTITUDE"; }
  static std::vector<FieldDefinition> definition();
  uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0;                 // rad
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // rad/s
  std::vector<uint8_t> encode() const;
  static Attitude decode(const std::vector<uint8_t>& payload);
};

struct LocalPositionNed {
  static constexpr uint32_t kId = 32;
  static constexpr uint8_t kCrcExtra = 185;
  static const char* name() { return "LOCAL_POSITION_NED"; }
  static std::vector<FieldDefinition> definition();
  uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0;     // m
  float vx = 0, vy = 0, vz = 0;  // m/s
  std::vector<uint8_t> encode() const;
  static LocalPositionNed decode(const std::vector<uint8_t>& payload);
};

// x, y, r in -1000..1000, z in -1000..1000 by the spec (ArduSub: 0..1000, 500 neutral).
struct ManualControl {
  static constexpr uint32_t kId = 69;
  static constexpr uint8_t kCrcExtra = 243;
  static const char* name() { return "MANUAL_CONTROL"; }
  static std::vector<FieldDefinition> definition();
  int16_t x = 0, y = 0, z = 0, r = 0;
  uint16_t buttons = 0;
  uint8_t target = 0;
  std::vector<uint8_t> encode() const;
  static ManualControl decode(const std::vector<uint8_t>& payload);
};

struct VfrHud {
  static constexpr uint32_t kId = 74;
  static constexpr uint8_t kCrcExtra = 20;
  static const char* name() { return "VFR_HUD"; }
  static std::vector<FieldDefinition> definition();
  float airspeed = 0, groundspeed = 0;  // m/s
  float alt = 0;                        // m (ArduSub: minus the depth)
  float climb = 0;                      // m/s
  int16_t heading = 0;                  // deg, 0..360
  uint16_t throttle = 0;                // %
  std::vector<uint8_t> encode() const;
  static VfrHud decode(const std::vector<uint8_t>& payload);
};

struct CommandLong {
  static constexpr uint32_t kId = 76;
  static constexpr uint8_t kCrcExtra = 152;
  static const char* name() { return "COMMAND_LONG"; }
  static std::vector<FieldDefinition> definition();
  float param[7] = {0, 0, 0, 0, 0, 0, 0};
  uint16_t command = 0;
  uint8_t target_system = 0;
  uint8_t target_component = 0;
  uint8_t confirmation = 0;
  std::vector<uint8_t> encode() const;
  static CommandLong decode(const std::vector<uint8_t>& payload);
};

struct CommandAck {
  static constexpr uint32_t kId = 77;
  static constexpr uint8_t kCrcExtra = 143;
  static const char* name() { return "COMMAND_ACK"; }
  static std::vector<FieldDefinition> definition();
  uint16_t command = 0;
  uint8_t result = 0;
  std::vector<uint8_t> encode() const;
  static CommandAck decode(const std::vector<uint8_t>& payload);
};

// The CRC_EXTRA of the messages above (a CrcExtraLookup for FrameParser).
bool knownCrcExtra(uint32_t message_id, uint8_t* crc_extra);
// "HEARTBEAT", ...; "" for a message not listed above.
const char* messageName(uint32_t message_id);

// A frame of message `m` from (system_id, component_id) with sequence `seq`.
template <class Message>
std::vector<uint8_t> encodeMessage(const Message& m, uint8_t seq, uint8_t system_id,
                                   uint8_t component_id) {
  Frame f;
  f.sequence = seq;
  f.system_id = system_id;
  f.component_id = component_id;
  f.message_id = Message::kId;
  f.payload = m.encode();
  return encodeFrame(f, Message::kCrcExtra);
}

}  // namespace vdock::mavlink
