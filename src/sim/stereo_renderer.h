#pragma once
// Renders the left and right images of a Scene (see scene.h) through the water and
// the cameras' real distortion, per colour channel (docs/simulator.md):
//   direct signal J T0(z), forward scatter (narrow blur + wide glow of J Tn, J Tw),
//   backscatter B_inf (1 - exp(-c z)) of the ambient light plus the lamp's, then the
//   camera sensor (exposure, shot/read noise, gain, clipping, 12-bit ADC, sRGB).
//
// Cost: rays through every pixel are precomputed once per camera (inverse
// distortion, ~0.5 s at construction); per frame the pool background is computed analytically at
// half resolution (its forward-scatter sources straight at the blurs' 1/4 and 1/8 resolutions),
// the marker and clutter are ray-cast at full resolution only inside their projected bounding
// rectangles, and all range-dependent factors come from a per-frame table over range.
// lastTimings() / lastCpuTimings() say where the time went (~7 ms CPU per 640x480 pair).

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sim/camera_sensor.h"
#include "sim/scene.h"
#include "sim/water_optics.h"

namespace vdock::sim {

struct RenderedPair {
  cv::Mat left, right;                    // CV_8UC3, BGR
  cv::Mat left_radiance, right_radiance;  // CV_32FC3, BGR, cd/m^2-equivalent (if asked)
  Exposure exposure;                      // shared by both cameras (synchronised rig)
};

struct RenderTimings {
  double setup_ms = 0, background_ms = 0, objects_ms = 0, scatter_ms = 0, compose_ms = 0,
         sensor_ms = 0;
  double total() const {
    return setup_ms + background_ms + objects_ms + scatter_ms + compose_ms + sensor_ms;
  }
  RenderTimings& operator+=(const RenderTimings& t) {
    setup_ms += t.setup_ms;
    background_ms += t.background_ms;
    objects_ms += t.objects_ms;
    scatter_ms += t.scatter_ms;
    compose_ms += t.compose_ms;
    sensor_ms += t.sensor_ms;
    return *this;
  }
};

// Switches for tests and studies; the defaults are the physical model.
struct RenderSwitches {
  bool backscatter = true;
  bool forward_scatter = true;
  bool keep_radiance = false;
};

class StereoRenderer {
 public:
  explicit StereoRenderer(const Scene& scene);

  // Conditions that can change between frames without new ray tables.
  void setWater(const Water& water);
  void setLight(const Light& light);
  void setCameraSettings(const CameraSettings& camera);
  void setSwitches(const RenderSwitches& s) { switches_ = s; }
  // Replaces the water model (e.g. to calibrate its constant); setWater resets it.
  void setWaterOptics(const WaterOptics& optics) { optics_ = optics; }

  const Scene& scene() const { return scene_; }
  const WaterOptics& waterOptics() const { return optics_; }

  // Renders one frame. frame_index enters the noise seed (scene camera.seed), so a
  // sequence has fresh noise per frame and the same scene gives the same images.
  RenderedPair render(const FramePoses& poses, uint64_t frame_index = 0);

  // Renders with the marker at T_left_marker from the rig at T_world_left.
  RenderedPair render(const Eigen::Isometry3d& T_world_left, const Eigen::Isometry3d& T_left_marker,
                      uint64_t frame_index = 0);

  // Where the last frame's time went: wall clock, and this thread's CPU time (the
  // figure to compare on a shared machine).
  const RenderTimings& lastTimings() const { return timings_; }
  const RenderTimings& lastCpuTimings() const { return cpu_timings_; }

 private:
  struct View;
  struct FrameLight;
  struct Objects;
  void renderView(int view, const Eigen::Isometry3d& T_world_cam, const Objects& objects,
                  const FrameLight& light);
  // Upsamples the view's composite to full resolution row by row, puts in the hits and
  // exposes each row on the sensor (no full-resolution float image unless asked).
  void composeAndExpose(int view, const Exposure& e, uint64_t seed, cv::Mat* out_8u,
                        cv::Mat* radiance);

  // What the range table holds that depends on the water alone (T0, Tn, Tw, the lamp's
  // backscatter per cd, exp(-c z) for the ambient veil): rebuilt only when the water
  // model, the table's range or the backscatter switch change, not every frame.
  struct WaterRangeTable {
    WaterOptics optics;
    double z_max_mm = 0;
    bool with_backscatter = true;
    std::vector<float> values;               // per range bin, FrameLight's 15 (the veil's 3 left 0)
    std::vector<Eigen::Array3d> attenuated;  // exp(-c z) per bin
    bool matches(const WaterOptics& w, double z_max, bool backscatter) const;
  };
  const WaterRangeTable& waterRangeTable(double z_max);

  Scene scene_;
  WaterOptics optics_;
  WaterRangeTable water_table_;
  RenderSwitches switches_;
  CameraSensor sensor_;
  std::vector<std::unique_ptr<View>> views_;  // left, right
  cv::Mat tag_bitmap_;                        // CV_8U cells of the marker's tag, if any
  RenderTimings timings_, cpu_timings_;
  struct StageStart {
    std::chrono::steady_clock::time_point wall;
    double cpu_ms;
  };
  static StageStart stageStart();
  void addStage(double RenderTimings::*stage, const StageStart& start);

 public:
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;
};

}  // namespace vdock::sim
