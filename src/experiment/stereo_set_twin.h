#pragma once
// vdock's renderer's twin of a stereo image set (stereo_image_set.h): every frame rendered
// again by vdock's simulator with the set's calibration, marker, true pose, turbidity,
// light, LED currents and lamp, written in the same format, so that what an estimator does
// differently on the two is the renderer's doing (docs/validation_sets.md). vdock's own
// pool, water model and sensor cannot be carried over. Output: OUT/<set>/{truth.json,
// stereo.yaml, marker.json, left/, right/}, written to OUT.partial and renamed when complete;
// InputError when OUT exists or cannot be written. In full: docs/validation_sets.md,
// "experiment/stereo_set_twin.h".

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "experiment/stereo_image_set.h"

namespace vdock::experiment {

struct TwinOptions {
  uint64_t seed = 1;                // the sensor noise's stream (frame index added per frame)
  double lamp_flux_lm = 1500;       // > 0: vdock's lamp where the set's frame has one (lm)
  double lamp_half_angle_deg = 35;  // (0, 90): its beam
  int jpeg_quality = 90;            // 50..100
  std::string validate() const;
};

// Renders the twin of the set or sets in `like` (readStereoImageSets) into `out`;
// progress(done, total) after every frame. Returns the number of frames rendered.
int renderTwinSets(const std::filesystem::path& like, const std::filesystem::path& out,
                   const TwinOptions& options, const std::function<void(int, int)>& progress = {});

}  // namespace vdock::experiment
