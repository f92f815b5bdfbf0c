#pragma once
// Where frames come from: one image file, an image sequence (printf pattern such as
// L_%04d.png), a video file, or a live source: a camera ("camera:N" for /dev/videoN) or a
// GStreamer pipeline ("gst:PIPELINE"), both io/live_source.h. All give 8-bit BGR frames
// through the same interface.
//
// Defined behaviour for normal failures:
// - a sequence with a gap (L_0005.png missing between L_0004 and L_0006) yields a
//   frame with `missing = true` for the gap and goes on;
// - a live source that stops delivering yields `missing` frames (never a hang), and throws
//   DeviceError ("stream dead") only when LiveSourceOptions::dead_after_s says so;
// - an unreadable file named explicitly (single image) throws InputError.

#include <limits>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace vdock {

struct SourceFrame {
  cv::Mat bgr;  // empty when missing
  bool missing = false;
  int index = 0;     // frame number in the source
  std::string name;  // file name or "video frame N"
  // Live sources: arrival time on the steady clock (s); NaN for files and videos.
  double time_s = std::numeric_limits<double>::quiet_NaN();
  // Live sources: frames that arrived and were replaced by newer ones before this one.
  int dropped_before = 0;
  std::string missing_reason;  // why the frame is missing ("" when it is not)
};

struct LiveSourceOptions;

class ImageSource {
 public:
  virtual ~ImageSource() = default;
  // Next frame; false at the end of the source.
  virtual bool next(SourceFrame* frame) = 0;
  virtual std::string describe() const = 0;
  // Frames in the source when known (files, sequences, videos), else -1.
  virtual int frameCount() const { return -1; }
};

// Opens `spec` as one of the kinds above; throws InputError (naming `option`, the
// command-line option it came from) when it cannot be opened.
std::unique_ptr<ImageSource> openImageSource(const std::string& spec, const std::string& option);
// The same, with the options of a live source (camera:N, gst:PIPELINE).
std::unique_ptr<ImageSource> openImageSource(const std::string& spec, const std::string& option,
                                             const LiveSourceOptions& live);

// 8-bit BGR of an 8/16-bit grey, BGR or BGRA image (16 bit scaled by 1/257); empty for
// any other format.
cv::Mat toBgr8(const cv::Mat& img);

// Reads one image as 8-bit BGR (8-bit grey and 16-bit colour are converted; alpha is
// dropped); throws InputError naming the file when it cannot be read.
cv::Mat readImageBgr(const std::string& path);

}  // namespace vdock
