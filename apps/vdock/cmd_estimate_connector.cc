// `vdock estimate-connector`: the refuelling connector's pose T_camera_connector from
// one RGB-D frame (colour PNG plus 16-bit depth PNG in mm aligned to it), printed as
// one JSON object. `vdock render-connector`: a simulated D435i frame of the connector
// with its ground truth, to make inputs for the former.

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "estimate/connector_pose.h"
#include "geometry/se3.h"
#include "learn/learned_connector_detector.h"
#include "sim/rgbd_renderer.h"
#include "target/connector_model.h"
#include "vision/connector_detector.h"
#include "vision/connector_detector_depth.h"

namespace vdock::app {
namespace {

nlohmann::json poseJson(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d t = T.translation();
  const Eigen::Quaterniond q(T.linear());
  return {{"position_mm", {t.x(), t.y(), t.z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

cv::Mat readColor(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "file not found");
  cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw InputError(path, "", "cannot read as an image");
  if (img.depth() != CV_8U) throw InputError(path, "", "expected an 8-bit colour image");
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (img.channels() != 3 && img.channels() != 1)
    throw InputError(path, "", "expected a colour (3-channel) or grey image");
  return img;
}

cv::Mat readDepth(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "file not found");
  const cv::Mat d = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (d.empty()) throw InputError(path, "", "cannot read as an image");
  if (d.channels() != 1)
    throw InputError(path, "",
                     "expected a single-channel 16-bit depth image in mm, got " +
                         std::to_string(d.channels()) + " channels");
  if (d.depth() != CV_16U)
    throw InputError(path, "",
                     d.depth() == CV_8U ? "expected a 16-bit depth image in mm, got an 8-bit image"
                                        : "expected a 16-bit unsigned depth image in mm");
  return d;
}

Eigen::Vector3d parseTriple(const std::string& text, const std::string& option) {
  std::stringstream ss(text);
  Eigen::Vector3d v;
  char comma = 0;
  if (!(ss >> v.x() >> comma >> v.y() >> comma >> v.z()) || !v.allFinite())
    throw InputError(option, "", "expected three numbers separated by commas, got '" + text + "'");
  return v;
}

struct EstimateArgs {
  std::string rgbd, connector, color, depth, detector = "classic", overlay, model;
  int repeat = 1;
  int threads = 1;
};

const CommandRegistration kEstimate("estimate-connector", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "estimate-connector",
      "Pose of the refuelling connector in the camera frame from one RGB-D frame (JSON)");
  auto a = std::make_shared<EstimateArgs>();
  cmd->add_option("--rgbd", a->rgbd,
                  "colour camera calibration (OpenCV FileStorage: image_width, "
                  "image_height, K, D)")
      ->required();
  cmd->add_option("--connector", a->connector, "connector model (JSON)")->required();
  cmd->add_option("--color", a->color, "colour image (PNG)")->required();
  cmd->add_option("--depth", a->depth,
                  "depth image aligned to the colour image: 16-bit PNG in mm, 0 = no data "
                  "(without it the pose is from the colour image only)");
  cmd->add_option("--detector", a->detector, "classic (OpenCV rim and slot detector) or learned")
      ->check(CLI::IsMember({"classic", "learned"}));
  cmd->add_option("--model", a->model,
                  "weights of the learned detector (default: data/models/connector_detector.pt, "
                  "see vdock train-detector)");
  cmd->add_option("--threads", a->threads, "torch threads of the learned detector")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--overlay", a->overlay, "write the detection drawn on the colour image here");
  cmd->add_option("--repeat", a->repeat,
                  "process the frame this many times; time_ms and cpu_ms are the last run's "
                  "(warm from the second run on), first_frame_cpu_ms the first run's (with "
                  "one-time costs inside detection and pose), startup_cpu_ms the process's "
                  "CPU before it (start, libraries, model, files)")
      ->check(CLI::Range(1, 1000));
  cmd->callback([a] {
    const PinholeCamera cam = readCamera(a->rgbd);
    const ConnectorModel model = readConnectorModel(a->connector);
    std::optional<LearnedConnectorDetector> learned;
    if (a->detector == "learned") {
      setTorchThreads(a->threads);
      learned = LearnedConnectorDetector::load(a->model.empty() ? defaultConnectorDetectorPath()
                                                                : std::filesystem::path(a->model));
    }
    const cv::Mat color = readColor(a->color);
    if (color.cols != cam.width() || color.rows != cam.height())
      throw InputError(a->color, "",
                       "image is " + std::to_string(color.cols) + "x" + std::to_string(color.rows) +
                           " but " + a->rgbd + " is calibrated for " + std::to_string(cam.width()) +
                           "x" + std::to_string(cam.height()));
    cv::Mat depth;
    if (!a->depth.empty()) {
      depth = readDepth(a->depth);
      if (depth.size() != color.size())
        throw InputError(a->depth, "",
                         "depth image is " + std::to_string(depth.cols) + "x" +
                             std::to_string(depth.rows) + " but the colour image is " +
                             std::to_string(color.cols) + "x" + std::to_string(color.rows) +
                             " (depth must be aligned to colour)");
    }
    ConnectorDetection det;
    ConnectorPose pose;
    double time_ms = 0, cpu_ms = 0, first_cpu_ms = 0;
    auto ms = [](const timespec& t) { return t.tv_sec * 1e3 + t.tv_nsec * 1e-6; };
    timespec start{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &start);  // the process's CPU so far
    for (int run = 0; run < a->repeat; ++run) {
      timespec c0{}, c1{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
      const auto t0 = std::chrono::steady_clock::now();
      det = learned         ? learned->detect(color, model)
            : depth.empty() ? detectConnectorClassic(color, model)
                            : detectConnectorClassicWithDepth(color, depth, cam, model);
      pose = estimateConnectorPose(det, color, depth, cam, model);
      time_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
      cpu_ms = ms(c1) - ms(c0);
      if (run == 0) first_cpu_ms = cpu_ms;
    }
    if (!a->overlay.empty()) {
      cv::Mat overlay = color.channels() == 3 ? color.clone() : cv::Mat();
      if (overlay.empty()) cv::cvtColor(color, overlay, cv::COLOR_GRAY2BGR);
      drawConnectorDetection(&overlay, det);
      if (pose.valid) {
        // The pose's rim and bore (red): what the estimate says, whatever the detection drew.
        for (const double r : {model.outerRadiusMm(), model.boreRadiusMm()}) {
          std::vector<cv::Point> ring;
          for (int k = 0; k < 72; ++k) {
            const double t = 2 * std::numbers::pi * k / 72;
            const Eigen::Vector2d uv = cam.project(
                pose.T_camera_connector * Eigen::Vector3d(r * std::cos(t), r * std::sin(t), 0));
            ring.emplace_back(cvRound(uv.x()), cvRound(uv.y()));
          }
          cv::polylines(overlay, ring, true, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
        }
      }
      if (!cv::imwrite(a->overlay, overlay)) throw InputError(a->overlay, "", "cannot write");
    }
    const bool detected = det.detected && pose.detected;
    nlohmann::json out = {{"detected", detected}};
    if (detected) {
      out.update(poseJson(pose.T_camera_connector));
      out["position_sigma_mm"] = pose.position_sigma_mm;
      out["rotation_sigma_deg"] = pose.rotation_sigma_deg;
      out["depth_used"] = pose.depth_used;
      out["score"] = det.score;
      out["reprojection_rms_px"] = pose.reprojection_rms_px;
    } else {
      out["position_mm"] = nullptr;
      out["quaternion_wxyz"] = nullptr;
      out["reason"] = det.detected ? pose.reason : "no connector detected";
    }
    // Which depth result the pose took ("plane", "scale" or "none") and why not the plane.
    if (det.detected) {
      out["depth_mode"] = pose.depth_mode;
      out["depth_reason"] = pose.depth_reason;
      out["slot_reason"] = pose.slot_reason;
      out["slot_significance"] = pose.slot_significance;
      out["slot_ambiguity"] = pose.slot_ambiguity;
      out["edges"] = pose.edges;
    }
    // Costs (process CPU over all threads): start-up, the first frame, the last frame.
    out["time_ms"] = time_ms;  // wall clock, detection + pose (no file reading), last run
    out["cpu_ms"] = cpu_ms;    // last run: warm with --repeat 2 or more
    out["first_frame_cpu_ms"] = first_cpu_ms;
    out["startup_cpu_ms"] = ms(start);  // before the first frame: start, libraries, model, files
    out["repeat"] = a->repeat;
    std::cout << out.dump() << "\n";
  });
});

struct RenderArgs {
  std::string out, connector, position = "0,0,400", ypr = "0,0,0";
  double light = 1.0, tank_offset = 30.0;
  uint64_t seed = 1;
  int width = 640;
};

const CommandRegistration kRender("render-connector", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "render-connector",
      "Simulated D435i frame of the refuelling connector: colour.png, depth.png (16-bit mm), "
      "camera.yaml, connector.json, truth.json");
  auto a = std::make_shared<RenderArgs>();
  cmd->add_option("--out", a->out, "output directory (created)")->required();
  cmd->add_option("--connector", a->connector, "connector model (JSON); default: seed 003's");
  cmd->add_option("--position", a->position, "connector origin in the camera frame, mm: x,y,z");
  cmd->add_option("--ypr", a->ypr,
                  "connector attitude in the camera frame, degrees: yaw,pitch,roll "
                  "(R = Rz(yaw) Ry(pitch) Rx(roll); 0,0,0 faces the camera)");
  cmd->add_option("--light", a->light, "light level, 0.15 (dim) to 2 (bright)")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--tank-offset", a->tank_offset,
                  "how far the connector stands out of the tank face, mm")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--seed", a->seed, "noise and texture seed");
  cmd->add_option("--width", a->width, "640 (640x480) or 1280 (1280x720)")
      ->check(CLI::IsMember({640, 1280}));
  cmd->callback([a] {
    constexpr double kDeg = std::numbers::pi / 180.0;
    ConnectorScene scene;
    if (!a->connector.empty()) scene.connector = readConnectorModel(a->connector);
    const Eigen::Vector3d p = parseTriple(a->position, "--position");
    const Eigen::Vector3d ypr = parseTriple(a->ypr, "--ypr") * kDeg;
    scene.T_camera_connector.linear() = rotationFromYawPitchRoll(ypr.x(), ypr.y(), ypr.z());
    scene.T_camera_connector.translation() = p;
    scene.tank_face_offset_mm = a->tank_offset;
    scene.texture_seed = a->seed;
    Lighting light;
    light.level = a->light;
    const RgbdRenderer renderer(d435iSensor(a->width));
    const RgbdFrame f = renderer.render(scene, light, a->seed);
    const std::filesystem::path dir(a->out);
    std::filesystem::create_directories(dir);
    if (!cv::imwrite((dir / "colour.png").string(), f.color) ||
        !cv::imwrite((dir / "depth.png").string(), f.depth))
      throw InputError(a->out, "", "cannot write images");
    writeCamera(dir / "camera.yaml", renderer.sensor().color);
    writeConnectorModel(dir / "connector.json", scene.connector);
    nlohmann::json truth = {
        {"T_camera_connector", poseJson(f.T_camera_connector)},
        {"T_camera_connector_canonical",
         poseJson(canonicalConnectorPose(f.T_camera_connector, scene.connector))},
        {"note", "canonical: the slot-symmetric equivalent pose vdock estimate-connector reports"},
        {"light", a->light},
        {"seed", a->seed},
        {"tank_offset_mm", a->tank_offset},
        {"width", a->width}};
    writeJsonFile(dir / "truth.json", truth);
    std::cout << truth.dump() << "\n";
  });
});

}  // namespace
}  // namespace vdock::app
