#pragma once
// A live image source that never hangs: a V4L2 camera ("camera:N", /dev/videoN) or a
// GStreamer pipeline given as text ("gst:PIPELINE", the pipeline ending in appsink, opened
// with cv::VideoCapture(PIPELINE, cv::CAP_GSTREAMER)), e.g. the BlueROV2's H.264 RTP stream:
//   gst:udpsrc port=5600 caps="application/x-rtp,media=video,encoding-name=H264,payload=96,
//       clock-rate=90000" ! rtph264depay ! avdec_h264 ! videoconvert ! video/x-raw,format=BGR
//       ! appsink drop=true max-buffers=2 sync=false
//
// A reader thread opens the device and reads frames as fast as they come, stamping each with
// the steady clock at arrival (SourceFrame::time_s, s) and keeping only the newest; next()
// takes the newest frame not yet returned. Reading is done in a thread because OpenCV 4.6's
// GStreamer backend blocks without a timeout both in open (until the first frame) and in
// read (gst_app_sink_pull_sample); the thread gives a deadline instead:
// - no new frame within `frame_timeout_s` of the request: a frame with missing = true and
//   missing_reason "no frame for T s" (the stream may come back: the next frame that arrives
//   is returned as usual, so a vehicle re-acquires);
// - frames the reader replaced before next() took them are counted in
//   SourceFrame::dropped_before (a slow consumer, not an error);
// - no frame for `dead_after_s` (0 = never): DeviceError "stream dead";
// - a pipeline or camera that cannot be opened: InputError naming the option, at the first
//   next() after OpenCV reports it (a pipeline that never opens counts as no frames);
// - a GStreamer pipeline at its end (EOS, or an error OpenCV reports): next() returns false.
// A reader still blocked inside OpenCV when the source is destroyed is detached with the
// capture it owns (it ends with the process); one that is not is joined.

#include <memory>
#include <string>

#include "io/image_source.h"

namespace vdock {

struct LiveSourceOptions {
  // Longest wait for a new frame in next() (s), > 0. Half a second is 15 frames at 30 fps.
  double frame_timeout_s = 0.5;
  // No frame for this long (s) since the last one (or since opening) throws DeviceError;
  // 0 = never (missing frames are reported for as long as the stream is silent).
  double dead_after_s = 0;

  // "" when valid, else "field: what is wrong".
  std::string validate() const;
};

// True for the specs openLiveSource accepts ("camera:N", "gst:...").
bool isLiveSourceSpec(const std::string& spec);

// Opens "camera:N" or "gst:PIPELINE"; throws InputError naming `option` for a malformed
// spec (camera:x, an empty pipeline, a pipeline without appsink).
std::unique_ptr<ImageSource> openLiveSource(const std::string& spec, const std::string& option,
                                            const LiveSourceOptions& options = {});

}  // namespace vdock
