#include "experiment/docking_video.h"

#include <cstdio>

#include "core/error.h"
#include "io/marker_overlay.h"

namespace vdock {

DockingVideo::DockingVideo(const std::filesystem::path& base, double fps, const StereoRig& rig,
                           const MarkerModel& model)
    : rig_(rig), model_(model), fps_(fps) {
  const cv::Size size(rig.left.width() + rig.right.width(),
                      std::max(rig.left.height(), rig.right.height()) + 24);  // sideBySide
  path_ = base;
  path_ += ".mp4";
  if (!writer_.open(path_.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_, size)) {
    note_ = "could not open an MP4 writer (mp4v) for " + path_.string() +
            "; wrote MJPG in .avi instead";
    path_ = base;
    path_ += ".avi";
    if (!writer_.open(path_.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, size))
      throw DeviceError("cannot open a video writer for " + base.string() + ".mp4 or .avi");
  }
}

void DockingVideo::add(const PerceivedFrame& frame, const DockingLogRow& row) {
  cv::Mat left = frame.left_bgr.clone(), right = frame.right_bgr.clone();
  const PoseEstimate& e = frame.estimate;
  drawMarkerOverlay(rig_.left, e.T_left_marker, model_, e.detected, &left);
  drawMarkerOverlay(rig_.right, rig_.T_right_left * e.T_left_marker, model_, e.detected, &right);
  char caption[256];
  std::snprintf(caption, sizeof caption, "t = %6.2f s   %-16s F = %.2f %s   x = %4.0f mm (true)",
                row.time_s, dockingStateName(row.state), e.fitness,
                e.detected ? "(detected)" : "(not detected)", row.true_relative.x);
  writer_.write(sideBySide(left, right, caption));
  ++frames_;
}

}  // namespace vdock
