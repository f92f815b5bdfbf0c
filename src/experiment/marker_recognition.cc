#include "experiment/marker_recognition.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "estimate/rmga/rmga_estimator.h"
#include "experiment/shard.h"
#include "sim/scene.h"
#include "sim/seed_fitness.h"
#include "sim/stereo_renderer.h"

namespace vdock {

Eigen::Isometry3d RecognitionCondition::defaultMarkerPose(double distance_mm) {
  // Centred between the two cameras (the built-in rig's baseline is 120 mm along x), as
  // the simulator's default scene places it.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(60, 0, distance_mm);
  return T;
}

MarkerRecognitionProbe::MarkerRecognitionProbe()
    : scene_(std::make_unique<sim::Scene>(sim::parseScene("", "recognition probe", "."))),
      renderer_(std::make_unique<sim::StereoRenderer>(*scene_)) {}

MarkerRecognitionProbe::~MarkerRecognitionProbe() = default;

namespace {
nlohmann::json relativePoseRow(const RelativePose& p) {
  using experiment::rowNumber;
  return {rowNumber(p.x),   rowNumber(p.y),    rowNumber(p.z),
          rowNumber(p.yaw), rowNumber(p.eps3), rowNumber(p.tilt)};
}
RelativePose relativePoseFromRow(const nlohmann::json& j) {
  using experiment::rowDouble;
  if (!j.is_array() || j.size() != 6)
    throw InputError("recognition row", "pose", "6 numbers (x, y, z, yaw, eps3, tilt) expected");
  return {rowDouble(j[0]), rowDouble(j[1]), rowDouble(j[2]),
          rowDouble(j[3]), rowDouble(j[4]), rowDouble(j[5])};
}
}  // namespace

nlohmann::json recognitionResultJson(const RecognitionResult& r) {
  using experiment::rowNumber;
  return {{"frames", r.frames},
          {"seed_fitness", rowNumber(r.seed_fitness)},
          {"seed_fitness_hue", rowNumber(r.seed_fitness_hue)},
          {"seed_fitness_bd", rowNumber(r.seed_fitness_bd)},
          {"fitness", rowNumber(r.fitness)},
          {"fitness_hue", rowNumber(r.fitness_hue)},
          {"fitness_bd", rowNumber(r.fitness_bd)},
          {"detection_rate", rowNumber(r.detection_rate)},
          {"position_error_mm", rowNumber(r.position_error_mm)},
          {"mean_estimate", relativePoseRow(r.mean_estimate)},
          {"truth", relativePoseRow(r.truth)}};
}

RecognitionResult recognitionResultFromJson(const nlohmann::json& j) {
  using experiment::rowDouble;
  RecognitionResult r;
  try {
    r.frames = j.at("frames").get<int>();
    r.seed_fitness = rowDouble(j.at("seed_fitness"));
    r.seed_fitness_hue = rowDouble(j.at("seed_fitness_hue"));
    r.seed_fitness_bd = rowDouble(j.at("seed_fitness_bd"));
    r.fitness = rowDouble(j.at("fitness"));
    r.fitness_hue = rowDouble(j.at("fitness_hue"));
    r.fitness_bd = rowDouble(j.at("fitness_bd"));
    r.detection_rate = rowDouble(j.at("detection_rate"));
    r.position_error_mm = rowDouble(j.at("position_error_mm"));
    r.mean_estimate = relativePoseFromRow(j.at("mean_estimate"));
    r.truth = relativePoseFromRow(j.at("truth"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("recognition row", "", e.what());
  }
  return r;
}

RecognitionResult MarkerRecognitionProbe::measure(const RecognitionCondition& c,
                                                  const RecognitionOptions& o) {
  renderer_->setWater(sim::Water{c.ftu});
  sim::Light light = scene_->light;
  light.ambient_lux = c.lux;
  light.led_current_ma = c.led_current_ma;
  renderer_->setLight(light);
  sim::CameraSettings camera = scene_->camera;
  camera.seed = o.seed;
  renderer_->setCameraSettings(camera);

  RmgaOptions ro;
  ro.search.generations = o.generations;
  ro.search.budget_ms = 0;
  ro.search.seed = o.seed * 0x9E3779B97F4A7C15ULL + 0x5EED;
  RmgaEstimator rmga(scene_->rig, scene_->marker, ro);

  const Eigen::Isometry3d T_world_left = scene_->frames[0].T_world_left;
  const RelativePoseAxes axes;
  RecognitionResult r;
  r.truth = relativePoseFromMarker(c.T_left_marker, axes);
  std::vector<double> errors;
  RelativePose sum;
  for (int k = 0; k < o.warmup_frames + o.frames; ++k) {
    const sim::RenderedPair pair =
        renderer_->render(T_world_left, c.T_left_marker, static_cast<uint64_t>(k));
    const PoseEstimate e = rmga.estimate(pair.left, pair.right);
    if (k < o.warmup_frames) continue;
    const sim::SeedFitness sf =
        sim::seedFitness(pair.left, pair.right, scene_->rig, scene_->marker, c.T_left_marker);
    r.seed_fitness += sf.combined;
    r.seed_fitness_hue += sf.hue;
    r.seed_fitness_bd += sf.brightness;
    r.fitness += e.fitness;
    r.fitness_hue += e.fitness_hue;
    r.fitness_bd += e.fitness_brightness;
    if (o.keep_last_frame && k + 1 == o.warmup_frames + o.frames) {
      r.last_left = pair.left;
      r.last_right = pair.right;
      r.last_estimate = e;
    }
    const double err = (e.T_left_marker.translation() - c.T_left_marker.translation()).norm();
    if (e.detected && err < o.detection_limit_mm) {
      errors.push_back(err);
      const RelativePose p = relativePoseFromMarker(e.T_left_marker, axes);
      sum.x += p.x, sum.y += p.y, sum.z += p.z, sum.yaw += p.yaw, sum.eps3 += p.eps3;
    }
  }
  r.frames = o.frames;
  const double n = std::max(1, o.frames);
  r.seed_fitness /= n, r.seed_fitness_hue /= n, r.seed_fitness_bd /= n;
  r.fitness /= n, r.fitness_hue /= n, r.fitness_bd /= n;
  r.detection_rate = static_cast<double>(errors.size()) / n;
  if (!errors.empty()) {
    const double m = static_cast<double>(errors.size());
    r.mean_estimate = {sum.x / m, sum.y / m, sum.z / m, sum.yaw / m, sum.eps3 / m};
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    r.position_error_mm = errors[errors.size() / 2];
  }
  return r;
}

}  // namespace vdock
