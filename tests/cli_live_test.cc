// `vdock estimate` on live inputs: the example pair streamed as H.264 over RTP/UDP on
// localhost through a real GStreamer pipeline (as a BlueROV2 sends its camera), received by
// vdock's gst: input; side by side on one stream, and as two streams paired by arrival time;
// a silent stream gives missing frames, never a hang.

#include <chrono>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/testing.h"
#include "support/cli_run.h"
#include "support/h264_rtp_sender.h"

namespace {

using vdock::testing::CliRun;
using vdock::testing::expectOneLineError;
using vdock::testing::slurp;
using vdock::testing::vdock;

const std::string kExample = std::string(VDOCK_SOURCE_DIR) + "/data/example";

std::string gstArg(int port) {
  return "'gst:" + vdock::testing::h264RtpReceivePipeline(port) + "'";
}

std::string estimateArgs() {
  return "estimate --calib " + kExample + "/stereo.yaml --marker " + kExample + "/marker.json";
}

struct StreamScore {
  int lines = 0, received = 0, detected = 0, within_10mm = 0;
};

StreamScore score(const std::string& out) {
  const auto truth = nlohmann::json::parse(slurp(kExample + "/truth.json"));
  StreamScore s;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    ++s.lines;
    if (j["missing"].get<bool>()) continue;
    ++s.received;
    if (!j["detected"].get<bool>()) continue;
    ++s.detected;
    double err2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = j["position_mm"][i].get<double>() -
                       truth["T_left_marker"]["position_mm"][i].get<double>();
      err2 += d * d;
    }
    s.within_10mm += err2 < 100;
  }
  std::printf("%d lines, %d received, %d detected, %d within 10 mm of the truth\n", s.lines,
              s.received, s.detected, s.within_10mm);
  return s;
}

TEST(CliLive, EstimatesFromASideBySideH264RtpStream) {
  const auto dir = vdock::testing::scratchDir();
  const cv::Mat L = cv::imread(kExample + "/L.png"), R = cv::imread(kExample + "/R.png");
  cv::Mat sbs;
  cv::hconcat(L, R, sbs);
  const int port = vdock::testing::freeUdpPort();
  ASSERT_GT(port, 0);
  vdock::testing::H264RtpSender sender(port, {sbs}, 10, 200);  // 20 s at most
  ASSERT_TRUE(sender.ok()) << "GStreamer x264enc/rtph264pay/udpsink missing (scripts/setup.sh)";
  const auto start = std::chrono::steady_clock::now();
  const CliRun r = vdock(estimateArgs() + " --sbs " + gstArg(port) +
                             " --max-frames 12 --frame-timeout-s 1 --dead-after-s 5",
                         dir);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StreamScore s = score(r.out);
  EXPECT_EQ(s.lines, 12);
  EXPECT_GE(s.received, 8) << r.out;
  EXPECT_GE(s.within_10mm, s.received - 1) << r.out;  // H.264 artefacts allowed, not misses
  EXPECT_LT(wall, 15);
}

TEST(CliLive, EstimatesFromTwoStreamsPairedByArrivalTime) {
  const auto dir = vdock::testing::scratchDir();
  const int port_l = vdock::testing::freeUdpPort(), port_r = vdock::testing::freeUdpPort();
  ASSERT_GT(port_l, 0);
  ASSERT_NE(port_l, port_r);
  // One sender thread writes the left and the right frame of each tick back to back, as a
  // synchronised stereo camera would: they arrive a few ms apart, within the default 30 ms.
  vdock::testing::H264RtpSender sender(
      {{port_l, {cv::imread(kExample + "/L.png")}}, {port_r, {cv::imread(kExample + "/R.png")}}},
      10, 200);
  ASSERT_TRUE(sender.ok());
  const CliRun r = vdock(estimateArgs() + " --left " + gstArg(port_l) + " --right " +
                             gstArg(port_r) + " --max-frames 12 --dead-after-s 5",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StreamScore s = score(r.out);
  EXPECT_EQ(s.lines, 12);
  EXPECT_GE(s.received, 6) << r.out;
  EXPECT_GE(s.within_10mm, s.received - 1) << r.out;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (!j["missing"].get<bool>()) {
      EXPECT_LE(std::abs(j["skew_ms"].get<double>()), 30.0);
    }
  }
}

TEST(CliLive, SilentStreamGivesMissingFramesThenStreamDeadNeverAHang) {
  const auto dir = vdock::testing::scratchDir();
  const int port = vdock::testing::freeUdpPort();
  auto start = std::chrono::steady_clock::now();
  const CliRun r = vdock(
      estimateArgs() + " --sbs " + gstArg(port) + " --max-frames 3 --frame-timeout-s 0.3", dir);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const StreamScore s = score(r.out);
  EXPECT_EQ(s.lines, 3);
  EXPECT_EQ(s.received, 0);
  EXPECT_NE(r.out.find("\"missing_reason\":\"no frame for"), std::string::npos) << r.out;
  // Not a speed test: a hang would never end; 20 s leaves room for a loaded sanitizer run
  // (a vdock start-up alone takes seconds there).
  EXPECT_LT(wall, 20);

  start = std::chrono::steady_clock::now();
  const CliRun dead = vdock(
      estimateArgs() + " --sbs " + gstArg(port) + " --frame-timeout-s 0.2 --dead-after-s 0.8", dir);
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(dead.exit_code, 3);  // a device error
  EXPECT_NE(dead.err.find("stream dead"), std::string::npos) << dead.err;
  EXPECT_EQ(std::count(dead.err.begin(), dead.err.end(), '\n'), 1) << dead.err;
  EXPECT_LT(wall, 20);
}

TEST(CliLive, BadLiveOptionsAreOneLine) {
  const auto dir = vdock::testing::scratchDir();
  expectOneLineError(
      vdock(estimateArgs() + " --sbs " + kExample + "/L.png --left " + kExample + "/L.png", dir),
      "--sbs");
  expectOneLineError(vdock(estimateArgs() + " --left " + kExample + "/L.png", dir), "--right");
  expectOneLineError(vdock(estimateArgs() + " --left camera:0 --right " + kExample + "/R.png", dir),
                     "--right");
  expectOneLineError(
      vdock(estimateArgs() + " --left 'gst:videotestsrc ! fakesink' --right 'gst:x ! appsink'",
            dir),
      "appsink");
  expectOneLineError(vdock(estimateArgs() + " --sbs " + kExample + "/L.png --max-skew-ms 0", dir),
                     "--max-skew-ms");
}

}  // namespace
