#pragma once
// Where frames come from: one image file, an image sequence (printf pattern such as
// L_%04d.png), a video file, or a live camera ("camera:N" for /dev/videoN). All give
// 8-bit BGR frames through the same interface.
//
// Defined behaviour for normal failures:
// - a sequence with a gap (L_0005.png missing between L_0004 and L_0006) yields a
//   frame with `missing = true` for the gap and goes on;
// - a camera that stops delivering yields `missing` frames until it has failed for
//   `dead_after_failures` reads in a row, then throws DeviceError ("camera dead");
// - an unreadable file named explicitly (single image) throws InputError.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace vdock {

struct SourceFrame {
  cv::Mat bgr;  // empty when missing
  bool missing = false;
  int index = 0;     // frame number in the source
  std::string name;  // file name or "video frame N"
};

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

// Reads one image as 8-bit BGR (8-bit grey and 16-bit colour are converted; alpha is
// dropped); throws InputError naming the file when it cannot be read.
cv::Mat readImageBgr(const std::string& path);

}  // namespace vdock
