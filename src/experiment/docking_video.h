#pragma once
// A video of a docking run: both camera views side by side, the estimated marker model
// drawn over each (drawMarkerOverlay: thick when detected), a caption with time, state
// and fitness. MP4 ('mp4v') when OpenCV's video backend can write it, else MJPG in .avi.

#include <filesystem>
#include <string>

#include <opencv2/videoio.hpp>

#include "camera/stereo_rig.h"
#include "control/docking_loop.h"
#include "experiment/rendered_stereo_perception.h"
#include "target/marker_model.h"

namespace vdock {

class DockingVideo {
 public:
  // `path_without_extension`: e.g. out/video; the file gets .mp4 or .avi. Throws
  // DeviceError when neither can be opened.
  DockingVideo(const std::filesystem::path& path_without_extension, double fps,
               const StereoRig& rig, const MarkerModel& model);

  // One frame: the perception's last images and estimate, the loop's row for it.
  void add(const PerceivedFrame& frame, const DockingLogRow& row);

  const std::filesystem::path& path() const { return path_; }
  // Empty, or why the fallback was taken.
  const std::string& note() const { return note_; }
  int frames() const { return frames_; }

 private:
  StereoRig rig_;
  MarkerModel model_;
  double fps_;
  std::filesystem::path path_;
  std::string note_;
  cv::VideoWriter writer_;
  int frames_ = 0;
};

}  // namespace vdock
