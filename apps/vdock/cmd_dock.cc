// `vdock dock --scenario FILE --out DIR [--video]`: one closed-loop docking run. The ROV's
// stereo cameras are rendered by the simulator from its true pose, the RM-GA estimates
// the marker pose from the images, and the seed's state machine and P(D) controller
// drive the thrusters (src/experiment/rendered_stereo_perception.h). Prints a progress
// line per simulated second and writes into DIR: log.csv, summary.json, scenario.json
// (the scenario as understood), docking_time_series.png, docking_trajectory_3d.png
// (with their data and gnuplot script), and with --video video.mp4 (or video.avi).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/vdock/command.h"
#include "control/docking_loop.h"
#include "control/docking_scenario.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/docking_plots.h"
#include "experiment/docking_summary.h"
#include "experiment/docking_video.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/rendered_stereo_perception.h"

#include <opencv2/core.hpp>

namespace vdock::app {
namespace {

struct DockArgs {
  std::string scenario;
  std::string out;
  bool video = false;
  int threads = 1;
};

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void runDock(const DockArgs& args) {
  const DockingScenario scenario = readDockingScenario(args.scenario);
  const std::filesystem::path out(args.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(args.out, "", "cannot create output folder: " + ec.message());
  if (!gnuplotAvailable())  // fail before the run, not after it
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");
  writeJsonFile(out / "scenario.json", dockingScenarioToJson(scenario));

  // One core by default: the speed target is stated for one core, and on a shared machine
  // OpenCV's worker threads only compete with each other.
  cv::setNumThreads(args.threads);
  RenderedStereoPerception perception(scenario);
  std::unique_ptr<DockingVideo> video;
  if (args.video) {
    video = std::make_unique<DockingVideo>(out / "video", scenario.frame_rate_hz, perception.rig(),
                                           perception.markerModel());
    if (!video->note().empty()) std::cout << "note: " << video->note() << "\n";
  }

  std::cout << "docking: " << args.scenario << " (" << scenario.turbidity_ftu << " FTU, "
            << scenario.illuminanceAt(0) << " lx, " << scenario.generations_per_frame
            << " generations/frame, timeout " << scenario.timeout_s << " s)\n";
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = processCpuSeconds();
  auto wallSeconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  int next_report_s = 0;
  DockingState last_state = DockingState::kSearch;
  DockingLoop loop(scenario, perception);
  const DockingRunResult result = loop.run([&](const DockingLogRow& row) {
    if (video) video->add(perception.lastFrame(), row);
    const bool changed = row.state != last_state;
    last_state = row.state;
    if (row.time_s + 1e-9 < next_report_s && !changed) return;
    if (row.time_s + 1e-9 >= next_report_s) next_report_s = static_cast<int>(row.time_s) + 1;
    char line[256];
    std::snprintf(line, sizeof line,
                  "t = %5.1f s  %-16s F = %.2f  true x %5.0f y %5.0f z %5.0f mm yaw %5.1f deg"
                  "   (wall %.1f s)%s\n",
                  row.time_s, dockingStateName(row.state), row.fitness, row.true_relative.x,
                  row.true_relative.y, row.true_relative.z, row.true_relative.yaw * 180 / M_PI,
                  wallSeconds(), changed ? "  <- state change" : "");
    std::cout << line << std::flush;
  });
  DockingRunCost cost;
  cost.wall_s = wallSeconds();
  cost.render_ms_total = perception.totalRenderMs();
  cost.estimate_ms_total = perception.totalEstimateMs();
  cost.cpu_s = processCpuSeconds() - cpu_start;
  cost.render_cpu_ms_total = perception.totalRenderCpuMs();
  cost.estimate_cpu_ms_total = perception.totalEstimateCpuMs();

  writeDockingLogCsv(out / "log.csv", result.log);
  nlohmann::json summary = dockingSummaryJson(scenario, result, cost);
  {
    const double n = std::max<size_t>(1, result.log.size());
    auto perFrame = [n](const sim::RenderTimings& st) {
      return nlohmann::json{{"setup", st.setup_ms / n},     {"background", st.background_ms / n},
                            {"objects", st.objects_ms / n}, {"scatter", st.scatter_ms / n},
                            {"compose", st.compose_ms / n}, {"sensor", st.sensor_ms / n}};
    };
    summary["render_stages_ms_per_frame"] = perFrame(perception.totalRenderStages());
    summary["render_stages_cpu_ms_per_frame"] = perFrame(perception.totalRenderCpuStages());
    std::cout << "render stages (CPU ms per frame): "
              << summary["render_stages_cpu_ms_per_frame"].dump() << "\n";
  }
  if (video) {
    summary["video"] = video->path().filename().string();
    if (!video->note().empty()) summary["video_note"] = video->note();
  }
  writeJsonFile(out / "summary.json", summary);
  writeDockingPlots(out, scenario, result.log);

  char line[512];
  std::snprintf(
      line, sizeof line,
      "%s at t = %.2f s (final state %s; by the estimate: %s%s); %.1f s simulated in %.1f s wall: "
      "%.2fx "
      "real time (render %.1f ms, RM-GA %.1f ms per frame, wall)\n"
      "CPU: %.1f s = %.2fx real time on one core (render %.1f ms, RM-GA %.1f ms per frame, "
      "CPU)\n",
      result.docked ? "DOCKED (true pose within the dock's tolerance)"
                    : "NOT docked (true pose outside the dock's tolerance)",
      result.docked ? result.dock_time_s : result.simulated_s, dockingStateName(result.final_state),
      result.docked_by_estimate ? "docked" : "not docked",
      result.docked == result.docked_by_estimate ? "" : ", DISAGREES with the true pose",
      result.simulated_s, cost.wall_s, summary["realtime_ratio"].get<double>(),
      summary["render_ms_per_frame"].get<double>(), summary["estimate_ms_per_frame"].get<double>(),
      cost.cpu_s, summary["realtime_ratio_cpu"].get<double>(),
      summary["render_cpu_ms_per_frame"].get<double>(),
      summary["estimate_cpu_ms_per_frame"].get<double>());
  std::cout << line << "wrote " << out.string()
            << "/{log.csv, summary.json, docking_time_series.png, docking_trajectory_3d.png"
            << (video ? ", " + video->path().filename().string() : std::string()) << "}\n";
}

const CommandRegistration kDock("dock", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "dock", "One closed-loop ROV docking run: rendered stereo + RM-GA + seed controller");
  auto args = std::make_shared<DockArgs>();
  cmd->add_option("--scenario", args->scenario, "docking scenario (JSON, data/scenarios/)")
      ->required();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_flag("--video", args->video, "also write an MP4 of both camera views with overlays");
  cmd->add_option("--threads", args->threads, "OpenCV threads (default 1: the one-core target)")
      ->check(CLI::Range(1, 64));
  cmd->callback([args] { runDock(*args); });
});

}  // namespace
}  // namespace vdock::app
