#pragma once
// The docking loop's perception on rendered images: renders the stereo pair the vehicle's
// cameras see (sim::StereoRenderer with the scenario's water, LED currents and the
// illuminance at that time), runs the RM-GA (a fixed generations_per_frame, seeded from
// the scenario) and returns a MarkerObservation (T_left_marker in the OpenCV left camera
// frame, mm). The true vehicle state enters ONLY the renderer; the estimator sees pixels,
// the calibration and the marker model. Frames: the ROV world (z down) is mapped into the
// pool frame (z up) by DockingScenario::rovWorldInPool(). Same scenario, same run. The frame
// chain in full: docs/docking.md, "experiment/rendered_stereo_perception.h".

#include <cstdint>
#include <memory>

#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"
#include "control/docking_scenario.h"
#include "control/perception.h"
#include "estimate/pose_estimate.h"
#include "estimate/rmga/rmga_estimator.h"
#include "sim/scene.h"
#include "sim/stereo_renderer.h"
#include "target/marker_model.h"

namespace vdock {

// The last frame a RenderedStereoPerception handled (for videos and overlays).
struct PerceivedFrame {
  double time_s = 0;
  uint64_t index = 0;
  cv::Mat left_bgr, right_bgr;  // the rendered images (owned by the perception, reused)
  PoseEstimate estimate;
  double render_ms = 0, estimate_ms = 0;  // wall time of this frame's two stages
  // CPU time of the calling thread in the two stages (equal to the stage's whole CPU
  // cost when OpenCV runs single-threaded, cv::setNumThreads(1)).
  double render_cpu_ms = 0, estimate_cpu_ms = 0;
};

// The simulator scene for a docking scenario: pool, marker model, calibration, water,
// light and camera settings from the scenario (camera noise seeded by scenario.seed),
// one frame with the vehicle at its start. Throws InputError naming scenario.source and
// the field for unreadable calibration / marker files, LED colours the marker does not
// have, and a vehicle start or marker outside the pool.
sim::Scene dockingScene(const DockingScenario& scenario);

// The scenario's RM-GA settings (generations, threshold, population, prediction, blob
// consistency, contrast search; a fixed work per frame, seeded from the scenario's seed
// on a stream of its own), shared by the rendered and the live perception.
RmgaOptions scenarioRmgaOptions(const DockingScenario& scenario);

class RenderedStereoPerception : public Perception {
 public:
  explicit RenderedStereoPerception(const DockingScenario& scenario);
  ~RenderedStereoPerception() override;

  MarkerObservation observe(double time_s, const VehicleState& truth_for_rendering_only) override;

  const PerceivedFrame& lastFrame() const { return last_; }
  const StereoRig& rig() const { return scene_.rig; }
  const MarkerModel& markerModel() const { return scene_.marker; }
  // Accumulated wall time of all frames so far, ms.
  double totalRenderMs() const { return total_render_ms_; }
  double totalEstimateMs() const { return total_estimate_ms_; }
  double totalRenderCpuMs() const { return total_render_cpu_ms_; }
  // The renderer's own stage timings (sim::RenderTimings, wall ms) summed over all frames,
  // and the same in CPU ms of the rendering thread.
  const sim::RenderTimings& totalRenderStages() const { return total_stages_; }
  const sim::RenderTimings& totalRenderCpuStages() const { return total_cpu_stages_; }
  double totalEstimateCpuMs() const { return total_estimate_cpu_ms_; }

 private:
  DockingScenario scenario_;
  sim::Scene scene_;
  Eigen::Isometry3d T_pool_world_;
  Eigen::Isometry3d T_pool_marker_;
  std::unique_ptr<sim::StereoRenderer> renderer_;
  std::unique_ptr<RmgaEstimator> estimator_;
  PerceivedFrame last_;
  uint64_t frames_ = 0;
  double total_render_ms_ = 0, total_estimate_ms_ = 0;
  double total_render_cpu_ms_ = 0, total_estimate_cpu_ms_ = 0;
  sim::RenderTimings total_stages_;
  sim::RenderTimings total_cpu_stages_;
};

}  // namespace vdock
