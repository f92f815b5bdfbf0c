// `vdock dock --scenario FILE --out DIR [--video]`: one closed-loop docking run. The ROV's
// stereo cameras are rendered by the simulator from its true pose, the RM-GA estimates
// the marker pose from the images, and the seed's state machine and P(D) controller
// drive the thrusters (src/experiment/rendered_stereo_perception.h). Prints a progress
// line per simulated second and writes into DIR: log.csv, summary.json, scenario.json
// (the scenario as understood), docking_time_series.png, docking_trajectory_3d.png
// (with their data and gnuplot script), and with --video video.mp4 (or video.avi).
//
// With --vehicle mavlink:URL the loop runs on the wall clock against a real vehicle
// (control/live_docking_loop.h, vehicle/mavlink_vehicle.h): the cameras come from --left /
// --right (image, printf sequence paced at --fps, video, camera:N; or, as a test aid with
// `vdock sim-vehicle`, --render-from-vehicle-pose); the scenario still supplies controller,
// thresholds, calibration and marker (--calib / --marker override the last two). It prints
// a line a second (state, fitness, estimate, MANUAL_CONTROL sent, link) and writes into DIR:
// scenario.json, log.csv (one row a period), summary.json (how it ended, the link's
// counters and rates), and with --record frames/ + estimates.jsonl (replayable with
// `vdock estimate` and `vdock dock --left DIR/frames/L_%06d.png ...`). Ctrl-C, the end of
// the input, Docked/Aborted and a lost vehicle heartbeat all end it with neutral commands,
// then a disarm if vdock armed; a lost vehicle exits with status 3 after writing the files.

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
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
#include "experiment/live_observations.h"
#include "experiment/rendered_stereo_perception.h"
#include "io/mavlink/mavlink_link.h"
#include "sim/scene.h"
#include "vehicle/mavlink_vehicle.h"

#include <opencv2/core.hpp>

namespace vdock::app {
namespace {

struct DockArgs {
  std::string scenario;
  std::string out;
  bool video = false;
  int threads = 1;
  // The live loop against a vehicle (--vehicle).
  std::string vehicle, left, right, calib, marker, capture;
  double fps = 0;  // 0: the scenario's frame rate
  bool arm = false, record = false, render_from_vehicle_pose = false;
  double duration_s = 0, connect_timeout_s = 10, vehicle_timeout_s = 3;
};

std::atomic<bool> g_dock_interrupted{false};
extern "C" void onDockSignal(int) { g_dock_interrupted = true; }

// Ctrl-C and SIGTERM set the flag for the loop instead of killing the process, for as long
// as this lives (the loop then sends neutral and disarms).
// The operator's line: due once per simulated (or wall) second and on every state change.
class ReportGate {
 public:
  bool due(double time_s, DockingState state, bool* changed) {
    *changed = state != last_state_;
    last_state_ = state;
    const bool second = time_s + 1e-9 >= next_report_s_;
    if (second) next_report_s_ = static_cast<int>(time_s) + 1;
    return second || *changed;
  }

 private:
  int next_report_s_ = 0;
  DockingState last_state_ = DockingState::kSearch;
};

class DockSignalGuard {
 public:
  DockSignalGuard() {
    g_dock_interrupted = false;
    old_int_ = std::signal(SIGINT, onDockSignal);
    old_term_ = std::signal(SIGTERM, onDockSignal);
  }
  ~DockSignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

// "mavlink:URL" -> the link endpoint; anything else is an error naming --vehicle.
mavlink::LinkEndpoint vehicleEndpoint(const std::string& spec) {
  const std::string prefix = "mavlink:";
  if (spec.rfind(prefix, 0) != 0)
    throw InputError("--vehicle", "",
                     "'" + spec +
                         "': expected mavlink:udpout:HOST:PORT, mavlink:udpin:HOST:PORT "
                         "or mavlink:serial:DEVICE[:BAUD]");
  return mavlink::parseLinkEndpoint(spec.substr(prefix.size()), "--vehicle");
}

void runLiveDock(const DockArgs& args) {
  // Everything that can be wrong with the command line is checked before any file is written
  // or any packet sent.
  const mavlink::LinkEndpoint endpoint = vehicleEndpoint(args.vehicle);
  if (args.render_from_vehicle_pose != (args.left.empty() && args.right.empty()))
    throw InputError(
        args.render_from_vehicle_pose ? "--render-from-vehicle-pose" : "--left", "",
        args.render_from_vehicle_pose
            ? "takes the place of --left/--right: give one or the other"
            : "--vehicle needs both --left and --right (or --render-from-vehicle-pose)");
  if (!args.render_from_vehicle_pose && (args.left.empty() || args.right.empty()))
    throw InputError(args.left.empty() ? "--left" : "--right", "", "give both --left and --right");
  if (args.video) throw InputError("--video", "", "is for simulated runs, not with --vehicle");
  DockingScenario scenario = readDockingScenario(args.scenario);
  if (!args.calib.empty()) scenario.render.calibration = args.calib;
  if (!args.marker.empty()) scenario.render.marker_model = args.marker;
  LiveDockingOptions options;
  options.frame_rate_hz = args.fps > 0 ? args.fps : scenario.frame_rate_hz;
  options.max_duration_s = args.duration_s;
  throwIfInvalid(options.validate(), "--fps");
  MavlinkVehicleConfig vehicle_config;
  vehicle_config.arm = args.arm;
  vehicle_config.connect_timeout_s = args.connect_timeout_s;
  vehicle_config.vehicle_timeout_s = args.vehicle_timeout_s;
  vehicle_config.voltages = {scenario.controller.neutral_v, scenario.controller.min_v,
                             scenario.controller.max_v};
  vehicle_config.water_density_kg_m3 = scenario.water_density_kg_m3;
  throwIfInvalid(vehicle_config.validate(), "--vehicle");

  // Calibration, marker and the input sources (InputError names the file or option).
  const StereoRig rig = scenario.render.calibration == "builtin"
                            ? sim::builtinStereoRig()
                            : readStereoRig(scenario.render.calibration);
  const MarkerModel marker = scenario.render.marker_model == "seed"
                                 ? seedMarker()
                                 : readMarkerModel(scenario.render.marker_model);
  // Live inputs (camera:N, gst:PIPELINE) are paired by arrival time, files by order.
  std::unique_ptr<StereoSource> cameras;
  if (!args.render_from_vehicle_pose) cameras = openStereoSource(args.left, args.right, {});
  const std::filesystem::path out(args.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(args.out, "", "cannot create output folder: " + ec.message());
  writeJsonFile(out / "scenario.json", dockingScenarioToJson(scenario));
  cv::setNumThreads(args.threads);

  std::unique_ptr<mavlink::ByteLink> link = mavlink::openLink(endpoint);
  if (!args.capture.empty())
    link = std::make_unique<mavlink::CapturingLink>(std::move(link), args.capture);
  DockSignalGuard signals;
  MavlinkVehicle vehicle(std::move(link), vehicle_config);
  std::cout << "vehicle: " << endpoint.url << " as system " << int(vehicle_config.system_id)
            << ", waiting for its heartbeat (" << args.connect_timeout_s << " s)\n"
            << std::flush;
  vehicle.connect();  // DeviceError: no heartbeat, mode or arming refused
  {
    const MavlinkVehicleStatus s = vehicle.status();
    std::cout << "vehicle: system " << s.vehicle_system << " in mode " << s.custom_mode
              << (s.armed ? ", armed" : ", disarmed")
              << (args.arm ? " (armed by vdock)" : " (vdock does not arm: --arm)") << "\n"
              << std::flush;
  }

  std::unique_ptr<SessionRecorder> recorder;
  if (args.record) recorder = std::make_unique<SessionRecorder>(out);
  std::unique_ptr<ObservationSource> source;
  if (args.render_from_vehicle_pose) {
    source = std::make_unique<RenderedReportedPoseObservations>(
        scenario,
        [&vehicle](VehicleState* state) {
          const MavlinkVehicleStatus s = vehicle.status();
          const NavigationReading n = vehicle.navigation();
          if (!s.has_local_position || s.local_position_age_s > 1.0 || !n.has_heading) return false;
          *state = VehicleState{};
          state->p_world_m =
              Eigen::Vector3d(s.local_position.x, s.local_position.y, s.local_position.z);
          state->yaw = n.heading;
          return true;
        },
        recorder.get());
  } else {
    source = std::make_unique<StereoImageObservations>(std::move(cameras), rig, marker,
                                                       scenarioRmgaOptions(scenario),
                                                       scenario.render.calibration, recorder.get());
  }

  std::cout << "docking: " << args.scenario << " at " << options.frame_rate_hz
            << " periods/s; Ctrl-C stops (neutral, then disarm if vdock armed)\n"
            << std::flush;
  ReportGate gate;
  LiveDockingResult result;
  try {
    result = runLiveDocking(
        scenario, *source, vehicle, options, g_dock_interrupted, [&](const LiveDockingRow& row) {
          bool changed = false;
          if (!gate.due(row.time_s, row.state, &changed)) return;
          char line[400];
          std::snprintf(line, sizeof line,
                        "t = %5.1f s  %-16s F = %.2f  est x %5.0f y %5.0f z %5.0f mm "
                        "yaw %5.1f deg  %s%s\n",
                        row.time_s, dockingStateName(row.state), row.observation.fitness,
                        row.has_estimate ? row.estimated.x : NAN,
                        row.has_estimate ? row.estimated.y : NAN,
                        row.has_estimate ? row.estimated.z : NAN,
                        row.has_estimate ? row.estimated.yaw * 180 / M_PI : NAN,
                        vehicle.statusLine().c_str(), changed ? "  <- state change" : "");
          std::cout << line << std::flush;
        });
  } catch (...) {
    vehicle.shutdown();  // neutral, disarm: whatever went wrong
    throw;
  }
  vehicle.shutdown();
  const MavlinkVehicleStatus end_link = vehicle.status();

  writeLiveDockingLogCsv(out / "log.csv", result.log);
  nlohmann::json summary = {
      {"vehicle", endpoint.url},
      {"end", liveDockingEndName(result.end)},
      {"final_state", dockingStateName(result.final_state)},
      {"docked_by_estimate", result.final_state == DockingState::kDocked},
      {"periods", result.periods},
      {"duration_s", result.duration_s},
      {"periods_per_s", result.duration_s > 0 ? result.periods / result.duration_s : 0.0},
      {"armed_by_vdock", args.arm},
      {"disarmed_at_end", args.arm ? !end_link.armed : false},
      {"link",
       {{"vehicle_system", end_link.vehicle_system},
        {"heartbeats_received", end_link.heartbeats_received},
        {"heartbeats_sent", end_link.heartbeats_sent},
        {"manual_control_sent", end_link.manual_control_sent},
        {"frames_received", end_link.frames_received},
        {"bad_checksums", end_link.bad_checksums},
        {"send_failures", end_link.send_failures}}}};
  if (args.record) summary["recorded_frames"] = recorder->frames();
  writeJsonFile(out / "summary.json", summary);
  std::cout << "ended: " << liveDockingEndName(result.end) << " after " << result.periods
            << " periods in " << result.duration_s << " s (final state "
            << dockingStateName(result.final_state) << "); sent neutral"
            << (args.arm ? (end_link.armed ? ", DISARM NOT CONFIRMED" : ", disarmed") : "")
            << "\nwrote " << out.string() << "/{log.csv, summary.json, scenario.json"
            << (args.record ? ", frames/, estimates.jsonl" : "") << "}\n"
            << std::flush;
  if (result.end == LiveDockingEnd::kVehicleLost)
    throw DeviceError(endpoint.url + ": vehicle heartbeat lost for " +
                      std::to_string(args.vehicle_timeout_s).substr(0, 4) +
                      " s: stopped with neutral commands");
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void runDock(const DockArgs& args) {
  if (!args.vehicle.empty()) return runLiveDock(args);
  for (const auto& [given, option] : std::initializer_list<std::pair<bool, const char*>>{
           {!args.left.empty(), "--left"},
           {!args.right.empty(), "--right"},
           {!args.calib.empty(), "--calib"},
           {!args.marker.empty(), "--marker"},
           {args.arm, "--arm"},
           {args.record, "--record"},
           {args.fps > 0, "--fps"},
           {args.render_from_vehicle_pose, "--render-from-vehicle-pose"},
           {!args.capture.empty(), "--mavlink-capture"},
           {args.duration_s > 0, "--duration"}})
    if (given)
      throw InputError(option, "", "needs --vehicle (the simulated run renders its own cameras)");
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
  ReportGate gate;
  DockingLoop loop(scenario, perception);
  const DockingRunResult result = loop.run([&](const DockingLogRow& row) {
    if (video) video->add(perception.lastFrame(), row);
    bool changed = false;
    if (!gate.due(row.time_s, row.state, &changed)) return;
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
  cmd->add_option("--vehicle", args->vehicle,
                  "drive a real vehicle on the wall clock: mavlink:udpout:HOST:PORT, "
                  "mavlink:udpin:HOST:PORT or mavlink:serial:DEVICE[:BAUD] (ArduSub)");
  cmd->add_option("--left", args->left,
                  "with --vehicle: left camera (image, L_%04d.png sequence, video, camera:N)");
  cmd->add_option("--right", args->right, "with --vehicle: right camera");
  cmd->add_option("--fps", args->fps,
                  "with --vehicle: control periods (frames) per second (default: the scenario's)");
  cmd->add_option("--calib", args->calib,
                  "with --vehicle: stereo calibration (overrides the scenario)");
  cmd->add_option("--marker", args->marker,
                  "with --vehicle: marker model (overrides the scenario)");
  cmd->add_flag("--arm", args->arm,
                "with --vehicle: arm the vehicle (and disarm it at the end); default: never arm");
  cmd->add_flag("--record", args->record,
                "with --vehicle: record frames/ and estimates.jsonl into the output folder");
  cmd->add_flag("--render-from-vehicle-pose", args->render_from_vehicle_pose,
                "with --vehicle: render the cameras from the pose the vehicle reports "
                "(LOCAL_POSITION_NED of vdock sim-vehicle) instead of --left/--right");
  cmd->add_option("--duration", args->duration_s, "with --vehicle: stop after this many seconds");
  cmd->add_option("--connect-timeout", args->connect_timeout_s,
                  "with --vehicle: seconds to wait for the vehicle's first heartbeat")
      ->capture_default_str();
  cmd->add_option("--vehicle-timeout", args->vehicle_timeout_s,
                  "with --vehicle: seconds without a heartbeat after which the vehicle is lost")
      ->capture_default_str();
  cmd->add_option("--mavlink-capture", args->capture,
                  "with --vehicle: write every datagram vdock sends to this file (time, hex)");
  cmd->callback([args] { runDock(*args); });
});

}  // namespace
}  // namespace vdock::app
