#pragma once
// A live image source that never hangs: a V4L2 camera ("camera:N") or a GStreamer pipeline
// ending in appsink ("gst:PIPELINE", e.g. the BlueROV2's H.264 RTP stream). A reader thread
// reads frames as they come, stamps each with the steady clock at arrival (time_s, s) and
// keeps only the newest; next() returns the newest frame not yet returned. No frame within
// frame_timeout_s: a frame with missing = true (the stream may come back); frames replaced
// unread are counted in dropped_before; no frame for dead_after_s: DeviceError "stream
// dead"; a source that cannot be opened: InputError naming the option; end of stream: next()
// returns false. Why a thread, and the pipeline example: docs/hardware.md, "io/live_source.h".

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
