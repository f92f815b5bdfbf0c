#include "io/live_source.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include <opencv2/videoio.hpp>

#include "core/error.h"

namespace vdock {

namespace {

using SteadyClock = std::chrono::steady_clock;

double steadySeconds(SteadyClock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// What the reader thread and the consumer share. The thread holds its own reference, so a
// detached reader keeps it (and the capture) alive for as long as it is blocked.
struct LiveReaderState {
  std::mutex mutex;
  std::condition_variable changed;
  // Written by the reader under the mutex:
  cv::Mat newest;
  SteadyClock::time_point newest_time;
  long sequence = 0;  // frames received
  int replaced = 0;   // frames overwritten before the consumer took them
  bool open_failed = false;
  bool ended = false;  // a GStreamer pipeline ended (EOS or error)
  bool reader_done = false;
  // Written by the consumer:
  bool stop = false;
};

void readFrames(std::shared_ptr<LiveReaderState> s, std::string spec, bool camera, int device) {
  cv::VideoCapture cap;
  const bool opened = camera ? cap.open(device) : cap.open(spec.substr(4), cv::CAP_GSTREAMER);
  {
    std::lock_guard<std::mutex> lock(s->mutex);
    if (!opened) s->open_failed = true;
  }
  s->changed.notify_all();
  int failures_in_a_row = 0;
  while (opened) {
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      if (s->stop) break;
    }
    cv::Mat img;
    const bool ok = cap.read(img) && !img.empty();
    const auto now = SteadyClock::now();
    if (!ok) {
      // A GStreamer pipeline's appsink returns no sample only at its end; a V4L2 read that
      // fails (select() timeout, an unplugged device) is retried.
      if (!camera) {
        std::lock_guard<std::mutex> lock(s->mutex);
        s->ended = true;
        break;
      }
      if (++failures_in_a_row > 3) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    failures_in_a_row = 0;
    cv::Mat bgr = toBgr8(img);
    {
      std::lock_guard<std::mutex> lock(s->mutex);
      if (!s->newest.empty()) ++s->replaced;
      s->newest = bgr.empty() ? img.clone() : bgr;
      s->newest_time = now;
      ++s->sequence;
    }
    s->changed.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(s->mutex);
    s->reader_done = true;
  }
  s->changed.notify_all();
}

class LiveCaptureSource : public ImageSource {
 public:
  LiveCaptureSource(std::string spec, std::string option, bool camera, int device,
                    const LiveSourceOptions& options)
      : spec_(std::move(spec)),
        option_(std::move(option)),
        options_(options),
        state_(std::make_shared<LiveReaderState>()),
        last_frame_(SteadyClock::now()) {
    reader_ = std::thread(readFrames, state_, spec_, camera, device);
  }

  ~LiveCaptureSource() override {
    std::unique_lock<std::mutex> lock(state_->mutex);
    state_->stop = true;
    const bool done = state_->changed.wait_for(lock, std::chrono::milliseconds(500),
                                               [&] { return state_->reader_done; });
    lock.unlock();
    if (done)
      reader_.join();
    else
      reader_.detach();  // blocked in OpenCV's open or read: see the header
  }

  bool next(SourceFrame* f) override {
    const auto deadline =
        SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                 std::chrono::duration<double>(options_.frame_timeout_s));
    std::unique_lock<std::mutex> lock(state_->mutex);
    state_->changed.wait_until(lock, deadline, [&] {
      return state_->sequence > taken_ || state_->open_failed || state_->ended;
    });
    if (state_->open_failed)
      throw InputError(
          option_, "",
          "cannot open " +
              std::string(spec_.rfind("gst:", 0) == 0 ? "GStreamer pipeline '" : "camera '") +
              spec_ + "'");
    f->index = index_++;
    f->name = spec_ + " frame " + std::to_string(f->index);
    if (state_->sequence > taken_) {
      f->bgr = state_->newest;
      state_->newest = cv::Mat();
      f->time_s = steadySeconds(state_->newest_time);
      f->dropped_before = state_->replaced;
      state_->replaced = 0;
      taken_ = state_->sequence;
      last_frame_ = state_->newest_time;
      f->missing = f->bgr.channels() != 3 || f->bgr.depth() != CV_8U;
      f->missing_reason = f->missing ? "unsupported pixel format" : "";
      if (f->missing) f->bgr.release();
      return true;
    }
    if (state_->ended) return false;
    const double silent_s = std::chrono::duration<double>(SteadyClock::now() - last_frame_).count();
    if (options_.dead_after_s > 0 && silent_s >= options_.dead_after_s) {
      char what[256];
      std::snprintf(what, sizeof what, "%s: stream dead (no frame for %.1f s)", spec_.c_str(),
                    silent_s);
      throw DeviceError(what);
    }
    char why[96];
    std::snprintf(why, sizeof why, "no frame for %.2f s", silent_s);
    f->bgr.release();
    f->missing = true;
    f->missing_reason = why;
    f->time_s = std::numeric_limits<double>::quiet_NaN();
    f->dropped_before = 0;
    return true;
  }

  std::string describe() const override { return spec_; }

 private:
  std::string spec_, option_;
  LiveSourceOptions options_;
  std::shared_ptr<LiveReaderState> state_;
  std::thread reader_;
  long taken_ = 0;
  int index_ = 0;
  SteadyClock::time_point last_frame_;
};

}  // namespace

std::string LiveSourceOptions::validate() const {
  if (!(frame_timeout_s > 0 && frame_timeout_s <= 60))
    return "frame_timeout_s: expected a wait in (0, 60] s";
  if (!(dead_after_s >= 0 && std::isfinite(dead_after_s)))
    return "dead_after_s: expected >= 0 s (0 = never)";
  return "";
}

bool isLiveSourceSpec(const std::string& spec) {
  return spec.rfind("camera:", 0) == 0 || spec.rfind("gst:", 0) == 0;
}

std::unique_ptr<ImageSource> openLiveSource(const std::string& spec, const std::string& option,
                                            const LiveSourceOptions& options) {
  throwIfInvalid(options.validate(), option);
  if (spec.rfind("camera:", 0) == 0) {
    const std::string id = spec.substr(7);
    if (id.empty() || id.size() > 4 || id.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(option, "", "expected camera:N with N a device number, got '" + spec + "'");
    return std::make_unique<LiveCaptureSource>(spec, option, true, std::stoi(id), options);
  }
  if (spec.rfind("gst:", 0) == 0) {
    const std::string pipeline = spec.substr(4);
    if (pipeline.find_first_not_of(" \t") == std::string::npos)
      throw InputError(option, "", "empty GStreamer pipeline after 'gst:'");
    if (pipeline.find("appsink") == std::string::npos)
      throw InputError(option, "",
                       "the GStreamer pipeline must end in appsink (e.g. '... ! videoconvert ! "
                       "video/x-raw,format=BGR ! appsink drop=true max-buffers=2 sync=false')");
    return std::make_unique<LiveCaptureSource>(spec, option, false, 0, options);
  }
  throw InputError(option, "", "not a live source (camera:N or gst:PIPELINE): '" + spec + "'");
}

}  // namespace vdock
