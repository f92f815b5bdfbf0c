#pragma once
// The closed docking loop on simulated time: ROV physics at physics_rate_hz (RK4, fixed
// step), perception and the DockingStateMachine at frame_rate_hz, thruster voltages held
// between periods and applied control_latency_s after the frame. Runs until Docked or
// Aborted (the timeout), so a run always ends. The marker's true pose is used only to log
// the truth beside the estimate and to judge the outcome afterwards: docked when the
// vehicle's TRUE relative pose at the last period is inside the scenario's dock_tolerance
// (dock_tolerance.h), with the machine's own verdict reported beside it
// (docked_by_estimate). Control never receives the truth. Details: docs/docking.md.

#include <filesystem>
#include <functional>
#include <vector>

#include "control/docking_scenario.h"
#include "control/docking_state_machine.h"
#include "control/perception.h"

namespace vdock {

struct DockingLogRow {
  double time_s = 0;
  DockingState state = DockingState::kSearch;
  Eigen::Vector3d p_world_vehicle_mm = Eigen::Vector3d::Zero();  // truth
  double yaw_world = 0;                                          // truth, rad
  RelativePose true_relative;  // truth, the seed's axes (what a perfect estimator would give)
  bool detected = false;       // the observation's flag
  double fitness = 0;
  bool has_estimate = false;  // the machine accepted the observation (or coasted on its track)
  RelativePose estimated;     // valid when has_estimate: what the controller acted on
  bool coasting = false;      // the controller acted on the tracker's prediction
  TrackUpdate track = TrackUpdate::kNone;
  RelativePose raw;  // the estimator's pose, valid when detected
  ServoSetpoint setpoint;
  ThrusterVoltages voltages_v{2.5, 2.5, 2.5, 2.5};
};

struct DockingRunResult {
  bool docked = false;              // the true final pose is within the dock's tolerance
  bool docked_by_estimate = false;  // the state machine entered Docked
  // When docked: the time of the final pose judged (the period that entered Docked, or the
  // last period before the timeout when only the truth says docked); 0 otherwise.
  double dock_time_s = 0;
  double estimate_dock_time_s = 0;  // when docked_by_estimate: the period that entered Docked
  DockingState final_state = DockingState::kSearch;
  double simulated_s = 0;
  std::vector<DockingLogRow> log;  // one row per control period
};

class DockingLoop {
 public:
  DockingLoop(const DockingScenario& scenario, Perception& perception);

  // Runs to Docked or Aborted. `on_period` (optional) sees each log row as it is made.
  DockingRunResult run(const std::function<void(const DockingLogRow&)>& on_period = {});

 private:
  DockingScenario scenario_;
  Perception& perception_;
};

// The verdicts of a finished run from its log (docked, docked_by_estimate, the times; the
// log's last row is the final pose). Sets only those four fields of `result`.
void judgeDockingRun(const DockingScenario& scenario, DockingRunResult& result);

// The true T_left_marker for a vehicle state: (T_world_vehicle T_vehicle_left)^-1 T_world_marker.
Eigen::Isometry3d trueLeftMarkerPose(const DockingScenario& scenario, const VehicleState& state);

// log.csv: time_s, state, true world pose, true and estimated relative pose (yaw in deg;
// estimate columns empty when there was none), fitness, desired x, the four voltages.
void writeDockingLogCsv(const std::filesystem::path& path, const std::vector<DockingLogRow>& log);

}  // namespace vdock
