#include "experiment/rendered_stereo_perception.h"

#include <chrono>
#include <ctime>
#include <string>

#include "core/error.h"
#include "sim/scene.h"

namespace vdock {

namespace {

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// CPU time of the calling thread, ms.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

bool insidePool(const Eigen::Vector3d& p_pool, const Eigen::Vector3d& size_mm) {
  return std::abs(p_pool.x()) < 0.5 * size_mm.x() && std::abs(p_pool.y()) < 0.5 * size_mm.y() &&
         p_pool.z() > 0 && p_pool.z() < size_mm.z();
}

}  // namespace

sim::Scene dockingScene(const DockingScenario& scenario) {
  const std::string& src = scenario.source;
  const DockingRenderSettings& r = scenario.render;
  sim::Scene scene;
  scene.pool.size_mm = r.pool_size_mm;
  if (r.marker_model == "seed") {
    scene.marker = seedMarker();
    scene.marker_source = "seed";
  } else {
    scene.marker = readMarkerModel(r.marker_model);  // InputError names the marker file
    scene.marker_source = r.marker_model;
  }
  if (r.calibration == "builtin") {
    scene.rig = sim::builtinStereoRig();
    scene.rig_source = "builtin";
  } else {
    scene.rig = readStereoRig(r.calibration);  // InputError names the calibration file
    scene.rig_source = r.calibration;
  }
  for (const auto& [color, ma] : r.led_current_ma)
    if (scene.marker.colorIndex(color) < 0)
      throw InputError(
          src, "marker.led_current_ma." + color,
          "the marker model (" + r.marker_model + ") has no sphere colour '" + color + "'");
  for (size_t i = 0; i < r.led_schedule.size(); ++i)
    for (const auto& [color, ma] : r.led_schedule[i].led_current_ma)
      if (scene.marker.colorIndex(color) < 0)
        throw InputError(
            src, "marker.led_schedule[" + std::to_string(i) + "].led_current_ma." + color,
            "the marker model (" + r.marker_model + ") has no sphere colour '" + color + "'");
  scene.light.led_current_ma = r.ledCurrentsAt(scenario.illuminanceAt(0));
  scene.light.ambient_lux = scenario.illuminanceAt(0);
  scene.water.turbidity_ftu = scenario.turbidity_ftu;
  scene.camera.noise = r.camera_noise;
  scene.camera.seed = scenario.seed;

  const Eigen::Isometry3d T_pool_world = scenario.rovWorldInPool();
  const Eigen::Isometry3d T_pool_marker = T_pool_world * scenario.T_world_marker();
  const Eigen::Isometry3d T_pool_left =
      T_pool_world * scenario.start.T_world_vehicle() * scenario.T_vehicle_left;
  if (!insidePool(T_pool_marker.translation(), r.pool_size_mm))
    throw InputError(src, "marker.position_mm",
                     "the marker is outside the pool (pool.size_mm, pool.surface_origin_mm)");
  if (!insidePool(T_pool_left.translation(), r.pool_size_mm))
    throw InputError(src, "vehicle.start.position_mm",
                     "the camera starts outside the pool (pool.size_mm, pool.surface_origin_mm)");
  sim::FramePoses frame;
  frame.T_world_left = T_pool_left;
  frame.T_world_marker = T_pool_marker;
  scene.frames = {frame};
  return scene;
}

RmgaOptions scenarioRmgaOptions(const DockingScenario& scenario) {
  RmgaOptions options;
  options.search.generations = scenario.generations_per_frame;
  options.search.budget_ms = 0;  // fixed work per frame: reproducible
  options.detection.threshold = scenario.thresholds.detect_fitness;
  options.search.ga.population = scenario.render.population;
  options.tracking.predict_motion = scenario.render.predict_motion;
  options.blob_consistency.enabled = scenario.render.blob_consistency;
  options.rotation.contrast_search = scenario.render.axis_contrast_search;
  // The estimator's random stream differs from the camera noise's and the thrusters'.
  options.search.seed = scenario.seed * 0x9E3779B97F4A7C15ULL + 0x5EED;
  return options;
}

RenderedStereoPerception::RenderedStereoPerception(const DockingScenario& scenario)
    : scenario_(scenario), scene_(dockingScene(scenario)) {
  T_pool_world_ = scenario_.rovWorldInPool();
  T_pool_marker_ = T_pool_world_ * scenario_.T_world_marker();
  renderer_ = std::make_unique<sim::StereoRenderer>(scene_);
  estimator_ =
      std::make_unique<RmgaEstimator>(scene_.rig, scene_.marker, scenarioRmgaOptions(scenario_));
}

RenderedStereoPerception::~RenderedStereoPerception() = default;

MarkerObservation RenderedStereoPerception::observe(double time_s,
                                                    const VehicleState& truth_for_rendering_only) {
  // Rendering: the only use of the true state.
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = threadCpuMs();
  sim::Light light = scene_.light;
  light.ambient_lux = scenario_.illuminanceAt(time_s);
  light.led_current_ma = scenario_.render.ledCurrentsAt(light.ambient_lux);
  renderer_->setLight(light);
  sim::FramePoses poses;
  poses.T_world_left =
      T_pool_world_ * truth_for_rendering_only.T_world_vehicle() * scenario_.T_vehicle_left;
  poses.T_world_marker = T_pool_marker_;
  sim::RenderedPair pair = renderer_->render(poses, frames_);
  const double render_ms = msSince(t0);
  total_stages_ += renderer_->lastTimings();
  total_cpu_stages_ += renderer_->lastCpuTimings();
  const double c1 = threadCpuMs();

  // Estimation: pixels, calibration and marker model only.
  const auto t1 = std::chrono::steady_clock::now();
  const PoseEstimate estimate = estimator_->estimate(pair.left, pair.right);
  const double estimate_ms = msSince(t1);
  const double c2 = threadCpuMs();

  last_.time_s = time_s;
  last_.index = frames_;
  last_.left_bgr = pair.left;
  last_.right_bgr = pair.right;
  last_.estimate = estimate;
  last_.render_ms = render_ms;
  last_.estimate_ms = estimate_ms;
  last_.render_cpu_ms = c1 - c0;
  last_.estimate_cpu_ms = c2 - c1;
  total_render_cpu_ms_ += c1 - c0;
  total_estimate_cpu_ms_ += c2 - c1;
  total_render_ms_ += render_ms;
  total_estimate_ms_ += estimate_ms;
  ++frames_;

  MarkerObservation o;
  o.detected = estimate.detected;
  o.fitness = estimate.fitness;
  o.T_left_marker = estimate.T_left_marker;
  o.time_s = time_s;
  return o;
}

}  // namespace vdock
