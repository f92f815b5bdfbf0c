#pragma once
// vdock's renderer's twin of a stereo image set (stereo_image_set.h): every frame of the
// set rendered again by vdock's simulator with the set's own calibration, marker file,
// true pose, turbidity, ambient light, LED currents and lamp, written in the same format
// ("vdock-stereo-set-1"). Two image sources of the same scenes, frame for frame: what
// an estimator does differently on them is the renderer's doing, not the geometry's
// (docs/validation_sets.md).
//
// What the twin cannot carry over is vdock's own model: its pool (walls, floor, the
// rig placed by defaultRigPoseWorld, the marker ahead of it at the set's pose), its
// water (FTU to coefficients, docs/simulator.md), its sensor. The set's lamp (a switch
// in its truth) becomes vdock's lamp of `lamp_flux_lm` along the left camera's axis;
// a frame without LED currents keeps its LEDs' on/off with vdock's default currents.
//
// Output: OUT/<set name>/{truth.json, stereo.yaml, marker.json, left/ID.jpg,
// right/ID.jpg} per set (a folder with one set gets it directly in OUT). Written to
// OUT.partial and renamed when complete, so a failed run leaves no half set. Throws
// InputError when OUT exists or cannot be written.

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
