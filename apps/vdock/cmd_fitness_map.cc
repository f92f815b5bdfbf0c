// `vdock fitness-map`: the fitness F (F_hue, F_Bd) of one stereo pair on a grid over two
// pose coordinates around a pose (estimate/rmga/fitness_map.h), written as map.csv, a
// pm3d surface in the style of seed 002's Fig. 13 (II) and a heat map
// (experiment/fitness_map_figure.h), both marking the estimator's pose, the grid's
// maximum and the true pose when given. Prints the peak and its position as one JSON
// object. Every input is checked before anything is computed; the files are written
// into a hidden folder beside --out and moved into it only when all of them are done,
// so a failure leaves no half-written result.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "estimate/rmga/fitness_map.h"
#include "estimate/rmga/rmga_estimator.h"
#include "experiment/fitness_map_figure.h"
#include "experiment/gnuplot_plot.h"
#include "geometry/se3.h"
#include "io/image_source.h"
#include "target/marker_model.h"

namespace vdock::app {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct FitnessMapArgs {
  std::string calib, marker, left, right, out, around = "estimate", axes = "x,y", truth;
  std::vector<double> range, step;
  int truth_frame = 0;
  int generations = 9;
  uint64_t seed = 1;
};

// "x,y,z,yaw,pitch,roll" (mm, deg; R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Isometry3d parseAroundPose(const std::string& text) {
  const std::string expected =
      "expected 'estimate' or six numbers x,y,z,yaw,pitch,roll (mm, deg), got '" + text + "'";
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(d))
      throw InputError("--around", "", expected);
    v.push_back(d);
  }
  if (v.size() != 6 || text.back() == ',') throw InputError("--around", "", expected);
  if (v[2] <= 0)
    throw InputError("--around", "",
                     "the marker must be in front of the camera (z > 0), got z = " +
                         std::to_string(v[2]) + " mm");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationFromYawPitchRoll(v[3] * kDeg, v[4] * kDeg, v[5] * kDeg);
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

// The true pose: "T_left_marker" at the top (data/example/truth.json) or
// frames[N].T_left_marker (vdock render's truth.json).
Eigen::Isometry3d readTruth(const std::string& path, int frame) {
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_object()) throw InputError(path, "", "expected a JSON object");
  if (j.contains("T_left_marker")) return requirePose(j, "T_left_marker", path);
  if (j.contains("frames")) {
    const auto& frames = j["frames"];
    if (!frames.is_array() || frame < 0 || frame >= static_cast<int>(frames.size()))
      throw InputError(
          path, "frames",
          "expected an array with a frame " + std::to_string(frame) + " (--truth-frame)");
    return requirePose(frames[frame], "T_left_marker", path,
                       "frames[" + std::to_string(frame) + "].");
  }
  throw InputError(path, "T_left_marker",
                   "missing (expected T_left_marker or frames[N].T_left_marker)");
}

void checkMapImageSize(const cv::Mat& img, const PinholeCamera& cam, const std::string& name,
                       const std::string& calib, const std::string& which) {
  if (img.cols != cam.width() || img.rows != cam.height())
    throw InputError(name, "",
                     "image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                         " but the calibration " + calib + " gives " + std::to_string(cam.width()) +
                         "x" + std::to_string(cam.height()) + " for the " + which + " camera");
}

// Default grid per axis: +-50 mm or +-50 deg (a whole turn about a sphere axis) in 100 steps.
double defaultHalfRange(const PoseAxis& a) {
  return a.kind == PoseAxis::Kind::kTurn ? 180.0 : 50.0;
}

nlohmann::json positionOn(const FitnessMapSpec& spec, double u, double v) {
  return {{spec.axes[0].columnName(), u}, {spec.axes[1].columnName(), v}};
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void runFitnessMap(const FitnessMapArgs& a) {
  // Inputs first: nothing is computed or written until all of them are good.
  const StereoRig rig = readStereoRig(a.calib);
  const MarkerModel model = readMarkerModel(a.marker);
  FitnessMapSpec spec;
  spec.axes = parsePoseAxisPair(a.axes, model, "--axes");
  for (int k = 0; k < 2; ++k) {
    spec.half_range[k] = a.range.empty() ? defaultHalfRange(spec.axes[k]) : a.range[k];
    spec.step[k] = a.step.empty() ? spec.half_range[k] / 50.0 : a.step[k];
  }
  const bool around_estimate = a.around == "estimate";
  if (!around_estimate) spec.T_centre = parseAroundPose(a.around);
  std::string field, error;
  if (!spec.isValid(model, &field, &error))
    throw InputError(
        field == "half_range" ? "--range" : (field == "step" ? "--step" : "--" + field), "", error);
  std::optional<Eigen::Isometry3d> truth;
  if (!a.truth.empty()) truth = readTruth(a.truth, a.truth_frame);
  const cv::Mat left = readImageBgr(a.left), right = readImageBgr(a.right);
  checkMapImageSize(left, rig.left, a.left, a.calib, "left");
  checkMapImageSize(right, rig.right, a.right, a.calib, "right");
  const std::filesystem::path out(a.out);
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw InputError(a.out, "", "exists and is not a folder");
  if (!gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");

  auto t0 = std::chrono::steady_clock::now();
  RmgaOptions ro;
  ro.search.generations = a.generations;
  ro.search.seed = a.seed;
  RmgaEstimator rmga(rig, model, ro);
  const PoseEstimate e = rmga.estimate(left, right);
  const double estimate_ms = msSince(t0);
  if (around_estimate) spec.T_centre = e.T_left_marker;

  // Label maps of the whole frames (the estimator's classifier and options), then the grid.
  t0 = std::chrono::steady_clock::now();
  LabelMap left_labels, right_labels;
  computeLabelMap(left, rmga.classifier(), ro.labels, &left_labels);
  computeLabelMap(right, rmga.classifier(), ro.labels, &right_labels);
  MarkerFitness fitness(rig, model);
  fitness.setFrame(&left_labels, &right_labels);
  const double labels_ms = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  const FitnessMap map = computeFitnessMap(fitness, spec);
  const double map_ms = msSince(t0);

  std::vector<FitnessMapMark> marks = {
      fitnessMapMark(map, fitness, e.T_left_marker, FitnessMapMark::Kind::kEstimate,
                     std::string("estimator") + (e.detected ? "" : " (not detected)")),
      fitnessMapPeakMark(map)};
  if (truth)
    marks.push_back(fitnessMapMark(map, fitness, *truth, FitnessMapMark::Kind::kTruth, "truth"));

  const Eigen::Vector3d c = spec.T_centre.translation();
  const Eigen::Vector3d ypr = yawPitchRoll(spec.T_centre.linear()) / kDeg;
  nlohmann::json j;
  j["axes"] = {spec.axes[0].name, spec.axes[1].name};
  j["grid"] = {{"count", {map.u.size(), map.v.size()}},
               {"half_range", {spec.half_range[0], spec.half_range[1]}},
               {"step", {spec.step[0], spec.step[1]}},
               {"units", {spec.axes[0].unit(), spec.axes[1].unit()}}};
  j["centre"] = {{"from", around_estimate ? "estimate" : "--around"},
                 {"position_mm", {c.x(), c.y(), c.z()}},
                 {"ypr_deg", {ypr.x(), ypr.y(), ypr.z()}}};
  j["peak"] = {{"fitness", map.peak.total},
               {"fitness_hue", map.peak.hue},
               {"fitness_brightness", map.peak.brightness},
               {"at", positionOn(spec, map.u[map.peak_i], map.v[map.peak_j])},
               {"T_left_marker", poseToJson(map.T_peak)}};
  j["estimate"] = {{"detected", e.detected},
                   {"fitness", e.fitness},
                   {"fitness_on_map_labels", marks[0].fitness},
                   {"at", positionOn(spec, marks[0].u, marks[0].v)},
                   {"T_left_marker", poseToJson(e.T_left_marker)}};
  if (truth)
    j["truth"] = {
        {"fitness", marks[2].fitness},
        {"at", positionOn(spec, marks[2].u, marks[2].v)},
        {"peak_minus_truth", {map.u[map.peak_i] - marks[2].u, map.v[map.peak_j] - marks[2].v}},
        {"T_left_marker", poseToJson(*truth)}};
  j["time_ms"] = {{"estimate", estimate_ms}, {"label_maps", labels_ms}, {"map", map_ms}};

  // Everything into a hidden folder beside --out, then moved in.
  const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : ".";
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw InputError(a.out, "", "cannot create the parent folder: " + ec.message());
  const std::filesystem::path staging =
      parent / ("." + out.filename().string() + ".partial-" + std::to_string(getpid()));
  std::filesystem::remove_all(staging, ec);
  std::filesystem::create_directories(staging, ec);
  if (ec) throw InputError(a.out, "", "cannot create a folder beside it: " + ec.message());
  try {
    FitnessMapFigureOptions fo;
    char title[200];
    std::snprintf(title, sizeof title, "fitness over %s and %s around the %s",
                  spec.axes[0].name.c_str(), spec.axes[1].name.c_str(),
                  around_estimate ? "estimator's pose" : "given pose");
    fo.title = title;
    std::vector<std::string> files = writeFitnessMapFiles(staging, map, marks, fo);
    files.push_back("fitness_map.json");
    j["files"] = files;
    j["out"] = a.out;
    writeJsonFile(staging / "fitness_map.json", j);
    std::filesystem::create_directories(out);
    for (const std::string& f : files) std::filesystem::rename(staging / f, out / f);
    std::filesystem::remove_all(staging);
  } catch (...) {
    std::filesystem::remove_all(staging, ec);
    throw;
  }
  std::cout << j.dump() << std::endl;
}

const CommandRegistration kFitnessMap("fitness-map", [](CLI::App& root) {
  auto a = std::make_shared<FitnessMapArgs>();
  auto* cmd = root.add_subcommand(
      "fitness-map",
      "The fitness F (F_hue, F_Bd) of one stereo pair on a grid over two pose coordinates "
      "(seed 002 Fig. 13): map.csv, a surface and a heat map (PNG); prints the peak as JSON");
  cmd->add_option("--calib", a->calib, "stereo calibration (OpenCV YAML/JSON)")->required();
  cmd->add_option("--marker", a->marker, "marker model (JSON)")->required();
  cmd->add_option("--left", a->left, "left image")->required();
  cmd->add_option("--right", a->right, "right image")->required();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--around", a->around,
                  "the map's centre: estimate (the RM-GA's pose on the pair) or "
                  "x,y,z,yaw,pitch,roll (mm, deg; left camera frame, R = Rz Ry Rx)")
      ->capture_default_str();
  cmd->add_option("--axes", a->axes,
                  "two of x, y, z (mm), yaw, pitch, roll (deg) and A-B (the turn about the axis "
                  "through spheres A and B, by colour or index; deg)")
      ->capture_default_str();
  cmd->add_option("--range", a->range,
                  "half ranges A B of the two axes around the centre (mm or deg; default 50, "
                  "180 for a turn)")
      ->expected(2);
  cmd->add_option("--step", a->step, "steps A B (mm or deg; default: half range / 50)")
      ->expected(2);
  cmd->add_option("--truth", a->truth,
                  "truth JSON (T_left_marker, or frames[N].T_left_marker as vdock render writes)");
  cmd->add_option("--truth-frame", a->truth_frame, "frame N of a truth file with frames")
      ->capture_default_str();
  cmd->add_option("--generations", a->generations, "RM-GA generations for the estimate")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "RM-GA random seed")->capture_default_str();
  cmd->callback([a] { runFitnessMap(*a); });
});

}  // namespace
}  // namespace vdock::app
