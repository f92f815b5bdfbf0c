#include "io/mavlink/mavlink_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "core/error.h"
#include "io/mavlink/mavlink_frame.h"

namespace vdock::mavlink {
namespace {

int parsePort(const std::string& text, const std::string& url, const std::string& option,
              bool allow_zero) {
  char* end = nullptr;
  const long port = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || port < (allow_zero ? 0 : 1) || port > 65535)
    throw InputError(option, "",
                     "'" + url + "': expected a UDP port " + (allow_zero ? "0" : "1") +
                         "..65535 after the host, got '" + text + "'");
  return static_cast<int>(port);
}

speed_t baudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    default:
      return 0;
  }
}

sockaddr_in resolve(const std::string& host, int port, const std::string& url) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &result);
  if (rc != 0 || result == nullptr)
    throw DeviceError(url + ": cannot resolve host '" + host + "': " + gai_strerror(rc));
  sockaddr_in addr{};
  std::memcpy(&addr, result->ai_addr, sizeof addr);
  freeaddrinfo(result);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  return addr;
}

bool waitReadable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  int rc;
  do rc = poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  while (rc < 0 && errno == EINTR);
  return rc > 0 && (p.revents & (POLLIN | POLLERR | POLLHUP));
}

class UdpLink : public ByteLink {
 public:
  UdpLink(const LinkEndpoint& e) : endpoint_(e) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw DeviceError(e.url + ": cannot open a UDP socket: " + std::strerror(errno));
    if (e.kind == LinkEndpoint::Kind::kUdpIn) {
      const int one = 1;
      setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      const sockaddr_in local = resolve(e.host, e.port, e.url);
      if (bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
        const std::string why = std::strerror(errno);
        close(fd_);
        throw DeviceError(e.url + ": cannot listen on " + e.host + ":" + std::to_string(e.port) +
                          ": " + why);
      }
    } else {
      peer_ = resolve(e.host, e.port, e.url);
      have_peer_ = true;
    }
  }
  ~UdpLink() override { close(fd_); }

  bool send(const std::vector<uint8_t>& bytes) override {
    if (!have_peer_) {
      ++send_failures_;
      return false;
    }
    const ssize_t n = sendto(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    if (n != static_cast<ssize_t>(bytes.size())) {
      ++send_failures_;
      return false;
    }
    return true;
  }

  bool receive(std::vector<uint8_t>* out, int timeout_ms) override {
    if (!waitReadable(fd_, timeout_ms)) return false;
    uint8_t buffer[65536];
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n =
        recvfrom(fd_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n <= 0) return false;  // e.g. ECONNREFUSED reported for an earlier send
    if (endpoint_.kind == LinkEndpoint::Kind::kUdpIn) {
      peer_ = from;  // reply to whoever spoke last
      have_peer_ = true;
    }
    out->assign(buffer, buffer + n);
    return true;
  }

  std::string describe() const override { return endpoint_.url; }

  int localPort() const override {
    sockaddr_in local{};
    socklen_t len = sizeof local;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len) != 0) return 0;
    return ntohs(local.sin_port);
  }

 private:
  LinkEndpoint endpoint_;
  int fd_ = -1;
  sockaddr_in peer_{};
  bool have_peer_ = false;
};

class SerialLink : public ByteLink {
 public:
  explicit SerialLink(const LinkEndpoint& e) : endpoint_(e) {
    fd_ = open(e.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0)
      throw DeviceError(e.url + ": cannot open " + e.device + ": " + std::strerror(errno));
    termios tio{};
    if (tcgetattr(fd_, &tio) == 0) {  // a pty or a tty; other files are used as they are
      cfmakeraw(&tio);
      tio.c_cflag |= CLOCAL | CREAD;
      tio.c_cc[VMIN] = 0;
      tio.c_cc[VTIME] = 0;
      cfsetispeed(&tio, baudConstant(e.baud));
      cfsetospeed(&tio, baudConstant(e.baud));
      if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
        const std::string why = std::strerror(errno);
        close(fd_);
        throw DeviceError(e.url + ": cannot configure " + e.device + ": " + why);
      }
    }
  }
  ~SerialLink() override { close(fd_); }

  bool send(const std::vector<uint8_t>& bytes) override {
    const ssize_t n = write(fd_, bytes.data(), bytes.size());
    if (n != static_cast<ssize_t>(bytes.size())) {
      ++send_failures_;
      return false;
    }
    return true;
  }

  bool receive(std::vector<uint8_t>* out, int timeout_ms) override {
    if (!waitReadable(fd_, timeout_ms)) return false;
    uint8_t buffer[4096];
    const ssize_t n = read(fd_, buffer, sizeof buffer);
    if (n <= 0) return false;
    out->assign(buffer, buffer + n);
    return true;
  }

  std::string describe() const override { return endpoint_.url; }

 private:
  LinkEndpoint endpoint_;
  int fd_ = -1;
};

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

LinkEndpoint parseLinkEndpoint(const std::string& url, const std::string& option) {
  LinkEndpoint e;
  e.url = url;
  auto hostPort = [&](const std::string& rest, bool allow_zero) {
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw InputError(option, "", "'" + url + "': expected HOST:PORT after the scheme");
    e.host = rest.substr(0, colon);
    e.port = parsePort(rest.substr(colon + 1), url, option, allow_zero);
  };
  auto starts = [&](const char* prefix) { return url.rfind(prefix, 0) == 0; };
  if (starts("udpout:")) {
    e.kind = LinkEndpoint::Kind::kUdpOut;
    hostPort(url.substr(7), false);
  } else if (starts("udpin:")) {
    e.kind = LinkEndpoint::Kind::kUdpIn;
    hostPort(url.substr(6), true);
  } else if (starts("udp:")) {
    e.kind = LinkEndpoint::Kind::kUdpIn;
    hostPort(url.substr(4), true);
  } else if (starts("serial:") || starts("/dev/")) {
    e.kind = LinkEndpoint::Kind::kSerial;
    std::string rest = starts("serial:") ? url.substr(7) : url;
    const size_t colon = rest.rfind(':');
    if (colon != std::string::npos) {
      const std::string baud = rest.substr(colon + 1);
      char* end = nullptr;
      const long b = std::strtol(baud.c_str(), &end, 10);
      if (baud.empty() || *end != '\0' || baudConstant(static_cast<int>(b)) == 0)
        throw InputError(option, "",
                         "'" + url +
                             "': expected a baud rate of 9600, 19200, 38400, 57600, "
                             "115200, 230400, 460800, 500000 or 921600 after the device, got '" +
                             baud + "'");
      e.baud = static_cast<int>(b);
      rest = rest.substr(0, colon);
    }
    if (rest.empty()) throw InputError(option, "", "'" + url + "': expected a serial device path");
    e.device = rest;
  } else {
    throw InputError(option, "",
                     "'" + url +
                         "': expected udpout:HOST:PORT, udpin:HOST:PORT, udp:HOST:PORT "
                         "or serial:DEVICE[:BAUD]");
  }
  return e;
}

std::unique_ptr<ByteLink> openLink(const LinkEndpoint& endpoint) {
  if (endpoint.kind == LinkEndpoint::Kind::kSerial) return std::make_unique<SerialLink>(endpoint);
  return std::make_unique<UdpLink>(endpoint);
}

CapturingLink::CapturingLink(std::unique_ptr<ByteLink> inner, const std::string& capture_path)
    : inner_(std::move(inner)), start_s_(steadySeconds()) {
  file_ = std::fopen(capture_path.c_str(), "w");
  if (!file_) throw InputError(capture_path, "", "cannot create the capture file");
}

CapturingLink::~CapturingLink() {
  if (file_) std::fclose(file_);
}

bool CapturingLink::send(const std::vector<uint8_t>& bytes) {
  const bool ok = inner_->send(bytes);
  std::fprintf(file_, "%.6f %s\n", steadySeconds() - start_s_, toHex(bytes).c_str());
  std::fflush(file_);
  send_failures_ = inner_->sendFailures();
  return ok;
}

}  // namespace vdock::mavlink
