// `vdock sim-vehicle --scenario FILE --mavlink udpin:HOST:PORT`: the simulated ROV of a
// docking scenario as an ArduSub stand-in on MAVLink v2 (vehicle/simulated_ardusub.h,
// vehicle/ardusub_stand_in.h): heartbeats, modes, arming, MANUAL_CONTROL from the GCS
// system only, the 3 s pilot-input failsafe, ATTITUDE / SCALED_PRESSURE2 / VFR_HUD /
// LOCAL_POSITION_NED out, on the wall clock. With --video-udp HOST:PORT its rendered
// stereo cameras are streamed as RTP/JPEG over UDP through GStreamer (left on PORT, right on
// PORT + 1) at the scenario's frame rate.
// It prints a line a second (true pose, relative pose to the dock, mode, arming, failsafe,
// MANUAL_CONTROL counts) and with --out DIR writes track.csv (10 rows a second) and
// summary.json (the true final relative pose, whether it is within the dock's tolerance,
// the counts). It ends after --duration, on Ctrl-C, or with --exit-after-disarm 1.5 s after
// the vehicle was disarmed having been armed.

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "apps/vdock/command.h"
#include "control/dock_tolerance.h"
#include "control/docking_loop.h"
#include "control/docking_scenario.h"
#include "control/relative_pose.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/rendered_stereo_perception.h"
#include "io/mavlink/mavlink_link.h"
#include "sim/stereo_renderer.h"
#include "vehicle/simulated_ardusub.h"

namespace vdock::app {
namespace {

struct SimVehicleArgs {
  std::string scenario, mavlink, out, video_udp;
  double duration_s = 0;
  bool exit_after_disarm = false;
};

std::atomic<bool> g_sim_vehicle_interrupted{false};
extern "C" void onSimVehicleSignal(int) { g_sim_vehicle_interrupted = true; }

// The rendered cameras as two RTP/JPEG streams (GStreamer through OpenCV's writer).
class CameraStreamer {
 public:
  CameraStreamer(const DockingScenario& scenario, const std::string& host_port)
      : scenario_(scenario), scene_(dockingScene(scenario)), renderer_(scene_) {
    const size_t colon = host_port.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw InputError("--video-udp", "", "'" + host_port + "': expected HOST:PORT");
    const std::string host = host_port.substr(0, colon);
    int port = 0;
    try {
      port = std::stoi(host_port.substr(colon + 1));
    } catch (const std::exception&) {
    }
    if (port < 1 || port > 65534)
      throw InputError("--video-udp", "", "'" + host_port + "': expected a port 1..65534");
    const cv::Size size(scene_.rig.left.width(), scene_.rig.left.height());
    for (int i = 0; i < 2; ++i) {
      const std::string pipeline =
          "appsrc ! videoconvert ! video/x-raw,format=I420 ! jpegenc quality=90 ! rtpjpegpay ! "
          "udpsink host=" +
          host + " port=" + std::to_string(port + i) + " sync=false";
      writers_[i].open(pipeline, cv::CAP_GSTREAMER, 0, scenario.frame_rate_hz, size, true);
      if (!writers_[i].isOpened())
        throw DeviceError("--video-udp: cannot open the GStreamer pipeline '" + pipeline +
                          "' (OpenCV without GStreamer, or the plugins missing)");
    }
    T_pool_world_ = scenario_.rovWorldInPool();
  }
  void send(const VehicleState& truth, double time_s) {
    sim::Light light = scene_.light;
    light.ambient_lux = scenario_.illuminanceAt(time_s);
    light.led_current_ma = scenario_.render.ledCurrentsAt(light.ambient_lux);
    renderer_.setLight(light);
    sim::FramePoses poses;
    poses.T_world_left = T_pool_world_ * truth.T_world_vehicle() * scenario_.T_vehicle_left;
    poses.T_world_marker = T_pool_world_ * scenario_.T_world_marker();
    const sim::RenderedPair pair = renderer_.render(poses, frames_++);
    writers_[0].write(pair.left);
    writers_[1].write(pair.right);
  }

 private:
  DockingScenario scenario_;
  sim::Scene scene_;
  sim::StereoRenderer renderer_;
  cv::VideoWriter writers_[2];
  Eigen::Isometry3d T_pool_world_;
  uint64_t frames_ = 0;
};

void runSimVehicle(const SimVehicleArgs& args) {
  const DockingScenario scenario = readDockingScenario(args.scenario);
  const mavlink::LinkEndpoint endpoint = mavlink::parseLinkEndpoint(args.mavlink, "--mavlink");
  if (args.duration_s < 0) throw InputError("--duration", "", "expected >= 0 s (0: no limit)");
  std::filesystem::path out;
  if (!args.out.empty()) {
    out = args.out;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw InputError(args.out, "", "cannot create output folder: " + ec.message());
  }
  std::unique_ptr<CameraStreamer> streamer;
  if (!args.video_udp.empty())
    streamer = std::make_unique<CameraStreamer>(scenario, args.video_udp);

  SimulatedArduSubConfig config;
  config.rov = scenario.rovConfig();
  config.start = scenario.start;
  config.physics_rate_hz = scenario.physics_rate_hz;
  config.protocol.water_density_kg_m3 = scenario.water_density_kg_m3;
  config.protocol.voltages = {scenario.controller.neutral_v, scenario.controller.min_v,
                              scenario.controller.max_v};
  g_sim_vehicle_interrupted = false;
  auto old_int = std::signal(SIGINT, onSimVehicleSignal);
  auto old_term = std::signal(SIGTERM, onSimVehicleSignal);
  SimulatedArduSub sim(mavlink::openLink(endpoint), config);
  std::cout << "sim-vehicle: ArduSub stand-in (system 1) on " << endpoint.url << " (local port "
            << sim.localPort() << "), scenario " << args.scenario
            << (streamer ? ", cameras on " + args.video_udp : std::string()) << "\n"
            << std::flush;

  const RelativePoseAxes axes = scenario.axes();
  auto relative = [&](const VehicleState& s) {
    return relativePoseFromMarker(trueLeftMarkerPose(scenario, s), axes);
  };
  std::string track =
      "time_s,x_mm,y_mm,z_mm,yaw_deg,rel_x_mm,rel_y_mm,rel_z_mm,rel_yaw_deg,"
      "armed,mode,failsafe,v1_surge_v,v2_yaw_v,v3_heave_v,v4_sway_v\n";
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  bool armed_ever = false, failsafe_seen = false;
  double disarmed_at = -1, next_row = 0, next_print = 0, next_frame = 0;
  double min_rel_x = 1e9;
  std::string end = "interrupted";
  while (true) {
    if (g_sim_vehicle_interrupted) break;
    const double t = elapsed();
    if (args.duration_s > 0 && t >= args.duration_s) {
      end = "duration";
      break;
    }
    const bool armed = sim.armed();
    if (armed) {
      armed_ever = true;
      disarmed_at = -1;
    } else if (armed_ever && disarmed_at < 0) {
      disarmed_at = t;
    }
    if (args.exit_after_disarm && disarmed_at >= 0 && t - disarmed_at > 1.5) {
      end = "disarmed";
      break;
    }
    const bool failsafe = sim.pilotInputFailsafe();
    failsafe_seen = failsafe_seen || failsafe;
    const VehicleState s = sim.state();
    const RelativePose rel = relative(s);
    min_rel_x = std::min(min_rel_x, rel.x);
    if (t >= next_row) {
      const ThrusterVoltages v = sim.lastVoltages();
      char row[320];
      std::snprintf(row, sizeof row,
                    "%.3f,%.1f,%.1f,%.1f,%.2f,%.1f,%.1f,%.1f,%.2f,%d,%u,%d,%.3f,%.3f,%.3f,%.3f\n",
                    t, 1000 * s.p_world_m.x(), 1000 * s.p_world_m.y(), 1000 * s.p_world_m.z(),
                    s.yaw * 180 / M_PI, rel.x, rel.y, rel.z, rel.yaw * 180 / M_PI, armed ? 1 : 0,
                    sim.mode(), failsafe ? 1 : 0, v[0], v[1], v[2], v[3]);
      track += row;
      next_row += 0.1;
    }
    if (t >= next_print) {
      char line[320];
      std::snprintf(line, sizeof line,
                    "t = %5.1f s  true x %6.0f y %5.0f z %5.0f mm yaw %5.1f deg  dock x %5.0f y "
                    "%4.0f z %4.0f  mode %u %s%s  MC %llu (ignored %llu)\n",
                    t, 1000 * s.p_world_m.x(), 1000 * s.p_world_m.y(), 1000 * s.p_world_m.z(),
                    s.yaw * 180 / M_PI, rel.x, rel.y, rel.z, sim.mode(),
                    armed ? "armed" : "disarmed", failsafe ? " FAILSAFE(pilot input)" : "",
                    static_cast<unsigned long long>(sim.manualControlAccepted()),
                    static_cast<unsigned long long>(sim.manualControlIgnored()));
      std::cout << line << std::flush;
      next_print += 1.0;
    }
    if (streamer && t >= next_frame) {
      streamer->send(s, t);
      next_frame = std::max(next_frame + 1.0 / scenario.frame_rate_hz, t);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  sim.stop();
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  const VehicleState s = sim.state();
  const RelativePose rel = relative(s);
  const bool docked =
      withinDockTolerance(scenario.dock_tolerance, dockSeat(scenario.thresholds), rel);
  std::cout << "sim-vehicle: ended (" << end << ") after " << elapsed()
            << " s; true relative pose x " << rel.x << " y " << rel.y << " z " << rel.z
            << " mm yaw " << rel.yaw * 180 / M_PI << " deg: "
            << (docked ? "within the dock's tolerance" : "NOT within the dock's tolerance") << "\n";
  if (!out.empty()) {
    writeTextFile(out / "track.csv", track);
    writeJsonFile(
        out / "summary.json",
        {{"end", end},
         {"duration_s", elapsed()},
         {"docked", docked},
         {"final_relative",
          {{"x_mm", rel.x}, {"y_mm", rel.y}, {"z_mm", rel.z}, {"yaw_deg", rel.yaw * 180 / M_PI}}},
         {"start_relative_x_mm", relative(scenario.start).x},
         {"min_relative_x_mm", min_rel_x},
         {"armed_ever", armed_ever},
         {"armed_at_end", sim.armed()},
         {"failsafe_seen", failsafe_seen},
         {"manual_control_accepted", sim.manualControlAccepted()},
         {"manual_control_ignored", sim.manualControlIgnored()}});
  }
}

const CommandRegistration kSimVehicle("sim-vehicle", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "sim-vehicle", "The simulated ROV as an ArduSub stand-in on MAVLink v2 (wall clock)");
  auto args = std::make_shared<SimVehicleArgs>();
  cmd->add_option("--scenario", args->scenario, "docking scenario (JSON): vehicle, pool, marker")
      ->required();
  cmd->add_option("--mavlink", args->mavlink,
                  "udpin:HOST:PORT (listen; udp: is the same), udpout:HOST:PORT or "
                  "serial:DEVICE[:BAUD]")
      ->required();
  cmd->add_option("--out", args->out, "write track.csv and summary.json here");
  cmd->add_option("--duration", args->duration_s, "stop after this many seconds (0: Ctrl-C)");
  cmd->add_flag("--exit-after-disarm", args->exit_after_disarm,
                "stop 1.5 s after the vehicle was disarmed having been armed");
  cmd->add_option("--video-udp", args->video_udp,
                  "stream the rendered cameras as RTP/JPEG to HOST:PORT (left) and PORT+1 (right)");
  cmd->callback([args] { runSimVehicle(*args); });
});

}  // namespace
}  // namespace vdock::app
