#pragma once
// For the live-input tests: streams images as H.264 over RTP/UDP to localhost through a
// real GStreamer pipeline (appsrc ! x264enc ! rtph264pay ! udpsink, via cv::VideoWriter with
// CAP_GSTREAMER), as a BlueROV2 sends its camera on port 5600; and the pipeline text that
// receives it with vdock's gst: input.

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace vdock::testing {

// A UDP port on 127.0.0.1 that was free a moment ago (bound to port 0, then released).
inline int freeUdpPort() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (fd >= 0) close(fd);
    return -1;
  }
  close(fd);
  return ntohs(a.sin_port);
}

// The receiving side, for vdock's gst: input (without the "gst:" prefix).
inline std::string h264RtpReceivePipeline(int port) {
  return "udpsrc port=" + std::to_string(port) +
         " caps=\"application/x-rtp,media=video,encoding-name=H264,payload=96,clock-rate=90000\""
         " ! rtph264depay ! avdec_h264 ! videoconvert ! video/x-raw,format=BGR"
         " ! appsink drop=true max-buffers=2 sync=false";
}

// Sends each stream's frames in turn (cycling) at `fps` until stop() or `max_frames` sent;
// one thread writes every stream's frame of a tick back to back, so that several streams
// (a stereo pair on two ports) leave within a few ms of each other.
class H264RtpSender {
 public:
  struct Stream {
    int port;
    std::vector<cv::Mat> frames;
  };

  H264RtpSender(int port, std::vector<cv::Mat> frames, double fps, int max_frames = 1 << 30)
      : H264RtpSender(std::vector<Stream>{{port, std::move(frames)}}, fps, max_frames) {}

  H264RtpSender(std::vector<Stream> streams, double fps, int max_frames = 1 << 30)
      : streams_(std::move(streams)), writers_(streams_.size()) {
    for (size_t k = 0; k < streams_.size(); ++k) {
      const std::string pipeline =
          "appsrc ! videoconvert ! video/x-raw,format=I420 ! x264enc tune=zerolatency "
          "speed-preset=ultrafast key-int-max=5 bitrate=6000 ! rtph264pay config-interval=1 "
          "pt=96 ! udpsink host=127.0.0.1 port=" +
          std::to_string(streams_[k].port) + " sync=false";
      writers_[k].open(pipeline, cv::CAP_GSTREAMER, 0, fps, streams_[k].frames.at(0).size(), true);
      if (!writers_[k].isOpened()) return;
    }
    ok_ = true;
    thread_ = std::thread([this, fps, max_frames] {
      const auto period = std::chrono::duration<double>(1.0 / fps);
      auto next = std::chrono::steady_clock::now();
      for (int i = 0; i < max_frames && !stop_; ++i) {
        for (size_t k = 0; k < streams_.size(); ++k)
          writers_[k].write(streams_[k].frames[i % streams_[k].frames.size()]);
        ++sent_;
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
        std::this_thread::sleep_until(next);
      }
    });
  }
  ~H264RtpSender() { stop(); }
  bool ok() const { return ok_; }
  int sent() const { return sent_; }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    for (auto& w : writers_) w.release();
  }

 private:
  std::vector<Stream> streams_;
  std::vector<cv::VideoWriter> writers_;
  bool ok_ = false;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> sent_{0};
};

}  // namespace vdock::testing
