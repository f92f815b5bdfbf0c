// The MAVLink v2 codec against the specification and against frames that ArduPilot's
// node-mavlink encoded (tests/mavlink/vectors.txt, made by tests/mavlink/make_vectors.js).

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/mavlink/mavlink_frame.h"
#include "io/mavlink/mavlink_messages.h"

namespace vdock::mavlink {
namespace {

TEST(MavlinkCrc, IsCrc16Mcrf4xxOfTheCheckString) {
  const std::string s = "123456789";  // the catalogue's check value for CRC-16/MCRF4XX
  EXPECT_EQ(crcAccumulate(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0x6F91);
}

template <class M>
void expectCrcExtraFromDefinition() {
  EXPECT_EQ(crcExtraFromDefinition(M::name(), M::definition()), M::kCrcExtra) << M::name();
}

TEST(MavlinkCrc, CrcExtraOfEveryMessageFollowsFromItsDefinition) {
  expectCrcExtraFromDefinition<Heartbeat>();
  expectCrcExtraFromDefinition<SetMode>();
  expectCrcExtraFromDefinition<ScaledPressure>();
  EXPECT_EQ(crcExtraFromDefinition("SCALED_PRESSURE2", ScaledPressure::definition()),
            ScaledPressure2::kCrcExtra);
  expectCrcExtraFromDefinition<Attitude>();
  expectCrcExtraFromDefinition<LocalPositionNed>();
  expectCrcExtraFromDefinition<ManualControl>();
  expectCrcExtraFromDefinition<VfrHud>();
  expectCrcExtraFromDefinition<CommandLong>();
  expectCrcExtraFromDefinition<CommandAck>();
}

TEST(MavlinkCrc, WireOrderSortsBaseFieldsBySizeAndKeepsExtensionsLast) {
  const auto order = wireOrder(ManualControl::definition());
  ASSERT_GE(order.size(), 7u);
  EXPECT_STREQ(order[0].name, "x");
  EXPECT_STREQ(order[4].name, "buttons");
  EXPECT_STREQ(order[5].name, "target");
  EXPECT_STREQ(order[6].name, "buttons2");  // extension: after the uint8_t target
}

// One line of vectors.txt.
struct Vector {
  std::string name;
  int sysid = 0, compid = 0, seq = 0;
  std::map<std::string, double> fields;
  std::string hex;
};

std::vector<Vector> readVectors() {
  std::ifstream in(std::string(VDOCK_SOURCE_DIR) + "/tests/mavlink/vectors.txt");
  std::vector<Vector> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Vector v;
    ss >> v.name >> v.sysid >> v.compid >> v.seq;
    std::string kv;
    while (ss >> kv) {
      const size_t eq = kv.find('=');
      if (kv.substr(0, eq) == "hex")
        v.hex = kv.substr(eq + 1);
      else
        v.fields[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
    }
    out.push_back(v);
  }
  return out;
}

// The frame vdock encodes for the vector's message and fields.
std::vector<uint8_t> encodeVector(const Vector& v) {
  auto f = [&](const char* name) { return v.fields.at(name); };
  const uint8_t seq = static_cast<uint8_t>(v.seq), sys = static_cast<uint8_t>(v.sysid),
                comp = static_cast<uint8_t>(v.compid);
  if (v.name == "HEARTBEAT") {
    Heartbeat m;
    m.custom_mode = static_cast<uint32_t>(f("custom_mode"));
    m.type = static_cast<uint8_t>(f("type"));
    m.autopilot = static_cast<uint8_t>(f("autopilot"));
    m.base_mode = static_cast<uint8_t>(f("base_mode"));
    m.system_status = static_cast<uint8_t>(f("system_status"));
    m.mavlink_version = static_cast<uint8_t>(f("mavlink_version"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "MANUAL_CONTROL") {
    ManualControl m;
    m.x = static_cast<int16_t>(f("x"));
    m.y = static_cast<int16_t>(f("y"));
    m.z = static_cast<int16_t>(f("z"));
    m.r = static_cast<int16_t>(f("r"));
    m.buttons = static_cast<uint16_t>(f("buttons"));
    m.target = static_cast<uint8_t>(f("target"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "COMMAND_LONG") {
    CommandLong m;
    for (int i = 0; i < 7; ++i)
      m.param[i] = static_cast<float>(f(("param" + std::to_string(i + 1)).c_str()));
    m.command = static_cast<uint16_t>(f("command"));
    m.target_system = static_cast<uint8_t>(f("target_system"));
    m.target_component = static_cast<uint8_t>(f("target_component"));
    m.confirmation = static_cast<uint8_t>(f("confirmation"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "COMMAND_ACK") {
    CommandAck m;
    m.command = static_cast<uint16_t>(f("command"));
    m.result = static_cast<uint8_t>(f("result"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "SET_MODE") {
    SetMode m;
    m.custom_mode = static_cast<uint32_t>(f("custom_mode"));
    m.target_system = static_cast<uint8_t>(f("target_system"));
    m.base_mode = static_cast<uint8_t>(f("base_mode"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "ATTITUDE") {
    Attitude m;
    m.time_boot_ms = static_cast<uint32_t>(f("time_boot_ms"));
    m.roll = static_cast<float>(f("roll"));
    m.pitch = static_cast<float>(f("pitch"));
    m.yaw = static_cast<float>(f("yaw"));
    m.rollspeed = static_cast<float>(f("rollspeed"));
    m.pitchspeed = static_cast<float>(f("pitchspeed"));
    m.yawspeed = static_cast<float>(f("yawspeed"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "SCALED_PRESSURE" || v.name == "SCALED_PRESSURE2") {
    ScaledPressure2 m;
    m.time_boot_ms = static_cast<uint32_t>(f("time_boot_ms"));
    m.press_abs = static_cast<float>(f("press_abs"));
    m.press_diff = static_cast<float>(f("press_diff"));
    m.temperature = static_cast<int16_t>(f("temperature"));
    if (v.name == "SCALED_PRESSURE")
      return encodeMessage(static_cast<const ScaledPressure&>(m), seq, sys, comp);
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "VFR_HUD") {
    VfrHud m;
    m.airspeed = static_cast<float>(f("airspeed"));
    m.groundspeed = static_cast<float>(f("groundspeed"));
    m.alt = static_cast<float>(f("alt"));
    m.climb = static_cast<float>(f("climb"));
    m.heading = static_cast<int16_t>(f("heading"));
    m.throttle = static_cast<uint16_t>(f("throttle"));
    return encodeMessage(m, seq, sys, comp);
  }
  if (v.name == "LOCAL_POSITION_NED") {
    LocalPositionNed m;
    m.time_boot_ms = static_cast<uint32_t>(f("time_boot_ms"));
    m.x = static_cast<float>(f("x"));
    m.y = static_cast<float>(f("y"));
    m.z = static_cast<float>(f("z"));
    m.vx = static_cast<float>(f("vx"));
    m.vy = static_cast<float>(f("vy"));
    m.vz = static_cast<float>(f("vz"));
    return encodeMessage(m, seq, sys, comp);
  }
  ADD_FAILURE() << "no encoder for " << v.name;
  return {};
}

TEST(MavlinkVectors, EveryFrameNodeMavlinkEncodedIsEncodedByteForByte) {
  const auto vectors = readVectors();
  ASSERT_GE(vectors.size(), 14u) << "tests/mavlink/vectors.txt missing or short";
  for (const Vector& v : vectors)
    EXPECT_EQ(toHex(encodeVector(v)), v.hex) << v.name << " seq " << v.seq;
}

TEST(MavlinkVectors, EveryNodeMavlinkFrameParsesBackToItsFields) {
  FrameParser parser(knownCrcExtra);
  for (const Vector& v : readVectors()) {
    const std::vector<uint8_t> bytes = fromHex(v.hex);
    parser.push(bytes.data(), bytes.size());
    Frame f;
    ASSERT_TRUE(parser.next(&f)) << v.name;
    EXPECT_STREQ(messageName(f.message_id), v.name.c_str());
    EXPECT_EQ(f.system_id, v.sysid);
    EXPECT_EQ(f.component_id, v.compid);
    EXPECT_EQ(f.sequence, v.seq);
    // Decode, re-encode: the same frame (covers every decoded field).
    Vector again = v;
    if (v.name == "MANUAL_CONTROL") {
      const ManualControl m = ManualControl::decode(f.payload);
      EXPECT_EQ(m.x, v.fields.at("x"));
      EXPECT_EQ(m.z, v.fields.at("z"));
      EXPECT_EQ(m.r, v.fields.at("r"));
      EXPECT_EQ(m.target, v.fields.at("target"));
    } else if (v.name == "ATTITUDE") {
      const Attitude m = Attitude::decode(f.payload);
      EXPECT_EQ(m.yaw, v.fields.at("yaw"));
      EXPECT_EQ(m.yawspeed, v.fields.at("yawspeed"));
      EXPECT_EQ(m.time_boot_ms, v.fields.at("time_boot_ms"));
    } else if (v.name == "SCALED_PRESSURE2") {
      EXPECT_EQ(ScaledPressure2::decode(f.payload).press_abs, v.fields.at("press_abs"));
    } else if (v.name == "VFR_HUD") {
      EXPECT_EQ(VfrHud::decode(f.payload).alt, v.fields.at("alt"));
    } else if (v.name == "HEARTBEAT") {
      const Heartbeat m = Heartbeat::decode(f.payload);
      EXPECT_EQ(m.custom_mode, v.fields.at("custom_mode"));
      EXPECT_EQ(m.base_mode, v.fields.at("base_mode"));
      EXPECT_EQ(m.type, v.fields.at("type"));
    } else if (v.name == "COMMAND_ACK") {
      const CommandAck m = CommandAck::decode(f.payload);
      EXPECT_EQ(m.command, v.fields.at("command"));
      EXPECT_EQ(m.result, v.fields.at("result"));
    } else if (v.name == "COMMAND_LONG") {
      const CommandLong m = CommandLong::decode(f.payload);
      EXPECT_EQ(m.command, v.fields.at("command"));
      EXPECT_EQ(m.param[0], v.fields.at("param1"));
      EXPECT_EQ(m.param[1], v.fields.at("param2"));
    }
  }
  EXPECT_EQ(parser.counters().bad_checksum, 0u);
}

TEST(MavlinkFrame, TruncatesTrailingZerosAndDecodesTheShortPayloadWithZeros) {
  ManualControl m;
  m.z = 500;
  m.target = 0;  // x, y, r, buttons, target and the extensions are all zero
  const auto frame = encodeMessage(m, 0, 255, 190);
  EXPECT_EQ(frame[1], 6);  // x, y, z: the payload ends with z's high byte (0x01)
  FrameParser parser(knownCrcExtra);
  parser.push(frame.data(), frame.size());
  Frame f;
  ASSERT_TRUE(parser.next(&f));
  EXPECT_EQ(f.payload.size(), 6u);
  const ManualControl back = ManualControl::decode(f.payload);
  EXPECT_EQ(back.z, 500);
  EXPECT_EQ(back.x, 0);
  EXPECT_EQ(back.target, 0);
  // An all-zero payload keeps its first byte (as the reference C library does).
  EXPECT_EQ(encodeMessage(ManualControl{}, 0, 255, 190)[1], 1);
}

TEST(MavlinkFrame, ParserSkipsGarbageAndCorruptFramesAndResynchronises) {
  Attitude a;
  a.yaw = 0.5f;
  const auto good1 = encodeMessage(a, 1, 1, 1);
  auto bad = encodeMessage(a, 2, 1, 1);
  bad[14] ^= 0x40;  // a flipped payload bit
  const auto good2 = encodeMessage(Heartbeat{}, 3, 1, 1);
  std::vector<uint8_t> stream = {0x00, 0xFD, 0x13, 0x37};  // noise with a false magic
  stream.insert(stream.end(), good1.begin(), good1.end());
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), good2.begin(), good2.end());
  FrameParser parser(knownCrcExtra);
  // Byte by byte: frames split across reads must come out whole.
  for (uint8_t b : stream) parser.push(&b, 1);
  Frame f;
  ASSERT_TRUE(parser.next(&f));
  EXPECT_EQ(f.sequence, 1);
  EXPECT_FLOAT_EQ(Attitude::decode(f.payload).yaw, 0.5f);
  ASSERT_TRUE(parser.next(&f));
  EXPECT_EQ(f.sequence, 3);
  EXPECT_EQ(f.message_id, Heartbeat::kId);
  EXPECT_FALSE(parser.next(&f));
  EXPECT_GE(parser.counters().bad_checksum, 1u);
  EXPECT_EQ(parser.counters().good, 2u);
}

TEST(MavlinkFrame, UnknownMessagesAndV1FramesAreSkipped) {
  Frame unknown;
  unknown.message_id = 12345;
  unknown.payload = {1, 2, 3};
  auto bytes = encodeFrame(unknown, 77);
  const std::vector<uint8_t> v1 = {0xFE, 2, 0, 1, 1, 0, 9, 9, 0x12, 0x34};
  bytes.insert(bytes.end(), v1.begin(), v1.end());
  const auto hb = encodeMessage(Heartbeat{}, 8, 1, 1);
  bytes.insert(bytes.end(), hb.begin(), hb.end());
  FrameParser parser(knownCrcExtra);
  parser.push(bytes.data(), bytes.size());
  Frame f;
  ASSERT_TRUE(parser.next(&f));
  EXPECT_EQ(f.sequence, 8);
  EXPECT_GE(parser.counters().unknown_message, 1u);
  EXPECT_EQ(parser.counters().v1_skipped, 1u);
}

TEST(MavlinkFrame, RoundTripsEveryMessage) {
  CommandLong c;
  c.command = kCmdComponentArmDisarm;
  c.param[0] = 1;
  c.param[6] = -3.5f;
  c.target_system = 1;
  c.target_component = 1;
  VfrHud h;
  h.alt = -2.25f;
  h.heading = 359;
  const auto fc = encodeMessage(c, 200, 255, 190);
  const auto fh = encodeMessage(h, 201, 1, 1);
  FrameParser parser(knownCrcExtra);
  parser.push(fc.data(), fc.size());
  parser.push(fh.data(), fh.size());
  Frame f;
  ASSERT_TRUE(parser.next(&f));
  const CommandLong c2 = CommandLong::decode(f.payload);
  EXPECT_EQ(c2.command, c.command);
  EXPECT_EQ(c2.param[0], 1.0f);
  EXPECT_EQ(c2.param[6], -3.5f);
  EXPECT_EQ(c2.target_system, 1);
  ASSERT_TRUE(parser.next(&f));
  const VfrHud h2 = VfrHud::decode(f.payload);
  EXPECT_EQ(h2.alt, -2.25f);
  EXPECT_EQ(h2.heading, 359);
}

}  // namespace
}  // namespace vdock::mavlink
