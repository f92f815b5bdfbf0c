#pragma once
// The accuracy experiment on image sets that vdock did not render (stereo_image_set.h):
// every frame is one cold-started estimate (the estimator is reset before each frame)
// per method, scored against the set's truth as the sweep scores its renders
// (accuracy_sweep.h: detection = reported and within detection_limit_mm). Only this
// experiment code reads the truth; the estimators see the images, the calibration and
// the marker file.
//
// Methods: "rmga" (the default estimator), "blobs" (triangulation baseline).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiment/accuracy_sweep.h"
#include "experiment/stereo_image_set.h"

namespace vdock::experiment {

struct ImageAccuracyOptions {
  std::vector<std::string> methods = {"rmga", "blobs"};
  // RM-GA per frame: a wall-time budget (ms, > 0) or, when budget_ms is 0, a fixed
  // number of generations (deterministic, for paired comparisons).
  double budget_ms = 500.0;
  int generations = 0;
  double detection_limit_mm = 20.0;
  uint64_t seed = 1;    // the GA's stream, the same for every frame
  bool verify = false;  // the RM-GA's verification stage (pose_verification.h)
};

// Rows in set and frame order, one per frame and method; progress(done, total, line)
// and then frame(f, its rows) (optional) after each frame. The trials are the frames,
// numbered f = 0.. over the sets in order; `frames` (ascending, optional) runs only those.
// Throws InputError when an image cannot be read or does not match the calibration's size.
std::vector<AccuracyRow> runAccuracyOnImages(
    const std::vector<StereoImageSet>& sets, const ImageAccuracyOptions& options,
    const std::function<void(int, int, const std::string&)>& progress = {},
    const std::vector<int>* frames = nullptr,
    const std::function<void(int, const std::vector<AccuracyRow>&)>& frame = {});

}  // namespace vdock::experiment
