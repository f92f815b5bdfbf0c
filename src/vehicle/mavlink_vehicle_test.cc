// The MANUAL_CONTROL mapping, the ArduSub stand-in's rules frame by frame, and the MAVLink
// vehicle (vdock's GCS side) against the simulated ArduSub over real UDP sockets on localhost.

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/mavlink/mavlink_link.h"
#include "vehicle/ardusub_stand_in.h"
#include "vehicle/manual_control_mapping.h"
#include "vehicle/mavlink_vehicle.h"
#include "vehicle/simulated_ardusub.h"

namespace vdock {
namespace {

using namespace mavlink;

TEST(ManualControlMapping, NeutralIsCentredSticksAndFullScaleIsFullStick) {
  const ManualControlAxes n = manualControlFromVoltages(neutralVoltages());
  EXPECT_EQ(n.x, 0);
  EXPECT_EQ(n.y, 0);
  EXPECT_EQ(n.z, 500);
  EXPECT_EQ(n.r, 0);
  // surge 5 V (full forward), yaw 3.75 V (half right), heave 5 V (full down), sway 0 V (left)
  const ManualControlAxes a = manualControlFromVoltages({5.0, 3.75, 5.0, 0.0});
  EXPECT_EQ(a.x, 1000);
  EXPECT_EQ(a.r, 500);
  EXPECT_EQ(a.z, 0);  // ArduSub's z is throttle: 0 = full down
  EXPECT_EQ(a.y, -1000);
  const ManualControlAxes up = manualControlFromVoltages({2.5, 2.5, 0.0, 2.5});
  EXPECT_EQ(up.z, 1000);
  const ManualControlAxes beyond = manualControlFromVoltages({9.0, -4.0, 2.5, 2.5});
  EXPECT_EQ(beyond.x, 1000);
  EXPECT_EQ(beyond.r, -1000);
}

TEST(ManualControlMapping, InverseGivesTheVoltagesBack) {
  const ThrusterVoltages v = {3.1, 2.2, 1.9, 4.4};
  const ThrusterVoltages back = voltagesFromManualControl(manualControlFromVoltages(v));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], v[i], 0.003) << i;
}

Frame asFrame(const std::vector<uint8_t>& bytes) {
  FrameParser p(knownCrcExtra);
  p.push(bytes.data(), bytes.size());
  Frame f;
  EXPECT_TRUE(p.next(&f));
  return f;
}

ManualControl stick(int16_t x, int16_t z = 500) {
  ManualControl m;
  m.target = 1;
  m.x = x;
  m.z = z;
  return m;
}

CommandLong command(uint16_t id, float p1, float p2 = 0) {
  CommandLong c;
  c.command = id;
  c.param[0] = p1;
  c.param[1] = p2;
  c.target_system = 1;
  c.target_component = 1;
  return c;
}

TEST(ArduSubStandIn, AcceptsManualControlFromTheGcsSystemOnly) {
  ArduSubStandIn sub({});
  const VehicleState s;
  sub.receive(asFrame(encodeMessage(command(kCmdComponentArmDisarm, 1), 0, 255, 190)), 0, s);
  ASSERT_TRUE(sub.armed());
  sub.receive(asFrame(encodeMessage(stick(800), 1, 7, 190)), 0.1, s);  // system 7: not SYSID_MYGCS
  EXPECT_EQ(sub.manualControlIgnored(), 1u);
  EXPECT_EQ(sub.manualControlAccepted(), 0u);
  EXPECT_DOUBLE_EQ(sub.thrusterVoltages(0.1, s)[kSurgeChannel], 2.5);
  sub.receive(asFrame(encodeMessage(stick(800), 2, 255, 190)), 0.2, s);
  EXPECT_EQ(sub.manualControlAccepted(), 1u);
  EXPECT_NEAR(sub.thrusterVoltages(0.2, s)[kSurgeChannel], 2.5 + 0.8 * 2.5, 1e-9);
}

TEST(ArduSubStandIn, PilotInputFailsafeGivesNeutralAfterThreeSecondsWithoutManualControl) {
  ArduSubStandIn sub({});
  const VehicleState s;
  sub.receive(asFrame(encodeMessage(command(kCmdComponentArmDisarm, 1), 0, 255, 190)), 0, s);
  sub.receive(asFrame(encodeMessage(stick(1000), 1, 255, 190)), 1.0, s);
  EXPECT_NEAR(sub.thrusterVoltages(3.9, s)[kSurgeChannel], 5.0, 1e-9);  // 2.9 s after: still on
  EXPECT_FALSE(sub.pilotInputFailsafe(3.9));
  EXPECT_TRUE(sub.pilotInputFailsafe(4.1));
  EXPECT_DOUBLE_EQ(sub.thrusterVoltages(4.1, s)[kSurgeChannel], 2.5);
  sub.receive(asFrame(encodeMessage(stick(1000), 2, 255, 190)), 5.0, s);  // input returns
  EXPECT_NEAR(sub.thrusterVoltages(5.0, s)[kSurgeChannel], 5.0, 1e-9);
}

TEST(ArduSubStandIn, ArmsSetsModesAndAcknowledges) {
  ArduSubStandIn sub({});
  const VehicleState s;
  auto acks = sub.receive(
      asFrame(encodeMessage(command(kCmdDoSetMode, kModeFlagCustomModeEnabled, kSubAltHold), 0, 255,
                            190)),
      0, s);
  ASSERT_EQ(acks.size(), 1u);
  CommandAck ack = CommandAck::decode(asFrame(acks[0]).payload);
  EXPECT_EQ(ack.command, kCmdDoSetMode);
  EXPECT_EQ(ack.result, kResultAccepted);
  EXPECT_EQ(sub.mode(), kSubAltHold);
  acks = sub.receive(asFrame(encodeMessage(command(kCmdDoSetMode, 1, 3), 1, 255, 190)), 0, s);
  EXPECT_EQ(CommandAck::decode(asFrame(acks[0]).payload).result, kResultFailed);  // AUTO
  EXPECT_EQ(sub.mode(), kSubAltHold);
  EXPECT_FALSE(sub.armed());
  EXPECT_DOUBLE_EQ(sub.thrusterVoltages(0, s)[kSurgeChannel], 2.5);  // disarmed: no thrust
  sub.receive(asFrame(encodeMessage(command(kCmdComponentArmDisarm, 1), 2, 255, 190)), 0, s);
  EXPECT_TRUE(sub.armed());
  const auto tele = sub.telemetry(0.0, s);
  ASSERT_FALSE(tele.empty());
  const Frame hb = asFrame(tele[0]);
  ASSERT_EQ(hb.message_id, Heartbeat::kId);
  const Heartbeat h = Heartbeat::decode(hb.payload);
  EXPECT_EQ(h.custom_mode, kSubAltHold);
  EXPECT_TRUE(h.base_mode & kModeFlagSafetyArmed);
  EXPECT_EQ(h.type, kMavTypeSubmarine);
}

TEST(ArduSubStandIn, AltHoldHoldsDepthWhileThrottleIsCentred) {
  ArduSubStandInConfig c;
  c.initial_mode = kSubAltHold;
  ArduSubStandIn sub(c);
  VehicleState s;
  s.p_world_m.z() = 1.0;
  sub.receive(asFrame(encodeMessage(command(kCmdComponentArmDisarm, 1), 0, 255, 190)), 0, s);
  sub.receive(asFrame(encodeMessage(stick(0, 500), 1, 255, 190)), 0, s);
  EXPECT_NEAR(sub.thrusterVoltages(0, s)[kHeaveChannel], 2.5, 1e-9);    // holds 1000 mm
  s.p_world_m.z() = 0.95;                                               // risen 50 mm
  EXPECT_NEAR(sub.thrusterVoltages(0.1, s)[kHeaveChannel], 3.0, 1e-9);  // pushes down
}

// A stand-in on an ephemeral localhost port and vdock's GCS side talking to it.
struct Rig {
  explicit Rig(MavlinkVehicleConfig gcs = fastConfig()) {
    SimulatedArduSubConfig c;
    c.start.p_world_m = Eigen::Vector3d(0, 0, 1.2);
    c.start.yaw = 0.3;
    c.protocol.heartbeat_period_s = 0.25;  // ArduSub: 1 Hz; faster here for a short test
    sim = std::make_unique<SimulatedArduSub>(
        openLink(parseLinkEndpoint("udpin:127.0.0.1:0", "test")), c);
    vehicle = std::make_unique<MavlinkVehicle>(
        openLink(parseLinkEndpoint("udpout:127.0.0.1:" + std::to_string(sim->localPort()), "test")),
        gcs);
  }
  static MavlinkVehicleConfig fastConfig() {
    MavlinkVehicleConfig c;
    c.connect_timeout_s = 3;
    c.command_timeout_s = 3;
    return c;
  }
  std::unique_ptr<SimulatedArduSub> sim;
  std::unique_ptr<MavlinkVehicle> vehicle;
};

void sleepS(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

TEST(MavlinkVehicle, ConnectsSetsAltHoldAndArmsOnlyWhenAsked) {
  Rig unarmed;
  unarmed.vehicle->connect();
  EXPECT_EQ(unarmed.sim->mode(), kSubAltHold);
  EXPECT_FALSE(unarmed.sim->armed());

  MavlinkVehicleConfig c = Rig::fastConfig();
  c.arm = true;
  Rig armed(c);
  armed.vehicle->connect();
  EXPECT_TRUE(armed.sim->armed());
  EXPECT_TRUE(armed.vehicle->status().armed_by_us);
}

TEST(MavlinkVehicle, StreamsManualControlAtTwentyHertzAndReadsHeadingAndDepth) {
  Rig rig;
  rig.vehicle->connect();
  rig.vehicle->command({3.75, 2.5, 2.5, 2.5});  // half forward
  const uint64_t before = rig.sim->manualControlAccepted();
  sleepS(1.0);
  const uint64_t per_s = rig.sim->manualControlAccepted() - before;
  EXPECT_GE(per_s, 17u);  // 20 Hz nominal; >= 10 Hz required
  EXPECT_LE(per_s, 22u);
  EXPECT_EQ(rig.sim->lastManualControl().x, 500);
  EXPECT_EQ(rig.sim->lastManualControl().z, 500);
  const NavigationReading n = rig.vehicle->navigation();
  ASSERT_TRUE(n.has_heading);
  ASSERT_TRUE(n.has_depth);
  EXPECT_NEAR(n.heading, rig.sim->state().yaw, 0.02);
  EXPECT_NEAR(n.depth_mm, 1000 * rig.sim->state().p_world_m.z(), 20);
  EXPECT_TRUE(rig.vehicle->alive());
}

TEST(MavlinkVehicle, ShutdownSendsNeutralThenDisarmsWhatItArmed) {
  MavlinkVehicleConfig c = Rig::fastConfig();
  c.arm = true;
  Rig rig(c);
  rig.vehicle->connect();
  rig.vehicle->command({5, 2.5, 2.5, 2.5});
  sleepS(0.3);
  EXPECT_EQ(rig.sim->lastManualControl().x, 1000);
  rig.vehicle->shutdown();
  EXPECT_EQ(rig.sim->lastManualControl().x, 0);
  EXPECT_EQ(rig.sim->lastManualControl().z, 500);
  EXPECT_FALSE(rig.sim->armed());
}

TEST(MavlinkVehicle, LostHeartbeatMakesTheVehicleNotAlive) {
  MavlinkVehicleConfig c = Rig::fastConfig();
  c.vehicle_timeout_s = 0.6;
  Rig rig(c);
  rig.vehicle->connect();
  EXPECT_TRUE(rig.vehicle->alive());
  rig.sim->setSilent(true);
  sleepS(0.3);
  EXPECT_TRUE(rig.vehicle->alive());  // within the timeout (1 Hz heartbeats)
  sleepS(1.5);
  EXPECT_FALSE(rig.vehicle->alive());
  EXPECT_NE(rig.vehicle->statusLine().find("LOST"), std::string::npos);
}

TEST(MavlinkVehicle, NoVehicleIsADeviceErrorWithinTheConnectTimeout) {
  auto probe = openLink(parseLinkEndpoint("udpin:127.0.0.1:0", "x"));  // silent peer
  MavlinkVehicleConfig c;
  c.connect_timeout_s = 0.5;
  MavlinkVehicle v(
      openLink(parseLinkEndpoint("udpout:127.0.0.1:" + std::to_string(probe->localPort()), "x")),
      c);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(v.connect(), DeviceError);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
}

TEST(MavlinkVehicle, RejectsAManualControlRateBelowTenHertz) {
  MavlinkVehicleConfig c;
  c.manual_control_period_s = 0.2;
  EXPECT_NE(c.validate().find("manual_control_period_s"), std::string::npos);
}

}  // namespace
}  // namespace vdock
