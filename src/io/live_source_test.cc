// Live inputs: a GStreamer pipeline fed by a real H.264/RTP stream on localhost, a stream
// that goes silent and comes back, pairing by arrival time, side-by-side splitting.

#include "io/live_source.h"

#include <chrono>
#include <cmath>
#include <deque>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/testing.h"
#include "io/stereo_source.h"
#include "support/h264_rtp_sender.h"

namespace vdock {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A gradient with a bright square whose position encodes the frame number.
std::vector<cv::Mat> testFrames() {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat f(240, 320, CV_8UC3, cv::Scalar(40, 60, 80));
    f(cv::Rect(40 + 60 * i, 80, 40, 40)).setTo(cv::Scalar(250, 250, 250));
    frames.push_back(f);
  }
  return frames;
}

TEST(LiveSource, H264RtpStreamIsReceivedThroughAGstPipelineWithArrivalTimes) {
  const int port = testing::freeUdpPort();
  ASSERT_GT(port, 0);
  LiveSourceOptions opt;
  opt.frame_timeout_s = 1.0;
  auto src = openLiveSource("gst:" + testing::h264RtpReceivePipeline(port), "--left", opt);
  testing::H264RtpSender sender(port, testFrames(), 25);
  ASSERT_TRUE(sender.ok()) << "GStreamer x264enc/rtph264pay/udpsink missing (scripts/setup.sh)";
  const auto start = Clock::now();
  int received = 0;
  double last_t = -1;
  SourceFrame f;
  while (received < 15 && secondsSince(start) < 8) {
    ASSERT_TRUE(src->next(&f));
    if (f.missing) continue;
    ++received;
    EXPECT_EQ(f.bgr.size(), cv::Size(320, 240));
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_GT(f.time_s, last_t);
    last_t = f.time_s;
    // The bright square is where one of the four frames put it (H.264 keeps it bright).
    int bright_cells = 0;
    for (int i = 0; i < 4; ++i) bright_cells += f.bgr.at<cv::Vec3b>(100, 60 + 60 * i)[1] > 200;
    EXPECT_EQ(bright_cells, 1);
  }
  EXPECT_EQ(received, 15) << "sent " << sender.sent();
}

TEST(LiveSource, SilentStreamGivesMissingFramesWithinTheTimeoutThenRecovers) {
  const int port = testing::freeUdpPort();
  ASSERT_GT(port, 0);
  LiveSourceOptions opt;
  opt.frame_timeout_s = 0.3;
  auto src = openLiveSource("gst:" + testing::h264RtpReceivePipeline(port), "--left", opt);
  SourceFrame f;
  // Nothing sent yet: OpenCV's open itself blocks until a first frame; next() does not.
  for (int i = 0; i < 3; ++i) {
    const auto t = Clock::now();
    ASSERT_TRUE(src->next(&f));
    EXPECT_LT(secondsSince(t),
              2.0);  // the timeout plus room for a loaded machine; a block never ends
    EXPECT_TRUE(f.missing);
    EXPECT_EQ(f.missing_reason.rfind("no frame for", 0), 0u) << f.missing_reason;
  }
  int got = 0;
  {
    testing::H264RtpSender sender(port, testFrames(), 25);
    ASSERT_TRUE(sender.ok());
    const auto start = Clock::now();
    while (got < 5 && secondsSince(start) < 6) {
      ASSERT_TRUE(src->next(&f));
      got += !f.missing;
    }
  }
  EXPECT_EQ(got, 5);
  // The sender is gone: missing frames again, promptly (a few may still be in flight).
  int missing = 0;
  const auto start = Clock::now();
  while (missing < 3 && secondsSince(start) < 4) {
    ASSERT_TRUE(src->next(&f));
    missing += f.missing;
  }
  EXPECT_EQ(missing, 3);
  // And back: a new sender (a new encoder, a new stream) is picked up.
  testing::H264RtpSender again(port, testFrames(), 25);
  got = 0;
  const auto restart = Clock::now();
  while (got < 3 && secondsSince(restart) < 6) {
    ASSERT_TRUE(src->next(&f));
    got += !f.missing;
  }
  EXPECT_EQ(got, 3);
}

TEST(LiveSource, DeadStreamThrowsAfterDeadAfterSeconds) {
  const int port = testing::freeUdpPort();
  LiveSourceOptions opt;
  opt.frame_timeout_s = 0.2;
  opt.dead_after_s = 0.7;
  auto src = openLiveSource("gst:" + testing::h264RtpReceivePipeline(port), "--left", opt);
  const auto start = Clock::now();
  SourceFrame f;
  try {
    for (int i = 0; i < 50; ++i) src->next(&f);
    FAIL() << "no DeviceError";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("stream dead"), std::string::npos) << e.what();
  }
  EXPECT_GT(secondsSince(start), 0.6);
  EXPECT_LT(secondsSince(start), 5.0);  // dead_after_s plus room for a loaded machine
}

TEST(LiveSource, BadSpecsAndPipelinesFailWithTheOption) {
  EXPECT_THROW(openLiveSource("camera:", "--left"), InputError);
  EXPECT_THROW(openLiveSource("gst:", "--left"), InputError);
  EXPECT_THROW(openLiveSource("gst:videotestsrc ! fakesink", "--left"), InputError);
  LiveSourceOptions bad;
  bad.frame_timeout_s = 0;
  EXPECT_THROW(openLiveSource("camera:0", "--left", bad), InputError);
  // A pipeline OpenCV refuses at once (a syntax error): InputError at the first next().
  auto src = openLiveSource("gst:videotestsrc ! ! appsink", "--right");
  SourceFrame f;
  try {
    for (int i = 0; i < 10; ++i) src->next(&f);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--right"), std::string::npos) << e.what();
  }
}

TEST(LiveSource, LocalTestPipelineStreamsUntilItsEnd) {
  auto src = openLiveSource(
      "gst:videotestsrc num-buffers=6 ! video/x-raw,width=64,height=48 ! videoconvert ! "
      "video/x-raw,format=BGR ! appsink sync=false max-buffers=10",
      "--left");
  SourceFrame f;
  int frames = 0;
  const auto start = Clock::now();
  while (src->next(&f) && secondsSince(start) < 5) frames += !f.missing;
  EXPECT_GE(frames, 1);  // newest-frame semantics: a fast producer may replace some
  EXPECT_LE(frames, 6);
}

// A scripted source: frames with given arrival times (NaN = missing).
class ScriptedSource : public ImageSource {
 public:
  explicit ScriptedSource(std::deque<double> times) : times_(std::move(times)) {}
  bool next(SourceFrame* f) override {
    if (times_.empty()) return false;
    const double t = times_.front();
    times_.pop_front();
    f->missing = std::isnan(t);
    f->missing_reason = f->missing ? "no frame for 0.50 s" : "";
    f->bgr = f->missing ? cv::Mat() : cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(t));
    f->time_s = t;
    return true;
  }
  std::string describe() const override { return "scripted"; }

 private:
  std::deque<double> times_;
};

TEST(StereoSource, LivePairsAreMatchedByArrivalTimeWithinTheSkew) {
  StereoSourceOptions opt;
  opt.max_skew_s = 0.030;
  const double nan = std::nan("");
  // Pair 0: 10 ms apart, kept. Pair 1: right 100 ms late; the left's next frame (at
  // 1.095) is 5 ms from it, kept. Pair 2: 60 ms apart and the right's next frame is later
  // still: missing. Pair 3: the left is missing.
  auto stereo = pairStereoSources(
      std::make_unique<ScriptedSource>(std::deque<double>{0.000, 1.000, 1.095, 2.000, nan}),
      std::make_unique<ScriptedSource>(std::deque<double>{0.010, 1.100, 1.940, 1.9, 3.0}), true,
      opt);
  StereoFrame f;
  ASSERT_TRUE(stereo->next(&f));
  EXPECT_FALSE(f.missing);
  EXPECT_NEAR(f.skew_s, -0.010, 1e-9);
  ASSERT_TRUE(stereo->next(&f));
  EXPECT_FALSE(f.missing) << f.missing_reason;
  EXPECT_NEAR(f.skew_s, -0.005, 1e-9);
  ASSERT_TRUE(stereo->next(&f));
  EXPECT_TRUE(f.missing);
  EXPECT_EQ(f.missing_reason, "left/right frames 100.0 ms apart > 30.0 ms");
  ASSERT_TRUE(stereo->next(&f));
  EXPECT_TRUE(f.missing);
  EXPECT_EQ(f.missing_reason, "left: no frame for 0.50 s");
  EXPECT_FALSE(stereo->next(&f));
}

TEST(StereoSource, SideBySideFramesAreSplitAtHalfWidth) {
  const auto dir = testing::scratchDir();
  cv::Mat sbs(10, 8, CV_8UC3, cv::Scalar(10, 10, 10));
  sbs(cv::Rect(4, 0, 4, 10)).setTo(cv::Scalar(200, 200, 200));
  cv::imwrite((dir / "sbs.png").string(), sbs);
  auto stereo = openSideBySideSource((dir / "sbs.png").string(), {});
  StereoFrame f;
  ASSERT_TRUE(stereo->next(&f));
  EXPECT_FALSE(f.missing);
  EXPECT_EQ(f.left.bgr.size(), cv::Size(4, 10));
  EXPECT_EQ(f.left.bgr.at<cv::Vec3b>(5, 3)[0], 10);
  EXPECT_EQ(f.right.bgr.at<cv::Vec3b>(5, 0)[0], 200);
  EXPECT_FALSE(stereo->next(&f));
  cv::imwrite((dir / "odd.png").string(), cv::Mat(10, 7, CV_8UC3, cv::Scalar::all(0)));
  auto odd = openSideBySideSource((dir / "odd.png").string(), {});
  EXPECT_THROW(odd->next(&f), InputError);
  EXPECT_THROW(openStereoSource("camera:0", (dir / "sbs.png").string(), {}), InputError);
}

}  // namespace
}  // namespace vdock
