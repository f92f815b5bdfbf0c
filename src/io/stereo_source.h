#pragma once
// Stereo frames from two sources (left, right) or from one side-by-side stereo camera.
//
// Pairing:
// - two live sources (camera:N, gst:PIPELINE; io/live_source.h): each next() takes the
//   newest frame of each; when their arrival times differ by more than `max_skew_s`, the
//   older side is read once more (its next frame, within the frame timeout) and the pair
//   re-checked; a pair still too far apart is a missing pair, reason "left/right frames
//   X ms apart > Y ms". The arrival times are the steady clock at the reader threads, the
//   one clock both streams share (GStreamer's own PTS are per pipeline);
// - files, sequences and videos: frame i with frame i (the sources' own order);
// - side by side ("sbs", one source whose frames are left | right): every frame split at
//   half its width (an odd width throws InputError naming the source); skew 0.
// A missing frame on either side (a gap in a sequence, a late or dead stream) is a missing
// pair whose reason names the side. Dropped frames (newer frames replaced older ones before
// they were taken) are counted per pair. next() returns false when either source ends.

#include <memory>
#include <string>

#include "io/image_source.h"
#include "io/live_source.h"

namespace vdock {

struct StereoSourceOptions {
  // Largest difference of arrival times for a live pair (s), > 0. 30 ms: unsynchronised
  // cameras at 30 fps are 0-33 ms apart; at the seeds' 0.2 m/s approach 30 ms is 6 mm.
  double max_skew_s = 0.030;
  LiveSourceOptions live;

  // "" when valid, else "field: what is wrong".
  std::string validate() const;
};

struct StereoFrame {
  SourceFrame left, right;
  bool missing = false;
  std::string missing_reason;
  // Live pairs: left arrival time minus right (s); 0 side by side; NaN for files.
  double skew_s = std::numeric_limits<double>::quiet_NaN();
  int dropped = 0;  // frames replaced before they were taken, both sides
  int index = 0;    // pair number from 0
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  virtual bool next(StereoFrame* frame) = 0;
  virtual std::string describe() const = 0;
  // Pairs in the source when known (files), else -1.
  virtual int frameCount() const { return -1; }
};

// Left and right from two specs (any of openImageSource's kinds); `left_option` and
// `right_option` name them in errors.
std::unique_ptr<StereoSource> openStereoSource(const std::string& left, const std::string& right,
                                               const StereoSourceOptions& options,
                                               const std::string& left_option = "--left",
                                               const std::string& right_option = "--right");

// Pairs two opened sources: by arrival time (`by_time`, live sources) or by order.
std::unique_ptr<StereoSource> pairStereoSources(std::unique_ptr<ImageSource> left,
                                                std::unique_ptr<ImageSource> right, bool by_time,
                                                const StereoSourceOptions& options);

// One side-by-side source (any of openImageSource's kinds): left half | right half.
std::unique_ptr<StereoSource> openSideBySideSource(const std::string& spec,
                                                   const StereoSourceOptions& options,
                                                   const std::string& option = "--sbs");

}  // namespace vdock
