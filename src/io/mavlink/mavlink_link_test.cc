// The links: UDP out/in on localhost (ephemeral ports), a serial pty, bad URLs, and that
// every wait ends within its timeout.

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/mavlink/mavlink_link.h"

namespace vdock::mavlink {
namespace {

TEST(MavlinkLink, ParsesTheUrlForms) {
  LinkEndpoint e = parseLinkEndpoint("udpout:127.0.0.1:14550", "--vehicle");
  EXPECT_EQ(e.kind, LinkEndpoint::Kind::kUdpOut);
  EXPECT_EQ(e.host, "127.0.0.1");
  EXPECT_EQ(e.port, 14550);
  e = parseLinkEndpoint("udp:0.0.0.0:14551", "--mavlink");
  EXPECT_EQ(e.kind, LinkEndpoint::Kind::kUdpIn);
  e = parseLinkEndpoint("serial:/dev/ttyACM0:57600", "--vehicle");
  EXPECT_EQ(e.kind, LinkEndpoint::Kind::kSerial);
  EXPECT_EQ(e.device, "/dev/ttyACM0");
  EXPECT_EQ(e.baud, 57600);
  EXPECT_EQ(parseLinkEndpoint("/dev/ttyUSB0", "--vehicle").baud, 115200);
}

TEST(MavlinkLink, RejectsBadUrlsNamingTheOption) {
  for (const char* bad :
       {"udpout:127.0.0.1", "udpout:127.0.0.1:0", "udpout:host:99999", "udpin:127.0.0.1:x",
        "tcp:1.2.3.4:5", "serial:/dev/ttyS0:12345", "udpout::14550"}) {
    try {
      parseLinkEndpoint(bad, "--vehicle");
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--vehicle"), std::string::npos) << e.what();
    }
  }
}

TEST(MavlinkLink, UdpOutTalksToUdpInAndTheReplyComesBack) {
  auto in = openLink(parseLinkEndpoint("udpin:127.0.0.1:0", "x"));
  const int port = in->localPort();
  ASSERT_GT(port, 0);
  auto out = openLink(parseLinkEndpoint("udpout:127.0.0.1:" + std::to_string(port), "x"));
  EXPECT_FALSE(in->send({1})) << "udpin must not send before it heard a peer";
  ASSERT_TRUE(out->send({1, 2, 3}));
  std::vector<uint8_t> got;
  ASSERT_TRUE(in->receive(&got, 1000));
  EXPECT_EQ(got, (std::vector<uint8_t>{1, 2, 3}));
  ASSERT_TRUE(in->send({9, 8}));  // to the peer heard last
  ASSERT_TRUE(out->receive(&got, 1000));
  EXPECT_EQ(got, (std::vector<uint8_t>{9, 8}));
}

TEST(MavlinkLink, ReceiveReturnsWithinItsTimeoutWhenNothingComes) {
  auto in = openLink(parseLinkEndpoint("udpin:127.0.0.1:0", "x"));
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<uint8_t> got;
  EXPECT_FALSE(in->receive(&got, 50));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(s, 0.04);
  EXPECT_LT(s, 0.5);
}

TEST(MavlinkLink, SendToAClosedPortIsCountedNotThrown) {
  int port = 0;
  {
    auto probe = openLink(parseLinkEndpoint("udpin:127.0.0.1:0", "x"));
    port = probe->localPort();
  }  // closed again: nobody listens there now
  auto out = openLink(parseLinkEndpoint("udpout:127.0.0.1:" + std::to_string(port), "x"));
  std::vector<uint8_t> got;
  for (int i = 0; i < 3; ++i) {
    out->send({1});
    out->receive(&got, 20);  // ECONNREFUSED surfaces here or on the next send
  }
  SUCCEED();  // reaching this line is the test: no throw, no hang
}

TEST(MavlinkLink, SerialDeviceCarriesBytesBothWays) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  auto link = openLink(parseLinkEndpoint("serial:" + slave + ":57600", "--vehicle"));
  ASSERT_TRUE(link->send({0xFD, 1, 2}));
  uint8_t buf[8];
  ssize_t n = 0;
  for (int i = 0; i < 50 && n <= 0; ++i) {
    n = read(master, buf, sizeof buf);
    if (n <= 0) usleep(2000);
  }
  ASSERT_EQ(n, 3);
  EXPECT_EQ(buf[0], 0xFD);
  const uint8_t reply[2] = {7, 7};
  ASSERT_EQ(write(master, reply, 2), 2);
  std::vector<uint8_t> got;
  ASSERT_TRUE(link->receive(&got, 1000));
  EXPECT_EQ(got, (std::vector<uint8_t>{7, 7}));
  close(master);
}

TEST(MavlinkLink, MissingSerialDeviceIsADeviceError) {
  EXPECT_THROW(openLink(parseLinkEndpoint("serial:/dev/vdock-no-such-tty", "--vehicle")),
               DeviceError);
}

}  // namespace
}  // namespace vdock::mavlink
