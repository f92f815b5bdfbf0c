// vdock sim-vehicle and vdock dock in two processes over real UDP sockets on localhost
// (ports chosen at run time): the simulated ROV as an ArduSub stand-in is docked by the
// MAVLink loop; and ArduPilot's node-mavlink decodes the traffic vdock sent
// (tests/mavlink/check_capture.js). Cameras: sim-vehicle's GStreamer stream read as gst:
// inputs (DockProcessDocksOnTheCamerasSimVehicleStreams), elsewhere --render-from-vehicle-pose
// (the dock process renders the stereo pair from the pose sim-vehicle reports).

#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/testing.h"
#include "support/cli_run.h"

extern char** environ;

namespace {

using vdock::testing::CliRun;
using vdock::testing::slurp;
using vdock::testing::vdock;

// A UDP port nobody uses right now (bound to port 0, read back, released).
int freeUdpPort() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

// A command run in the background through /bin/sh; waited for (or ended) by its pid.
class Background {
 public:
  // `command` is exec'd by the shell: the pid is the command's own (signals reach it).
  explicit Background(const std::string& command) {
    const std::string exec = "exec " + command;
    const char* argv[] = {"/bin/sh", "-c", exec.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
      pid_ = -1;
  }
  // The exit code, or -1 if it had to be ended after timeout_s.
  int wait(double timeout_s) {
    if (pid_ < 0) return -1;
    const auto t0 = std::chrono::steady_clock::now();
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
          timeout_s) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  void signal(int sig) {
    if (pid_ > 0) kill(pid_, sig);
  }
  ~Background() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

 private:
  pid_t pid_ = -1;
};

const std::string kScenario =
    std::string(VDOCK_SOURCE_DIR) + "/tests/fixtures/mavlink/dock_short.json";

std::string simVehicle(int port, const std::filesystem::path& out, double duration_s,
                       const std::string& extra = "") {
  return std::string(VDOCK_BINARY) + " sim-vehicle --scenario " + kScenario +
         " --mavlink udpin:127.0.0.1:" + std::to_string(port) + " --exit-after-disarm --duration " +
         std::to_string(duration_s) + " --out " + out.string() + " " + extra + " > " +
         out.string() + ".txt 2>&1";
}

TEST(MavlinkEndToEnd, DockProcessDocksTheSimulatedArduSubOverLocalhostUdp) {
  const auto dir = vdock::testing::scratchDir();
  const int port = freeUdpPort();
  Background sim(simVehicle(port, dir / "sim", 45));
  const CliRun dock = vdock("dock --scenario " + kScenario +
                                " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port) +
                                " --render-from-vehicle-pose --arm --fps 15 --duration 35 --out " +
                                (dir / "dock").string() + " --record",
                            dir);
  const int sim_exit = sim.wait(15);
  ASSERT_EQ(dock.exit_code, 0) << dock.err << dock.out;
  ASSERT_EQ(sim_exit, 0) << slurp(dir / "sim.txt");
  const auto d = nlohmann::json::parse(slurp(dir / "dock" / "summary.json"));
  const auto s = nlohmann::json::parse(slurp(dir / "sim" / "summary.json"));
  // The loop ran at its rate and ended by the state machine's Docked, then disarmed.
  EXPECT_EQ(d["end"], "docked") << dock.out;
  EXPECT_GT(d["periods_per_s"].get<double>(), 5.0);  // 15 asked; ~10 measured on a loaded 2-core VM
  EXPECT_TRUE(d["disarmed_at_end"].get<bool>());
  EXPECT_EQ(d["link"]["bad_checksums"], 0);
  // Judged by the simulator's truth: in the dock's tolerance, armed during, disarmed after,
  // and every MANUAL_CONTROL came from the GCS system.
  EXPECT_TRUE(s["docked"].get<bool>()) << s.dump();
  EXPECT_TRUE(s["armed_ever"].get<bool>());
  EXPECT_FALSE(s["armed_at_end"].get<bool>());
  EXPECT_EQ(s["manual_control_ignored"], 0);
  // The stand-in got MANUAL_CONTROL at >= 10 Hz over the loop's whole run.
  EXPECT_GE(s["manual_control_accepted"].get<double>(), 10 * d["duration_s"].get<double>());
  EXPECT_LT(s["final_relative"]["x_mm"].get<double>(),
            s["start_relative_x_mm"].get<double>() - 100);
  // The session record replays: frames and one estimate line per period.
  EXPECT_TRUE(std::filesystem::exists(dir / "dock" / "frames" / "L_000000.png"));
  EXPECT_EQ(d["recorded_frames"], d["periods"]);

  // The recorded frames as a sequence input against a fresh stand-in: the loop runs on them
  // at --fps and, at the end of the input, sends neutral and stops (not armed: no --arm).
  const int port2 = freeUdpPort();
  Background sim2(simVehicle(port2, dir / "sim2", 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string frames = (dir / "dock" / "frames").string();
  const CliRun replay = vdock("dock --scenario " + kScenario +
                                  " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port2) +
                                  " --left " + frames + "/L_%06d.png --right " + frames +
                                  "/R_%06d.png --fps 30 --out " + (dir / "replay").string(),
                              dir);
  ASSERT_EQ(replay.exit_code, 0) << replay.err << replay.out;
  const auto r = nlohmann::json::parse(slurp(dir / "replay" / "summary.json"));
  EXPECT_EQ(r["end"], "end_of_input") << replay.out;
  EXPECT_GE(r["periods"].get<int>(), d["periods"].get<int>() - 20);  // leading gaps are not frames
  EXPECT_GT(r["link"]["manual_control_sent"].get<int>(), 20);
  const std::string log = slurp(dir / "replay" / "log.csv");
  EXPECT_NE(log.find("VisualServoing"), std::string::npos) << "the recorded frames were not seen";
}

TEST(MavlinkEndToEnd, NodeMavlinkDecodesVdocksTrafficWithRightIdsCrcsRatesAndFields) {
  const std::string node_dir = std::string(VDOCK_SOURCE_DIR) + "/tests/mavlink";
  ASSERT_TRUE(std::filesystem::exists(node_dir + "/node_modules/node-mavlink/package.json"))
      << "node-mavlink is not installed in tests/mavlink/node_modules: run scripts/setup.sh "
         "(npm ci there); this check must not pass without it";
  const auto dir = vdock::testing::scratchDir();
  const int port = freeUdpPort();
  Background sim(simVehicle(port, dir / "sim", 20));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let it bind its port
  const std::string capture = (dir / "capture.txt").string();
  // 4 s against the stand-in: connect, ALT_HOLD, arm, stream, neutral, disarm.
  const CliRun dock = vdock("dock --scenario " + kScenario +
                                " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port) +
                                " --render-from-vehicle-pose --arm --fps 15 --duration 4 --out " +
                                (dir / "dock").string() + " --mavlink-capture " + capture,
                            dir);
  sim.wait(10);
  ASSERT_EQ(dock.exit_code, 0) << dock.err << dock.out;
  const CliRun node = vdock::testing::CliRun{
      WEXITSTATUS(std::system(("node " + node_dir + "/check_capture.js " + capture +
                               " --expect-arm > " + (dir / "node.txt").string() + " 2>&1")
                                  .c_str())),
      slurp(dir / "node.txt"), ""};
  EXPECT_EQ(node.exit_code, 0) << node.out;
  const auto j = nlohmann::json::parse(node.out.substr(0, node.out.find('\n')));
  EXPECT_EQ(j["failures"].size(), 0u) << node.out;
  EXPECT_GE(j["heartbeats"].get<int>(), 4);
  EXPECT_GE(j["manual_control_rate_hz"].get<double>(), 15.0);
  EXPECT_GT(j["manual_control_non_neutral"].get<int>(), 0) << "the controller never commanded";
}

TEST(MavlinkEndToEnd, NodeCheckRejectsACorruptCapture) {
  const std::string node_dir = std::string(VDOCK_SOURCE_DIR) + "/tests/mavlink";
  ASSERT_TRUE(std::filesystem::exists(node_dir + "/node_modules/node-mavlink/package.json"));
  const auto dir = vdock::testing::scratchDir();
  // One good HEARTBEAT from 255/190 (tests/mavlink/vectors.txt) and the same with a flipped bit.
  std::ofstream(dir / "bad.txt") << "0.0 fd09000000ffbe0000000000000006080004033d48\n"
                                    "1.0 fd09000001ffbe0000000000000006080004033d49\n";
  const int rc = WEXITSTATUS(
      std::system(("node " + node_dir + "/check_capture.js " + (dir / "bad.txt").string() + " > " +
                   (dir / "node.txt").string() + " 2>&1")
                      .c_str()));
  EXPECT_NE(rc, 0) << slurp(dir / "node.txt");
}

TEST(MavlinkEndToEnd, CtrlCSendsNeutralThenDisarmsWhatVdockArmed) {
  const auto dir = vdock::testing::scratchDir();
  const int port = freeUdpPort();
  Background sim(simVehicle(port, dir / "sim", 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string capture = (dir / "capture.txt").string();
  Background dock(std::string(VDOCK_BINARY) + " dock --scenario " + kScenario +
                  " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port) +
                  " --render-from-vehicle-pose --arm --fps 15 --duration 60 --out " +
                  (dir / "dock").string() + " --mavlink-capture " + capture + " > " +
                  (dir / "dock.txt").string() + " 2>&1");
  // Interrupt one second into the loop (it prints "docking:" once connected and armed).
  for (int i = 0; i < 200 && slurp(dir / "dock.txt").find("docking:") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  dock.signal(SIGINT);
  EXPECT_EQ(dock.wait(10), 0) << slurp(dir / "dock.txt");
  EXPECT_EQ(sim.wait(10), 0) << "sim-vehicle did not see the disarm: " << slurp(dir / "sim.txt");
  const auto d = nlohmann::json::parse(slurp(dir / "dock" / "summary.json"));
  EXPECT_EQ(d["end"], "interrupted");
  EXPECT_TRUE(d["disarmed_at_end"].get<bool>());
  const auto s = nlohmann::json::parse(slurp(dir / "sim" / "summary.json"));
  EXPECT_TRUE(s["armed_ever"].get<bool>());
  EXPECT_FALSE(s["armed_at_end"].get<bool>());
  // Neutral first, then the disarm, as decoded by node-mavlink (when it is installed; the
  // traffic test above fails loudly when it is not).
  const std::string node_dir = std::string(VDOCK_SOURCE_DIR) + "/tests/mavlink";
  if (std::filesystem::exists(node_dir + "/node_modules/node-mavlink/package.json")) {
    const int rc =
        WEXITSTATUS(std::system(("node " + node_dir + "/check_capture.js " + capture +
                                 " --expect-arm > " + (dir / "node.txt").string() + " 2>&1")
                                    .c_str()));
    EXPECT_EQ(rc, 0) << slurp(dir / "node.txt");
  }
}

TEST(MavlinkEndToEnd, LostVehicleStopsTheDockWithNeutralAndStatusThree) {
  const auto dir = vdock::testing::scratchDir();
  const int port = freeUdpPort();
  // The stand-in lives 4 s; the dock would run 30 s: it must notice the silence and stop.
  Background sim(simVehicle(port, dir / "sim", 4));
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun dock = vdock("dock --scenario " + kScenario +
                                " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port) +
                                " --render-from-vehicle-pose --fps 15 --duration 30 "
                                "--vehicle-timeout 1.5 --out " +
                                (dir / "dock").string(),
                            dir);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim.wait(5);
  EXPECT_EQ(dock.exit_code, 3) << dock.err << dock.out;
  EXPECT_NE(dock.err.find("heartbeat lost"), std::string::npos) << dock.err;
  EXPECT_LT(wall, 12.0);
  const auto d = nlohmann::json::parse(slurp(dir / "dock" / "summary.json"));
  EXPECT_EQ(d["end"], "vehicle_lost");
}

TEST(MavlinkEndToEnd, SimVehicleStreamsItsRenderedCamerasOverGstreamerUdp) {
  const auto dir = vdock::testing::scratchDir();
  const int mav_port = freeUdpPort();
  const int video_port = freeUdpPort();
  // A GStreamer receiver for the left stream: each JPEG frame into a file.
  Background receiver(
      "timeout 6 gst-launch-1.0 -q udpsrc port=" + std::to_string(video_port) +
      " caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=JPEG,payload=26\" ! "
      "rtpjpegdepay ! multifilesink location=" +
      (dir / "left_%03d.jpg").string() + " > " + (dir / "gst.txt").string() + " 2>&1");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  Background sim(
      simVehicle(mav_port, dir / "sim", 3, "--video-udp 127.0.0.1:" + std::to_string(video_port)));
  EXPECT_EQ(sim.wait(15), 0) << slurp(dir / "sim.txt");
  receiver.wait(10);
  int frames = 0;
  cv::Mat first;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".jpg") {
      ++frames;
      if (first.empty()) first = cv::imread(e.path().string());
    }
  // 3 s at the scenario's 15 Hz; the receiver may start late or drop a few.
  EXPECT_GE(frames, 20) << slurp(dir / "gst.txt") << slurp(dir / "sim.txt");
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.cols, 640);  // the builtin rig
  EXPECT_EQ(first.rows, 480);
}

// The end-to-end form: sim-vehicle streams its rendered cameras over GStreamer UDP
// (RTP/JPEG, left on P, right on P + 1) and the dock process reads them as gst: inputs,
// paired by arrival time, while it drives the stand-in over MAVLink.
TEST(MavlinkEndToEnd, DockProcessDocksOnTheCamerasSimVehicleStreams) {
  const auto dir = vdock::testing::scratchDir();
  const int port = freeUdpPort();
  const int video_port = freeUdpPort();
  const auto gst = [](int p) {
    return "'gst:udpsrc port=" + std::to_string(p) +
           " caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=JPEG,"
           "payload=26\" ! rtpjpegdepay ! jpegdec ! videoconvert ! video/x-raw,format=BGR ! "
           "appsink drop=true max-buffers=2 sync=false'";
  };
  Background sim(
      simVehicle(port, dir / "sim", 45, "--video-udp 127.0.0.1:" + std::to_string(video_port)));
  const CliRun dock = vdock("dock --scenario " + kScenario +
                                " --vehicle mavlink:udpout:127.0.0.1:" + std::to_string(port) +
                                " --left " + gst(video_port) + " --right " + gst(video_port + 1) +
                                " --arm --fps 15 --duration 35 --out " + (dir / "dock").string(),
                            dir);
  const int sim_exit = sim.wait(15);
  ASSERT_EQ(dock.exit_code, 0) << dock.err << dock.out;
  ASSERT_EQ(sim_exit, 0) << slurp(dir / "sim.txt");
  const auto d = nlohmann::json::parse(slurp(dir / "dock" / "summary.json"));
  const auto s = nlohmann::json::parse(slurp(dir / "sim" / "summary.json"));
  EXPECT_EQ(d["end"], "docked") << dock.out;
  // Judged by the simulator's truth.
  EXPECT_TRUE(s["docked"].get<bool>()) << s.dump() << dock.out;
  EXPECT_FALSE(s["armed_at_end"].get<bool>());
  EXPECT_EQ(s["manual_control_ignored"], 0);
}

TEST(MavlinkEndToEnd, BadVehicleUrlIsOneLineNamingTheOption) {
  const auto dir = vdock::testing::scratchDir();
  const CliRun r = vdock("dock --scenario " + kScenario +
                             " --vehicle mavlink:udpout:127.0.0.1 --render-from-vehicle-pose "
                             "--out " +
                             (dir / "out").string(),
                         dir);
  vdock::testing::expectOneLineError(r, "--vehicle");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  const CliRun r2 =
      vdock("dock --scenario " + kScenario + " --vehicle tcp:1.2.3.4:5 --left a.png --out " +
                (dir / "out").string(),
            dir);
  vdock::testing::expectOneLineError(r2, "--vehicle");
  const CliRun r3 =
      vdock("dock --scenario " + kScenario + " --left L.png --out " + (dir / "o").string(), dir);
  vdock::testing::expectOneLineError(r3, "--left");
}

}  // namespace
