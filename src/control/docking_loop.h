#pragma once
// The closed docking loop: ROV physics at physics_rate_hz (RK4, fixed step), perception
// and the DockingStateMachine at frame_rate_hz, thruster voltages held between control
// periods (zero-order hold). Runs on simulated time until the machine is Docked or
// Aborted (its timeout), so a run always ends.
//
// Control period k happens at t_k = k / frame_rate_hz (t_0 = 0), on the first physics
// step at or after t_k; the observation is taken of the state at that step and its
// command reaches the thrusters control_latency_s later (the scenario's
// timing.control_latency_s: the time to grab, estimate and send; 0 applies it at once).
//
// The loop knows the marker's world pose from the scenario for two uses only: logging the
// true relative pose beside the estimate, and judging the run's outcome once it is over.
// It never passes either to control.
//
// The outcome is judged from outside (dock_tolerance.h): a run is docked when the vehicle's
// TRUE relative pose at the run's last control period (the one that entered Docked or
// Aborted) is within the scenario's dock_tolerance about dockSeat(thresholds). The state
// machine's own verdict (it entered Docked on its estimates) is reported beside it as
// docked_by_estimate; the two disagree when the estimate was wrong at the seat (docked by
// estimate only) or when the vehicle sat in the seat while the machine never judged it
// docked before the timeout (docked by truth only).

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
