// `vdock estimate`: stereo pose of the marker from image pairs, sequences, videos or live
// sources (camera:N, gst:PIPELINE, or one side-by-side camera with --sbs), with the RM-GA
// or the blob-triangulation baseline. One JSON object for a single pair; one JSON line per
// frame for a sequence or stream. Live pairs are matched by arrival time
// (io/stereo_source.h); a late, dropped or dead frame is a missing frame (the estimator's
// missingFrame(): its tracking coasts, then it re-acquires) with "missing_reason".

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "estimate/blob_estimator.h"
#include "estimate/rmga/rmga_estimator.h"
#include "estimate/rmga/sphere_contrast.h"
#include "io/image_source.h"
#include "io/marker_overlay.h"
#include "io/stereo_source.h"
#include "target/marker_model.h"
#include "vision/label_map.h"

namespace vdock::app {
namespace {

struct EstimateArgs {
  std::string calib, marker, left, right, sbs, method = "rmga", config, overlay_dir, labels_dir;
  double max_skew_ms = 30, frame_timeout_s = 0.5, dead_after_s = 0;
  int max_frames = 0;
  int generations = 9;
  double budget_ms = 0;
  int population = 60;
  uint64_t seed = 1;
  std::vector<double> search_box;
  double threshold = 0.4;
  std::string refine = "on", white_balance = "on", smart_start = "on", verify = "off";
};

bool onOff(const std::string& v, const std::string& option) {
  if (v == "on") return true;
  if (v == "off") return false;
  throw InputError(option, "", "expected on or off, got '" + v + "'");
}

// Optional JSON config: {"search_box": {"min_mm": [..], "max_mm": [..]}, "population": N,
// "generations": N, "threshold": F, "elites": N, "mutation_per_bit": p,
// "crossover_probability": p, "rim_confirm_rms_px": px (0 turns rim-confirmed detection
// off), "rim_confirm_min_fitness": F, "rim_confirm_min_spheres": N (>= 2)}.
void applyConfig(const std::string& path, RmgaOptions* o) {
  const nlohmann::json j = readJsonFile(path);
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (key != "search_box" && key != "population" && key != "generations" && key != "threshold" &&
        key != "elites" && key != "mutation_per_bit" && key != "crossover_probability" &&
        key != "rim_confirm_rms_px" && key != "rim_confirm_min_fitness" &&
        key != "rim_confirm_min_spheres")
      throw InputError(path, key, "unknown field");
  }
  if (j.contains("search_box")) {
    o->search.box.min_mm = requireVector3(j["search_box"], "min_mm", path + ": search_box");
    o->search.box.max_mm = requireVector3(j["search_box"], "max_mm", path + ": search_box");
  }
  if (j.contains("population"))
    o->search.ga.population = static_cast<int>(requireNumber(j, "population", path));
  if (j.contains("generations"))
    o->search.generations = static_cast<int>(requireNumber(j, "generations", path));
  if (j.contains("threshold")) o->detection.threshold = requireNumber(j, "threshold", path);
  if (j.contains("elites"))
    o->search.ga.elites = static_cast<int>(requireNumber(j, "elites", path));
  if (j.contains("mutation_per_bit"))
    o->search.ga.mutation_per_bit = requireNumber(j, "mutation_per_bit", path);
  if (j.contains("crossover_probability"))
    o->search.ga.crossover_probability = requireNumber(j, "crossover_probability", path);
  if (j.contains("rim_confirm_rms_px")) {
    o->detection.rim_confirm_rms_px = requireNumber(j, "rim_confirm_rms_px", path);
    if (!(o->detection.rim_confirm_rms_px >= 0))
      throw InputError(path, "rim_confirm_rms_px", "expected a number >= 0 (px; 0 turns it off)");
  }
  if (j.contains("rim_confirm_min_fitness")) {
    o->detection.rim_confirm_min_fitness = requireNumber(j, "rim_confirm_min_fitness", path);
    if (!(o->detection.rim_confirm_min_fitness >= 0 && o->detection.rim_confirm_min_fitness <= 1))
      throw InputError(path, "rim_confirm_min_fitness", "expected a fitness in [0, 1]");
  }
  if (j.contains("rim_confirm_min_spheres")) {
    const double n = requireNumber(j, "rim_confirm_min_spheres", path);
    if (!(n >= 2 && n <= 1000 && n == std::floor(n)))
      throw InputError(path, "rim_confirm_min_spheres",
                       "expected a whole number of spheres >= 2 (two fix a pose up to a rotation)");
    o->detection.rim_confirm_min_spheres = static_cast<int>(n);
  }
}

nlohmann::json toJson(const PoseEstimate& e, const std::string& method) {
  const Eigen::Vector3d t = e.T_left_marker.translation();
  Eigen::Quaterniond q(Eigen::Matrix3d(e.T_left_marker.linear()));
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  nlohmann::json j = {{"detected", e.detected},
                      {"fitness", e.fitness},
                      {"fitness_hue", e.fitness_hue},
                      {"fitness_brightness", e.fitness_brightness},
                      {"position_mm", {t.x(), t.y(), t.z()}},
                      {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                      {"generations", e.generations},
                      {"evaluations", e.evaluations},
                      {"time_ms", e.time_ms},
                      {"method", method}};
  if (method == "rmga") {
    j["refined"] = e.refined;
    j["fitness_before_refine"] = e.fitness_before_refine;
  }
  if (!e.detected && !e.reason.empty()) j["reason"] = e.reason;
  if (e.detected && std::isfinite(e.position_sigma_mm)) {
    j["position_sigma_mm"] = e.position_sigma_mm;
    j["rotation_sigma_deg"] = e.rotation_sigma_deg;
  }
  if (e.covariance) {  // the refinement's own covariance per camera axis (not calibrated)
    const auto& C = *e.covariance;
    j["refinement_sigma_mm"] = {std::sqrt(C(0, 0)), std::sqrt(C(1, 1)), std::sqrt(C(2, 2))};
  }
  return j;
}

void checkSize(const cv::Mat& img, const PinholeCamera& cam, const std::string& name,
               const std::string& calib, const std::string& which) {
  if (img.cols != cam.width() || img.rows != cam.height())
    throw InputError(name, "",
                     "image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                         " but the calibration " + calib + " gives " + std::to_string(cam.width()) +
                         "x" + std::to_string(cam.height()) + " for the " + which + " camera");
}

// The label maps of one view as a picture: each pixel the sum of the colour classes'
// display colours (HSV at the class's hue) weighted by their membership, above the
// brightness membership in grey.
cv::Mat labelPicture(const LabelMap& m, const MarkerModel& model) {
  cv::Mat out(2 * m.height, m.width, CV_8UC3, cv::Scalar(0, 0, 0));
  std::vector<cv::Vec3d> colour;  // BGR at S = V = 1
  for (const ColorClass& c : model.colors) {
    const Eigen::Vector3d d = classColourDirection(c);
    colour.emplace_back(255 * d[0] / d.maxCoeff(), 255 * d[1] / d.maxCoeff(),
                        255 * d[2] / d.maxCoeff());
  }
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      cv::Vec3d v(0, 0, 0);
      for (size_t c = 0; c < colour.size(); ++c) v += colour[c] * (m.at(x, y, c) / 255.0);
      out.at<cv::Vec3b>(y, x) =
          cv::Vec3b(cv::saturate_cast<uint8_t>(v[0]), cv::saturate_cast<uint8_t>(v[1]),
                    cv::saturate_cast<uint8_t>(v[2]));
      const uint8_t b = m.at(x, y, m.brightness_channel);
      out.at<cv::Vec3b>(m.height + y, x) = cv::Vec3b(b, b, b);
    }
  return out;
}

void run(const EstimateArgs& a) {
  const StereoRig rig = readStereoRig(a.calib);
  const MarkerModel model = readMarkerModel(a.marker);

  RmgaOptions opt;
  if (!a.config.empty()) applyConfig(a.config, &opt);
  if (!a.search_box.empty()) {
    opt.search.box.min_mm = {a.search_box[0], a.search_box[2], a.search_box[4]};
    opt.search.box.max_mm = {a.search_box[1], a.search_box[3], a.search_box[5]};
  }
  if (!opt.search.box.isValid())
    throw InputError("--search-box", "",
                     "empty or non-finite search box (need min < max on x, y, z)");
  opt.search.ga.population = a.population;
  opt.search.generations = a.generations;
  opt.search.budget_ms = a.budget_ms;
  opt.search.seed = a.seed;
  opt.detection.threshold = a.threshold;
  opt.refinement.enabled = onOff(a.refine, "--refine");
  opt.search.smart_start = onOff(a.smart_start, "--smart-start");
  opt.verify = onOff(a.verify, "--verify");
  opt.labels.white_balance = onOff(a.white_balance, "--white-balance");
  if (opt.search.ga.population < 4) throw InputError("--population", "", "must be at least 4");
  if (opt.search.ga.elites >= opt.search.ga.population)
    opt.search.ga.elites = std::max(1, opt.search.ga.population / 10);
  if (opt.search.generations < 1 && opt.search.budget_ms <= 0)
    throw InputError("--generations", "", "must be at least 1");
  // Everything else the config and the options set, checked once (the message names the
  // field, e.g. rmga.search.ga.mutation_per_bit).
  if (std::string why; !opt.isValid(&why))
    throw InputError(a.config.empty() ? "estimator options" : a.config, "", why);

  std::unique_ptr<MarkerPoseEstimator> estimator;
  if (a.method == "rmga")
    estimator = std::make_unique<RmgaEstimator>(rig, model, opt);
  else
    estimator = std::make_unique<BlobEstimator>(rig, model, opt.detection.threshold, opt.labels);

  StereoSourceOptions so;
  so.max_skew_s = a.max_skew_ms / 1000;
  so.live.frame_timeout_s = a.frame_timeout_s;
  so.live.dead_after_s = a.dead_after_s;
  if (!(so.max_skew_s > 0 && so.max_skew_s <= 10))
    throw InputError("--max-skew-ms", "", "expected a skew in (0, 10000] ms");
  if (!(a.frame_timeout_s > 0 && a.frame_timeout_s <= 60))
    throw InputError("--frame-timeout-s", "", "expected a wait in (0, 60] s");
  if (!(a.dead_after_s >= 0)) throw InputError("--dead-after-s", "", "expected >= 0 s (0 = never)");
  if (a.max_frames < 0) throw InputError("--max-frames", "", "expected >= 0 (0 = all)");
  if (!a.sbs.empty() && (!a.left.empty() || !a.right.empty()))
    throw InputError("--sbs", "", "give --sbs alone, without --left and --right");
  if (a.sbs.empty() && (a.left.empty() || a.right.empty()))
    throw InputError(a.left.empty() ? "--left" : "--right", "",
                     "missing: give --left and --right, or --sbs for a side-by-side source");
  auto stereo_source = a.sbs.empty() ? openStereoSource(a.left, a.right, so)
                                     : openSideBySideSource(a.sbs, so, "--sbs");
  const bool stream = stereo_source->frameCount() != 1;
  if (!a.overlay_dir.empty()) std::filesystem::create_directories(a.overlay_dir);
  if (!a.labels_dir.empty()) std::filesystem::create_directories(a.labels_dir);
  const ColorClassifier classifier(model.colors);

  StereoFrame pair;
  int frame = 0;
  while (a.max_frames == 0 || frame < a.max_frames) {
    if (!stereo_source->next(&pair)) break;
    const SourceFrame& fl = pair.left;
    const SourceFrame& fr = pair.right;
    PoseEstimate e;
    const bool missing = pair.missing;
    if (missing) {
      e = estimator->missingFrame();
    } else {
      checkSize(fl.bgr, rig.left, fl.name, a.calib, "left");
      checkSize(fr.bgr, rig.right, fr.name, a.calib, "right");
      e = estimator->estimate(fl.bgr, fr.bgr);
    }
    nlohmann::json j = toJson(e, a.method);
    if (stream) {
      j["frame"] = frame;
      j["missing"] = missing;
      if (missing) j["missing_reason"] = pair.missing_reason;
      if (std::isfinite(pair.skew_s)) j["skew_ms"] = 1000 * pair.skew_s;
      if (pair.dropped > 0) j["dropped"] = pair.dropped;
    }
    std::cout << j.dump() << std::endl;
    if (!a.overlay_dir.empty() && !missing) {
      cv::Mat l = fl.bgr.clone(), r = fr.bgr.clone();
      drawMarkerOverlay(rig.left, e.T_left_marker, model, e.detected, &l);
      drawMarkerOverlay(rig.right, rig.T_right_left * e.T_left_marker, model, e.detected, &r);
      char name[64];
      std::snprintf(name, sizeof name, "overlay_%04d.png", frame);
      char caption[160];
      std::snprintf(caption, sizeof caption, "%s F=%.3f %s  x=%.1f y=%.1f z=%.1f mm",
                    a.method.c_str(), e.fitness, e.detected ? "detected" : "not detected",
                    e.T_left_marker.translation().x(), e.T_left_marker.translation().y(),
                    e.T_left_marker.translation().z());
      cv::imwrite((std::filesystem::path(a.overlay_dir) / name).string(),
                  sideBySide(l, r, caption));
    }
    if (!a.labels_dir.empty() && !missing) {
      LabelMap lm, rm;
      computeLabelMap(fl.bgr, classifier, opt.labels, &lm);
      computeLabelMap(fr.bgr, classifier, opt.labels, &rm);
      char name[64];
      std::snprintf(name, sizeof name, "labels_%04d.png", frame);
      cv::imwrite((std::filesystem::path(a.labels_dir) / name).string(),
                  sideBySide(labelPicture(lm, model), labelPicture(rm, model),
                             "colour classes (top), brightness (bottom)"));
    }
    ++frame;
  }
  if (frame == 0)
    throw InputError(a.sbs.empty() ? "--left" : "--sbs", "", "the sources gave no frame");
}

const CommandRegistration kEstimate("estimate", [](CLI::App& root) {
  auto a = std::make_shared<EstimateArgs>();
  auto* cmd = root.add_subcommand(
      "estimate", "Estimate the marker pose T_left_marker from stereo images, sequences or video");
  cmd->add_option("--calib", a->calib, "stereo calibration (OpenCV YAML/JSON)")->required();
  cmd->add_option("--marker", a->marker, "marker model (JSON)")->required();
  cmd->add_option("--left", a->left,
                  "left image, sequence pattern (L_%04d.png), video file, camera:N or "
                  "gst:PIPELINE (ending in appsink)");
  cmd->add_option("--right", a->right, "right image, sequence, video, camera:N or gst:PIPELINE");
  cmd->add_option("--sbs", a->sbs,
                  "one side-by-side stereo source (any kind above): left half | right half, "
                  "instead of --left/--right");
  cmd->add_option("--max-skew-ms", a->max_skew_ms,
                  "live pairs: largest left/right arrival-time difference (ms; default 30)");
  cmd->add_option("--frame-timeout-s", a->frame_timeout_s,
                  "live sources: a frame not there within this is missing (s; default 0.5)");
  cmd->add_option("--dead-after-s", a->dead_after_s,
                  "live sources: stop with an error after this long without a frame (s; default 0 "
                  "= never, missing frames are reported)");
  cmd->add_option("--max-frames", a->max_frames, "stop after this many frames (0 = all)");
  cmd->add_option("--method", a->method, "rmga or blobs")->check(CLI::IsMember({"rmga", "blobs"}));
  cmd->add_option("--generations", a->generations, "GA generations per frame")
      ->capture_default_str();
  cmd->add_option("--budget-ms", a->budget_ms,
                  "wall-time budget per frame (ms); overrides --generations");
  cmd->add_option("--population", a->population, "GA population")->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed")->capture_default_str();
  cmd->add_option("--search-box", a->search_box,
                  "xmin xmax ymin ymax zmin zmax (mm, left camera frame)")
      ->expected(6);
  cmd->add_option("--config", a->config, "JSON file of estimator settings");
  cmd->add_option("--threshold", a->threshold, "detection threshold on F")->capture_default_str();
  cmd->add_option("--refine", a->refine, "local refinement on soft label maps: on|off");
  cmd->add_option("--white-balance", a->white_balance, "grey-world white balance: on|off");
  cmd->add_option("--smart-start", a->smart_start, "blob-based seeding when lost: on|off");
  cmd->add_option("--verify", a->verify,
                  "verification stage (detected only when the pose explains both images, with "
                  "position_sigma_mm, rotation_sigma_deg or a reason): on|off (default off)");
  cmd->add_option("--overlay", a->overlay_dir, "write overlay_NNNN.png images to this folder");
  cmd->add_option("--label-maps", a->labels_dir,
                  "write labels_NNNN.png (the colour-class and brightness maps) to this folder");
  cmd->callback([a] { run(*a); });
});

}  // namespace
}  // namespace vdock::app
