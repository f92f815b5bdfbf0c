#include "control/docking_loop.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <string>
#include <utility>

#include "core/json_file.h"

namespace vdock {

Eigen::Isometry3d trueLeftMarkerPose(const DockingScenario& scenario, const VehicleState& state) {
  return (state.T_world_vehicle() * scenario.T_vehicle_left).inverse() * scenario.T_world_marker();
}

void judgeDockingRun(const DockingScenario& scenario, DockingRunResult& result) {
  result.docked_by_estimate =
      !result.log.empty() && result.log.back().state == DockingState::kDocked;
  result.estimate_dock_time_s = result.docked_by_estimate ? result.log.back().time_s : 0;
  result.docked = !result.log.empty() &&
                  withinDockTolerance(scenario.dock_tolerance, dockSeat(scenario.thresholds),
                                      result.log.back().true_relative);
  result.dock_time_s = result.docked ? result.log.back().time_s : 0;
}

DockingLoop::DockingLoop(const DockingScenario& scenario, Perception& perception)
    : scenario_(scenario), perception_(perception) {}

DockingRunResult DockingLoop::run(const std::function<void(const DockingLogRow&)>& on_period) {
  VehicleState start = scenario_.start;
  start.time_s = 0;
  RovDynamics rov(scenario_.rovConfig(), start);
  DockingStateMachine machine(scenario_.thresholds, scenario_.controller, scenario_.axes());
  const RelativePoseAxes axes = scenario_.axes();

  const double dt = 1.0 / scenario_.physics_rate_hz;
  const double period = 1.0 / scenario_.frame_rate_hz;
  // Hard stop well after the machine's own timeout, in case a clock never reaches it.
  const int64_t max_steps =
      static_cast<int64_t>(std::ceil((scenario_.thresholds.timeout_s + 2 * period) / dt)) + 1;

  DockingRunResult result;
  ThrusterVoltages voltages = neutralVoltages(scenario_.controller.neutral_v);
  // Commands waiting for the estimation latency to pass: (time they take effect, voltages).
  std::deque<std::pair<double, ThrusterVoltages>> pending;
  // The vehicle's pressure sensor, if the scenario gives it one (its own noise stream).
  NavigationSensors sensors(scenario_.navigation, scenario_.seed * 0x2545F4914F6CDD1DULL + 0xD3);
  int64_t next_period = 0;
  for (int64_t step = 0; step <= max_steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    if (t >= static_cast<double>(next_period) * period - 1e-9) {
      ++next_period;
      VehicleState truth = rov.state();
      truth.time_s = t;
      const MarkerObservation observation = perception_.observe(t, truth);
      NavigationReading navigation;
      if (sensors.any()) navigation = sensors.read(truth);
      const DockingCommand command =
          machine.update(observation, sensors.any() ? &navigation : nullptr);
      pending.emplace_back(t + scenario_.control_latency_s, command.voltages_v);

      DockingLogRow row;
      row.time_s = t;
      row.state = command.state;
      row.p_world_vehicle_mm = truth.p_world_m * 1000.0;
      row.yaw_world = truth.yaw;
      row.true_relative = relativePoseFromMarker(trueLeftMarkerPose(scenario_, truth), axes);
      row.detected = observation.detected;
      row.fitness = observation.fitness;
      if (observation.detected) row.raw = relativePoseFromMarker(observation.T_left_marker, axes);
      row.has_estimate = command.has_measurement || command.coasting;
      row.coasting = command.coasting;
      row.track = command.track;
      row.estimated = command.measured;
      row.setpoint = command.setpoint;
      row.voltages_v = command.voltages_v;
      result.log.push_back(row);
      if (on_period) on_period(row);
      if (machine.finished()) break;
    }
    while (!pending.empty() && pending.front().first <= t + 1e-9) {
      voltages = pending.front().second;
      pending.pop_front();
    }
    rov.step(voltages, dt);
  }
  result.final_state = machine.state();
  judgeDockingRun(scenario_, result);
  result.simulated_s = result.log.empty() ? 0 : result.log.back().time_s;
  return result;
}

void writeDockingLogCsv(const std::filesystem::path& path, const std::vector<DockingLogRow>& log) {
  constexpr double kDeg = 180.0 / M_PI;
  std::string out =
      "time_s,state,true_world_x_mm,true_world_y_mm,true_world_z_mm,true_world_yaw_deg,"
      "true_x_mm,true_y_mm,true_z_mm,true_yaw_deg,detected,fitness,"
      "est_x_mm,est_y_mm,est_z_mm,est_yaw_deg,est_eps3,desired_x_mm,"
      "v1_surge_v,v2_yaw_v,v3_heave_v,v4_sway_v,"
      "raw_x_mm,raw_y_mm,raw_z_mm,raw_yaw_deg,raw_tilt_deg,track\n";
  char buffer[512];
  for (const DockingLogRow& r : log) {
    std::snprintf(buffer, sizeof buffer, "%.4f,%s,%.2f,%.2f,%.2f,%.3f,%.2f,%.2f,%.2f,%.3f,%d,%.4f,",
                  r.time_s, dockingStateName(r.state), r.p_world_vehicle_mm.x(),
                  r.p_world_vehicle_mm.y(), r.p_world_vehicle_mm.z(), r.yaw_world * kDeg,
                  r.true_relative.x, r.true_relative.y, r.true_relative.z,
                  r.true_relative.yaw * kDeg, r.detected ? 1 : 0, r.fitness);
    out += buffer;
    if (r.has_estimate) {
      std::snprintf(buffer, sizeof buffer, "%.2f,%.2f,%.2f,%.3f,%.5f,", r.estimated.x,
                    r.estimated.y, r.estimated.z, r.estimated.yaw * kDeg, r.estimated.eps3);
      out += buffer;
    } else {
      out += ",,,,,";
    }
    std::snprintf(buffer, sizeof buffer, "%.2f,%.4f,%.4f,%.4f,%.4f,", r.setpoint.x, r.voltages_v[0],
                  r.voltages_v[1], r.voltages_v[2], r.voltages_v[3]);
    out += buffer;
    if (r.detected) {
      std::snprintf(buffer, sizeof buffer, "%.2f,%.2f,%.2f,%.3f,%.3f,", r.raw.x, r.raw.y, r.raw.z,
                    r.raw.yaw * kDeg, r.raw.tilt * kDeg);
      out += buffer;
    } else {
      out += ",,,,,";
    }
    out += trackUpdateName(r.track);
    out += '\n';
  }
  writeTextFile(path, out);
}

}  // namespace vdock
