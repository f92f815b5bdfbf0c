#include "control/live_docking_loop.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/error.h"
#include "core/json_file.h"

namespace vdock {

std::string LiveDockingOptions::validate() const {
  if (!(frame_rate_hz > 0 && frame_rate_hz <= 100)) return "frame_rate_hz: expected (0, 100] Hz";
  if (!(max_duration_s >= 0)) return "max_duration_s: expected >= 0 s (0: no limit)";
  return "";
}

const char* liveDockingEndName(LiveDockingEnd end) {
  switch (end) {
    case LiveDockingEnd::kEndOfInput:
      return "end_of_input";
    case LiveDockingEnd::kDocked:
      return "docked";
    case LiveDockingEnd::kAborted:
      return "aborted";
    case LiveDockingEnd::kVehicleLost:
      return "vehicle_lost";
    case LiveDockingEnd::kInterrupted:
      return "interrupted";
    case LiveDockingEnd::kDurationReached:
      return "duration_reached";
  }
  return "?";
}

namespace {

bool liveLoopHasTarget(DockingState s) {
  return s == DockingState::kVisualServoing || s == DockingState::kDockingApproach;
}

}  // namespace

LiveDockingResult runLiveDocking(const DockingScenario& scenario, ObservationSource& source,
                                 DockingVehicle& vehicle, const LiveDockingOptions& options,
                                 const std::atomic<bool>& interrupt,
                                 const std::function<void(const LiveDockingRow&)>& on_period) {
  throwIfInvalid(options.validate(), "live docking", "");
  DockingStateMachine machine(scenario.thresholds, scenario.controller, scenario.axes());
  const ThrusterVoltages neutral = neutralVoltages(scenario.controller.neutral_v);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const double period = 1.0 / options.frame_rate_hz;
  LiveDockingResult result;
  int64_t k = 0;
  while (true) {
    if (options.pace) {
      const double due = static_cast<double>(k) * period;
      // Sleep in short slices so that an interrupt or a lost vehicle is seen at once.
      while (elapsed() < due && !interrupt && vehicle.alive())
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(0.01, due - elapsed())));
      // A late period is not made up: the next one is due a period after this one.
      k = std::max<int64_t>(k, static_cast<int64_t>(std::floor(elapsed() / period)));
    }
    if (interrupt) {
      result.end = LiveDockingEnd::kInterrupted;
      break;
    }
    if (!vehicle.alive()) {
      result.end = LiveDockingEnd::kVehicleLost;
      break;
    }
    if (options.max_duration_s > 0 && elapsed() >= options.max_duration_s) {
      result.end = LiveDockingEnd::kDurationReached;
      break;
    }
    LiveDockingRow row;
    row.time_s = elapsed();
    if (!source.next(row.time_s, &row.observation)) {
      result.end = LiveDockingEnd::kEndOfInput;
      break;
    }
    row.observation.time_s = row.time_s;
    row.navigation = vehicle.navigation();
    const bool has_nav = row.navigation.has_depth || row.navigation.has_heading;
    const DockingCommand command =
        machine.update(row.observation, has_nav ? &row.navigation : nullptr);
    row.state = command.state;
    row.has_estimate = command.has_measurement || command.coasting;
    row.estimated = command.measured;
    row.machine_v = command.voltages_v;
    row.neutral_forced = !liveLoopHasTarget(command.state);
    row.sent_v = row.neutral_forced ? neutral : command.voltages_v;
    vehicle.command(row.sent_v);
    result.log.push_back(row);
    ++result.periods;
    if (on_period) on_period(row);
    if (machine.finished()) {
      result.end = machine.state() == DockingState::kDocked ? LiveDockingEnd::kDocked
                                                            : LiveDockingEnd::kAborted;
      break;
    }
    ++k;
  }
  vehicle.command(neutral);
  result.final_state = machine.state();
  result.duration_s = elapsed();
  return result;
}

void writeLiveDockingLogCsv(const std::filesystem::path& path,
                            const std::vector<LiveDockingRow>& log) {
  constexpr double kDeg = 180.0 / M_PI;
  std::string out =
      "time_s,state,detected,fitness,est_x_mm,est_y_mm,est_z_mm,est_yaw_deg,"
      "nav_depth_mm,nav_heading_deg,v1_surge_v,v2_yaw_v,v3_heave_v,v4_sway_v,"
      "sent_v1_surge_v,sent_v2_yaw_v,sent_v3_heave_v,sent_v4_sway_v,neutral_forced\n";
  char buffer[512];
  for (const LiveDockingRow& r : log) {
    std::snprintf(buffer, sizeof buffer, "%.4f,%s,%d,%.4f,", r.time_s, dockingStateName(r.state),
                  r.observation.detected ? 1 : 0, r.observation.fitness);
    out += buffer;
    if (r.has_estimate) {
      std::snprintf(buffer, sizeof buffer, "%.2f,%.2f,%.2f,%.3f,", r.estimated.x, r.estimated.y,
                    r.estimated.z, r.estimated.yaw * kDeg);
      out += buffer;
    } else {
      out += ",,,,";
    }
    if (r.navigation.has_depth) {
      std::snprintf(buffer, sizeof buffer, "%.1f,", r.navigation.depth_mm);
      out += buffer;
    } else {
      out += ",";
    }
    if (r.navigation.has_heading) {
      std::snprintf(buffer, sizeof buffer, "%.2f,", r.navigation.heading * kDeg);
      out += buffer;
    } else {
      out += ",";
    }
    std::snprintf(buffer, sizeof buffer, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n",
                  r.machine_v[0], r.machine_v[1], r.machine_v[2], r.machine_v[3], r.sent_v[0],
                  r.sent_v[1], r.sent_v[2], r.sent_v[3], r.neutral_forced ? 1 : 0);
    out += buffer;
  }
  writeTextFile(path, out);
}

}  // namespace vdock
