// `vdock evaluate-connector`: the classic detector and the connector pose on seeded
// rendered frames over a platform range; prints recall, pose errors against the
// simulator's truth and timing as one JSON object (the figures of issue 5).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <vector>

#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apps/vdock/command.h"
#include "estimate/connector_pose.h"
#include "learn/learned_connector_detector.h"
#include "sim/connector_trials.h"
#include "sim/rgbd_renderer.h"
#include "vision/connector_detector.h"
#include "vision/connector_projection.h"

namespace vdock::app {
namespace {

struct EvaluateArgs {
  int trials = 100;
  uint64_t seed = 1;
  int width = 640;
  ConnectorTrialRange range;
  std::string failures_dir;
  std::string detector = "classic", model;
  int threads = 1;
};

nlohmann::json stats(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  return {{"mean", sum / v.size()},
          {"median", v[v.size() / 2]},
          {"p95", v[std::min(v.size() - 1, static_cast<size_t>(0.95 * v.size()))]},
          {"max", v.back()}};
}

const CommandRegistration kEvaluate("evaluate-connector", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "evaluate-connector",
      "Connector detection (classic or learned) and pose on seeded rendered RGB-D frames: recall, "
      "errors, time");
  auto a = std::make_shared<EvaluateArgs>();
  cmd->add_option("--trials", a->trials, "number of frames")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "seed of the poses, light, texture and noise");
  cmd->add_option("--width", a->width, "640 or 1280")->check(CLI::IsMember({640, 1280}));
  cmd->add_option("--standoff", a->range.standoff_mm, "nominal distance, mm")
      ->check(CLI::Range(100.0, 3000.0));
  cmd->add_option("--translation", a->range.translation_mm,
                  "platform translation range, +-mm on each axis")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--tilt", a->range.tilt_deg, "platform rotation range, +-deg about each axis")
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--light-min", a->range.light_min, "dimmest light level")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--light-max", a->range.light_max, "brightest light level")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--detector", a->detector, "classic or learned")
      ->check(CLI::IsMember({"classic", "learned"}));
  cmd->add_option("--model", a->model,
                  "weights of the learned detector (default: data/models/connector_detector.pt)");
  cmd->add_option("--threads", a->threads, "torch threads of the learned detector")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--failures", a->failures_dir,
                  "write the overlay of every missed frame, or of a fused pose off by more than "
                  "1 mm or 1 deg, into this directory");
  cmd->callback([a] {
    const ConnectorModel model = seedConnector();
    const RgbdRenderer renderer(d435iSensor(a->width));
    const auto trials = seedRangeConnectorTrials(a->trials, a->seed, a->range, model);
    std::optional<LearnedConnectorDetector> learned;
    if (a->detector == "learned") {
      setTorchThreads(a->threads);
      learned = LearnedConnectorDetector::load(a->model.empty() ? defaultConnectorDetectorPath()
                                                                : std::filesystem::path(a->model));
    }
    int detected = 0, fused = 0, refined = 0, in_view = 0;
    std::vector<double> pos, att, axis, pnp_pos, pnp_att, ms, detect_ms;
    if (!a->failures_dir.empty()) std::filesystem::create_directories(a->failures_dir);
    nlohmann::json failures = nlohmann::json::array();
    for (size_t i = 0; i < trials.size(); ++i) {
      const ConnectorTrial& t = trials[i];
      const RgbdFrame f = renderer.render(t.scene, t.lighting, t.noise_seed);
      // Scoring only: is the front face's centre in the image at all?
      const bool visible =
          projectConnector(model, f.T_camera_connector, renderer.sensor().color).detected;
      in_view += visible;
      const auto t0 = std::chrono::steady_clock::now();
      ConnectorDetection d;
      if (learned) {
        const LearnedConnectorResult r = learned->detectWithDetails(f.color, model);
        d = r.detection;
        refined += r.refined;
      } else {
        d = detectConnectorClassic(f.color, model);
      }
      detect_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      const ConnectorPose p =
          estimateConnectorPose(d, f.color, f.depth, renderer.sensor().color, model);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      auto fail = [&](const std::string& why) {
        failures.push_back({{"trial", i}, {"why", why}, {"centre_in_view", visible}});
        if (a->failures_dir.empty()) return;
        cv::Mat overlay = f.color.clone();
        drawConnectorDetection(&overlay, d);
        cv::imwrite(a->failures_dir + "/trial_" + std::to_string(i) + ".png", overlay);
      };
      if (!d.detected || !p.valid) {
        fail("not detected");
        continue;
      }
      ++detected;
      const Eigen::Isometry3d& truth = f.T_camera_connector;
      pnp_pos.push_back((p.T_camera_connector_pnp.translation() - truth.translation()).norm());
      pnp_att.push_back(connectorAttitudeError(p.T_camera_connector_pnp, truth, model) * 180 /
                        std::numbers::pi);
      if (!p.depth_used) continue;
      ++fused;
      pos.push_back((p.T_camera_connector.translation() - truth.translation()).norm());
      att.push_back(connectorAttitudeError(p.T_camera_connector, truth, model) * 180 /
                    std::numbers::pi);
      axis.push_back(
          std::acos(std::clamp(p.T_camera_connector.linear().col(2).dot(truth.linear().col(2)),
                               -1.0, 1.0)) *
          180 / std::numbers::pi);
      if (pos.back() > 1.0 || att.back() > 1.0)
        fail("pose off by " + std::to_string(pos.back()) + " mm, " + std::to_string(att.back()) +
             " deg");
    }
    nlohmann::json out = {{"detector", a->detector},
                          {"trials", a->trials},
                          {"centre_in_view", in_view},
                          {"detected", detected},
                          {"recall", static_cast<double>(detected) / a->trials},
                          {"depth_fused", fused},
                          {"position_error_mm", stats(pos)},
                          {"attitude_error_deg", stats(att)},
                          {"axis_error_deg", stats(axis)},
                          {"pnp_only_position_error_mm", stats(pnp_pos)},
                          {"pnp_only_attitude_error_deg", stats(pnp_att)},
                          {"time_ms", stats(ms)},
                          {"detect_time_ms", stats(detect_ms)},
                          {"failures", failures},
                          {"range",
                           {{"standoff_mm", a->range.standoff_mm},
                            {"translation_mm", a->range.translation_mm},
                            {"tilt_deg", a->range.tilt_deg},
                            {"light", {a->range.light_min, a->range.light_max}},
                            {"width", a->width}}}};
    if (learned) {
      out["model"] = learned->path().string();
      out["refined"] = refined;  // detections from the sub-pixel edges (else the network's)
      out["torch_threads"] = a->threads;
    }
    std::cout << out.dump() << "\n";
  });
});

}  // namespace
}  // namespace vdock::app
