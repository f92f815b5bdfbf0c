#include "experiment/connector_image_set.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "estimate/connector_pose.h"
#include "experiment/shard.h"
#include "sim/connector_trials.h"

namespace vdock::experiment {
namespace {

std::filesystem::path requireImageFile(const nlohmann::json& entry, const std::string& field,
                                       const std::string& id, const std::filesystem::path& dir,
                                       const std::string& source) {
  if (!entry.contains(field) || !entry[field].is_string() ||
      entry[field].get<std::string>().empty())
    throw InputError(source, id + "." + field, "expected the image's file name (a string)");
  const std::filesystem::path path = dir / entry[field].get<std::string>();
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path.string(), "",
                     "file not found (named by " + source + ", field '" + id + "." + field + "')");
  return path;
}

double cpuMsNow() {
  timespec c{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c);
  return c.tv_sec * 1e3 + c.tv_nsec * 1e-6;
}

nlohmann::json stats(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1)];
  };
  return {
      {"median", v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2])},
      {"p95", at(0.95)},
      {"mean", sum / v.size()},
      {"max", v.back()}};
}

}  // namespace

ConnectorImageSet readConnectorImageSet(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir))
    throw InputError(dir.string(), "", "not a directory (expected an RGB-D image set)");
  ConnectorImageSet set;
  set.dir = dir;
  for (const char* name : {"camera.yaml", "connector.json", "truth.json"})
    if (!std::filesystem::is_regular_file(dir / name))
      throw InputError((dir / name).string(), "", "file not found (every image set has one)");
  set.camera = readCamera(dir / "camera.yaml");
  set.model = readConnectorModel(dir / "connector.json");
  const std::string source = (dir / "truth.json").string();
  const nlohmann::json truth = readJsonFile(dir / "truth.json");
  if (!truth.is_object() || truth.empty())
    throw InputError(source, "", "expected an object mapping each view id to its truth");
  for (const auto& [id, entry] : truth.items()) {
    if (!entry.is_object())
      throw InputError(source, id, "expected an object (color, depth, T_camera_connector, ...)");
    ConnectorImageView v;
    v.id = id;
    v.color_path = requireImageFile(entry, "color", id, dir, source);
    v.depth_path = requireImageFile(entry, "depth", id, dir, source);
    v.T_camera_connector = requirePose(entry, "T_camera_connector", source, id + ".");
    if (!entry.contains("in_seed_range") || !entry["in_seed_range"].is_boolean())
      throw InputError(source, id + ".in_seed_range", "expected true or false");
    v.in_seed_range = entry["in_seed_range"].get<bool>();
    if (entry.contains("conditions")) {
      if (!entry["conditions"].is_object())
        throw InputError(source, id + ".conditions", "expected an object");
      v.conditions = entry["conditions"];
    }
    set.views.push_back(std::move(v));
  }
  return set;  // nlohmann::json objects iterate in key order: views sorted by id
}

RgbdImagePair readConnectorViewImages(const ConnectorImageSet& set,
                                      const ConnectorImageView& view) {
  RgbdImagePair p;
  const std::string cpath = view.color_path.string(), dpath = view.depth_path.string();
  p.color = cv::imread(cpath, cv::IMREAD_UNCHANGED);
  if (p.color.empty()) throw InputError(cpath, "", "cannot read as an image");
  if (p.color.depth() != CV_8U) throw InputError(cpath, "", "expected an 8-bit colour image");
  if (p.color.channels() == 4) cv::cvtColor(p.color, p.color, cv::COLOR_BGRA2BGR);
  if (p.color.channels() != 3 && p.color.channels() != 1)
    throw InputError(cpath, "", "expected a colour (3-channel) or grey image");
  if (p.color.cols != set.camera.width() || p.color.rows != set.camera.height())
    throw InputError(cpath, "",
                     "image is " + std::to_string(p.color.cols) + "x" +
                         std::to_string(p.color.rows) + " but camera.yaml is calibrated for " +
                         std::to_string(set.camera.width()) + "x" +
                         std::to_string(set.camera.height()));
  p.depth = cv::imread(dpath, cv::IMREAD_UNCHANGED);
  if (p.depth.empty()) throw InputError(dpath, "", "cannot read as an image");
  if (p.depth.channels() != 1 || p.depth.depth() != CV_16U)
    throw InputError(dpath, "", "expected a single-channel 16-bit depth image in mm");
  if (p.depth.size() != p.color.size())
    throw InputError(dpath, "",
                     "depth image is " + std::to_string(p.depth.cols) + "x" +
                         std::to_string(p.depth.rows) + " but the colour image is " +
                         std::to_string(p.color.cols) + "x" + std::to_string(p.color.rows) +
                         " (depth must be aligned to colour)");
  return p;
}

bool inSeed003Range(const Eigen::Isometry3d& T_camera_connector, double nominal_z_mm) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const Eigen::Vector3d d =
      T_camera_connector.translation() - Eigen::Vector3d(0.0, 0.0, nominal_z_mm);
  const Eigen::Vector3d a = T_camera_connector.linear().col(2);
  const double rx = std::atan2(-a.y(), a.z()) * kDeg;
  const double ry = std::asin(std::clamp(a.x(), -1.0, 1.0)) * kDeg;
  return d.cwiseAbs().maxCoeff() <= 100.0 && std::abs(rx) <= 5.0 && std::abs(ry) <= 5.0;
}

ConnectorViewScore scoreConnectorPose(const ConnectorDetection& detection,
                                      const ConnectorPose& pose, const ConnectorModel& model,
                                      const Eigen::Isometry3d& T_camera_connector_truth) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  ConnectorViewScore s;
  s.T_truth = T_camera_connector_truth;
  s.detected = detection.detected && pose.detected;
  s.reason = s.detected ? "" : detection.detected ? pose.reason : "no connector detected";
  s.depth_mode = pose.depth_mode;
  if (!s.detected) return s;
  s.depth_used = pose.depth_used;
  s.T_estimate = pose.T_camera_connector;
  s.position_error_mm = (s.T_estimate.translation() - s.T_truth.translation()).norm();
  s.attitude_error_deg = connectorAttitudeError(s.T_estimate, s.T_truth, model) * kDeg;
  s.position_sigma_mm = pose.position_sigma_mm;
  s.rotation_sigma_deg = pose.rotation_sigma_deg;
  s.slot_ambiguity = pose.slot_ambiguity;
  s.axis_error_deg = std::acos(std::clamp(
                         s.T_estimate.linear().col(2).dot(s.T_truth.linear().col(2)), -1.0, 1.0)) *
                     kDeg;
  return s;
}

ConnectorViewScore scoreConnectorView(const ConnectorDetectFn& detect, const RgbdImagePair& images,
                                      const PinholeCamera& camera, const ConnectorModel& model,
                                      const Eigen::Isometry3d& T_camera_connector_truth) {
  const double c0 = cpuMsNow();
  const auto t0 = std::chrono::steady_clock::now();
  const ConnectorDetection d = detect(images.color);
  const ConnectorPose pose = estimateConnectorPose(d, images.color, images.depth, camera, model);
  const double time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_ms = cpuMsNow() - c0;
  ConnectorViewScore s = scoreConnectorPose(d, pose, model, T_camera_connector_truth);
  s.time_ms = time_ms;
  s.cpu_ms = cpu_ms;
  return s;
}

nlohmann::json summarizeConnectorScores(const std::vector<ConnectorViewScore>& scores) {
  int detected = 0, within = 0, false_detections = 0, depth_used = 0;
  int in_sigma = 0, pos_in_sigma = 0, rot_in_sigma = 0;
  std::vector<double> pos, att, axis, ms, cpu, pos_sigma, rot_sigma;
  nlohmann::json modes = {{"plane", 0}, {"scale", 0}, {"none", 0}};
  nlohmann::json refusals = nlohmann::json::object();
  for (const ConnectorViewScore& s : scores) {
    ms.push_back(s.time_ms);
    cpu.push_back(s.cpu_ms);
    if (!s.detected) {
      // The reason without its numbers: views refused for the same cause count together.
      std::string why = s.reason.substr(0, s.reason.find_first_of("0123456789("));
      while (!why.empty() && (why.back() == ' ' || why.back() == '-')) why.pop_back();
      refusals[why] = refusals.value(why, 0) + 1;
      continue;
    }
    ++detected;
    in_sigma += s.withinSigmas();
    pos_in_sigma += s.positionWithinSigmas();
    rot_in_sigma += s.rotationWithinSigmas();
    pos_sigma.push_back(s.position_sigma_mm);
    rot_sigma.push_back(s.rotation_sigma_deg);
    if (!s.depth_mode.empty()) modes[s.depth_mode] = modes.value(s.depth_mode, 0) + 1;
    within += s.withinTolerance();
    false_detections += s.falseDetection();
    depth_used += s.depth_used;
    pos.push_back(s.position_error_mm);
    att.push_back(s.attitude_error_deg);
    axis.push_back(s.axis_error_deg);
  }
  const double n = static_cast<double>(scores.size());
  const auto rate = [&](int k) {
    return detected ? nlohmann::json(static_cast<double>(k) / detected) : nlohmann::json(nullptr);
  };
  return {{"views", scores.size()},
          {"detected", detected},
          {"within_10mm", within},
          {"recall", scores.empty() ? nlohmann::json(nullptr) : nlohmann::json(within / n)},
          {"false_detections", false_detections},
          {"false_detection_rate",
           scores.empty() ? nlohmann::json(nullptr) : nlohmann::json(false_detections / n)},
          {"depth_used", depth_used},
          {"depth_modes", modes},
          {"within_3_sigma_rate", rate(in_sigma)},
          {"position_within_3_sigma_rate", rate(pos_in_sigma)},
          {"rotation_within_3_sigma_rate", rate(rot_in_sigma)},
          {"position_sigma_mm", stats(pos_sigma)},
          {"rotation_sigma_deg", stats(rot_sigma)},
          {"refusals", refusals},
          {"position_error_mm", stats(pos)},
          {"attitude_error_deg", stats(att)},
          {"axis_error_deg", stats(axis)},
          {"time_ms", stats(ms)},
          {"cpu_ms", stats(cpu)}};
}

nlohmann::json summarizeConnectorScoresByRange(const std::vector<ConnectorViewScore>& scores) {
  std::vector<ConnectorViewScore> inside, outside;
  for (const ConnectorViewScore& s : scores) (s.in_seed_range ? inside : outside).push_back(s);
  return {{"all", summarizeConnectorScores(scores)},
          {"inside_seed_range", summarizeConnectorScores(inside)},
          {"outside_seed_range", summarizeConnectorScores(outside)}};
}

namespace {

// A rigid transform as its 3 x 4 matrix, row-major, numbers exact.
nlohmann::json isometryRow(const Eigen::Isometry3d& T) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(rowNumber(T.matrix()(r, c)));
  return j;
}

Eigen::Isometry3d isometryFromRow(const nlohmann::json& j, const std::string& source,
                                  const std::string& field) {
  if (!j.is_array() || j.size() != 12) throw InputError(source, field, "expected 12 numbers");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = rowDouble(j[static_cast<size_t>(r * 4 + c)]);
  return T;
}

}  // namespace

nlohmann::json connectorViewScoreJson(const ConnectorViewScore& s) {
  return {{"view_id", s.view_id},
          {"in_seed_range", s.in_seed_range},
          {"detected", s.detected},
          {"depth_used", s.depth_used},
          {"depth_mode", s.depth_mode},
          {"reason", s.reason},
          {"position_error_mm", rowNumber(s.position_error_mm)},
          {"attitude_error_deg", rowNumber(s.attitude_error_deg)},
          {"axis_error_deg", rowNumber(s.axis_error_deg)},
          {"position_sigma_mm", rowNumber(s.position_sigma_mm)},
          {"rotation_sigma_deg", rowNumber(s.rotation_sigma_deg)},
          {"slot_ambiguity", rowNumber(s.slot_ambiguity)},
          {"time_ms", rowNumber(s.time_ms)},
          {"cpu_ms", rowNumber(s.cpu_ms)},
          {"T_estimate", isometryRow(s.T_estimate)},
          {"T_truth", isometryRow(s.T_truth)}};
}

ConnectorViewScore connectorViewScoreFromJson(const nlohmann::json& j, const std::string& source) {
  ConnectorViewScore s;
  try {
    s.view_id = j.at("view_id").get<std::string>();
    s.in_seed_range = j.at("in_seed_range").get<bool>();
    s.detected = j.at("detected").get<bool>();
    s.depth_used = j.at("depth_used").get<bool>();
    s.depth_mode = j.at("depth_mode").get<std::string>();
    s.reason = j.at("reason").get<std::string>();
    s.position_error_mm = rowDouble(j.at("position_error_mm"));
    s.attitude_error_deg = rowDouble(j.at("attitude_error_deg"));
    s.axis_error_deg = rowDouble(j.at("axis_error_deg"));
    s.position_sigma_mm = rowDouble(j.at("position_sigma_mm"));
    s.rotation_sigma_deg = rowDouble(j.at("rotation_sigma_deg"));
    s.slot_ambiguity = rowDouble(j.at("slot_ambiguity"));
    s.time_ms = rowDouble(j.at("time_ms"));
    s.cpu_ms = rowDouble(j.at("cpu_ms"));
    s.T_estimate = isometryFromRow(j.at("T_estimate"), source, "T_estimate");
    s.T_truth = isometryFromRow(j.at("T_truth"), source, "T_truth");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, "", std::string("not a connector score row: ") + e.what());
  }
  return s;
}

}  // namespace vdock::experiment
