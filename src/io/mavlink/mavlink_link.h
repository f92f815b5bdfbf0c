#pragma once
// Byte links to a MAVLink peer: UDP (POSIX sockets) and serial devices (termios), named by
// the URLs MAVProxy and BlueOS use:
//
//   udpout:HOST:PORT   send to HOST:PORT from an ephemeral local port and read the replies
//                      on the same socket (a companion computer talking to a BlueOS
//                      endpoint, or to ArduSub SITL's --out)
//   udpin:HOST:PORT    listen on HOST:PORT (0.0.0.0: every interface); replies go to the
//                      peer heard last; nothing is sent before a peer is heard
//   udp:HOST:PORT      the same as udpin (MAVProxy's spelling)
//   serial:DEVICE[:BAUD]  a serial device, raw 8N1, BAUD one of 9600 .. 921600 (default
//                      115200); a bare /dev/... path means the same
//
// Every call returns within its timeout: sockets and devices are non-blocking and waits
// are poll(2) with a timeout, so a silent or vanished peer is never a hang. A send that
// the kernel refuses (no route, peer's port closed: ECONNREFUSED) is counted, not thrown:
// losing the vehicle is a normal event the caller sees as missing heartbeats.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace vdock::mavlink {

struct LinkEndpoint {
  enum class Kind { kUdpOut, kUdpIn, kSerial };
  Kind kind = Kind::kUdpOut;
  std::string host;    // UDP: a numeric IPv4 address or a host name
  int port = 0;        // UDP: 1..65535 (udpin also 0: an ephemeral port, see localPort())
  std::string device;  // serial
  int baud = 115200;   // serial
  std::string url;     // as given
};

// Parses a URL of the forms above; throws InputError naming `option` and saying what was
// expected for anything else (unknown scheme, missing or non-numeric port, bad baud).
LinkEndpoint parseLinkEndpoint(const std::string& url, const std::string& option);

class ByteLink {
 public:
  virtual ~ByteLink() = default;
  // Sends one datagram (UDP) or writes the bytes (serial). False when nothing was sent
  // (udpin before a peer is heard, a refused datagram, a full serial buffer).
  virtual bool send(const std::vector<uint8_t>& bytes) = 0;
  // Waits up to timeout_ms for data and reads what is there (one datagram for UDP) into
  // `out` (replaced); false when nothing arrived in time.
  virtual bool receive(std::vector<uint8_t>* out, int timeout_ms) = 0;
  virtual std::string describe() const = 0;
  // The local UDP port (0 for serial).
  virtual int localPort() const { return 0; }
  uint64_t sendFailures() const { return send_failures_; }

 protected:
  uint64_t send_failures_ = 0;
};

// Opens the endpoint; throws DeviceError naming the URL when the socket cannot be bound,
// the host does not resolve, or the device cannot be opened.
std::unique_ptr<ByteLink> openLink(const LinkEndpoint& endpoint);

// Wraps a link and appends every datagram it sends (or tries to: one the kernel refused is
// written too, so the capture's sequence numbers have no gaps) to a capture file, one line each:
// "<seconds since the capture started, steady clock> <hex bytes>" (tests/mavlink/check_capture.js
// reads it). Throws InputError naming the file when it cannot be created.
class CapturingLink : public ByteLink {
 public:
  CapturingLink(std::unique_ptr<ByteLink> inner, const std::string& capture_path);
  ~CapturingLink() override;
  bool send(const std::vector<uint8_t>& bytes) override;
  bool receive(std::vector<uint8_t>* out, int timeout_ms) override {
    return inner_->receive(out, timeout_ms);
  }
  std::string describe() const override { return inner_->describe(); }
  int localPort() const override { return inner_->localPort(); }

 private:
  std::unique_ptr<ByteLink> inner_;
  std::FILE* file_ = nullptr;
  double start_s_ = 0;
};

}  // namespace vdock::mavlink
