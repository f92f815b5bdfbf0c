#include "experiment/docking_summary.h"

#include <cmath>

namespace vdock {

nlohmann::json dockingSummaryJson(const DockingScenario& scenario, const DockingRunResult& result,
                                  const DockingRunCost& cost) {
  constexpr double kDeg = 180.0 / M_PI;
  const ServoSetpoint& sp = scenario.thresholds.servo_setpoint;
  nlohmann::json j;
  j["scenario"] = scenario.source;
  j["docked"] = result.docked;
  j["docked_by_estimate"] = result.docked_by_estimate;
  j["disagreement"] = result.docked != result.docked_by_estimate;
  j["judged_by"] =
      "docked: the vehicle's true final pose within docking.tolerance about the seat; "
      "docked_by_estimate: the state machine entered Docked";
  const DockTolerance& tol = scenario.dock_tolerance;
  j["tolerance"] = {
      {"x_mm", tol.x_mm}, {"y_mm", tol.y_mm}, {"z_mm", tol.z_mm}, {"yaw_deg", tol.yaw * kDeg}};
  j["dock_time_s"] = result.docked ? nlohmann::json(result.dock_time_s) : nlohmann::json(nullptr);
  j["estimate_dock_time_s"] = result.docked_by_estimate
                                  ? nlohmann::json(result.estimate_dock_time_s)
                                  : nlohmann::json(nullptr);
  j["final_state"] = dockingStateName(result.final_state);
  j["timeout_s"] = scenario.timeout_s;
  j["periods"] = result.log.size();
  if (!result.log.empty()) {
    const DockingLogRow& last = result.log.back();
    const RelativePose& t = last.true_relative;
    j["final_true"] = {{"x_mm", t.x},
                       {"lateral_y_error_mm", t.y - sp.y},
                       {"vertical_z_error_mm", t.z - sp.z},
                       {"yaw_error_deg", (t.yaw - sp.yaw) * kDeg}};
    const RelativePose d = offsetFromSeat(dockSeat(scenario.thresholds), t);
    j["final_true_from_seat"] = {
        {"x_mm", d.x}, {"y_mm", d.y}, {"z_mm", d.z}, {"yaw_deg", d.yaw * kDeg}};
    if (last.has_estimate) {
      const RelativePose& e = last.estimated;
      j["final_estimated"] = {{"x_mm", e.x},
                              {"lateral_y_error_mm", e.y - sp.y},
                              {"vertical_z_error_mm", e.z - sp.z},
                              {"yaw_error_deg", (e.yaw - sp.yaw) * kDeg}};
    } else {
      j["final_estimated"] = nullptr;
    }
    int detected = 0;
    for (const DockingLogRow& r : result.log) detected += r.detected ? 1 : 0;
    j["detected_fraction"] = static_cast<double>(detected) / result.log.size();
  }
  const double frames = std::max<size_t>(result.log.size(), 1);
  j["simulated_s"] = result.simulated_s;
  j["wall_s"] = cost.wall_s;
  j["realtime_ratio"] = cost.wall_s > 0 ? result.simulated_s / cost.wall_s : 0.0;
  j["render_ms_per_frame"] = cost.render_ms_total / frames;
  j["estimate_ms_per_frame"] = cost.estimate_ms_total / frames;
  // CPU figures: what the run costs on one core, whatever else the machine is doing.
  j["cpu_s"] = cost.cpu_s;
  j["realtime_ratio_cpu"] = cost.cpu_s > 0 ? result.simulated_s / cost.cpu_s : 0.0;
  j["render_cpu_ms_per_frame"] = cost.render_cpu_ms_total / frames;
  j["estimate_cpu_ms_per_frame"] = cost.estimate_cpu_ms_total / frames;
  j["generations_per_frame"] = scenario.generations_per_frame;
  return j;
}

}  // namespace vdock
