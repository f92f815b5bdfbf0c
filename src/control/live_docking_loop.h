#pragma once
// The docking loop on the wall clock against a DockingVehicle (vehicle/docking_vehicle.h): a
// real autopilot over MAVLink, cameras from any input; the same DockingStateMachine as the
// simulated loop (docking_loop.h). Per control period: stop when interrupted, when the
// vehicle is not alive or after max_duration_s; take the next observation (end of input
// stops); feed the vehicle's heading and depth with it; send the machine's voltages, but
// NEUTRAL whenever it has no target (Search, LostTarget) or is finished, so the search aids'
// thrusts are never sent to a real vehicle; report the period; stop on Docked or Aborted.
// A late period is not made up. Whatever ends the loop, the last command sent is neutral;
// disarming is the caller's (MavlinkVehicle::shutdown).

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "control/docking_scenario.h"
#include "control/docking_state_machine.h"
#include "control/marker_observation.h"
#include "vehicle/docking_vehicle.h"

namespace vdock {

// Where the live loop's observations come from (stereo images + an estimator).
class ObservationSource {
 public:
  virtual ~ObservationSource() = default;
  // The observation of the next frame, its time_s set to `time_s`; false at the end of input.
  virtual bool next(double time_s, MarkerObservation* observation) = 0;
};

struct LiveDockingOptions {
  double frame_rate_hz = 10;  // control periods per second when pacing, (0, 100]
  bool pace = true;           // false: one period per frame as the source delivers them
  double max_duration_s = 0;  // 0: no limit
  // "" when valid, else "field: what".
  std::string validate() const;
};

enum class LiveDockingEnd {
  kEndOfInput,
  kDocked,
  kAborted,
  kVehicleLost,
  kInterrupted,
  kDurationReached
};
// "end_of_input", "docked", "aborted", "vehicle_lost", "interrupted", "duration_reached".
const char* liveDockingEndName(LiveDockingEnd end);

struct LiveDockingRow {
  double time_s = 0;  // wall time since the start
  DockingState state = DockingState::kSearch;
  MarkerObservation observation;
  bool has_estimate = false;
  RelativePose estimated;  // what the controller acted on, when has_estimate
  NavigationReading navigation;
  ThrusterVoltages machine_v{2.5, 2.5, 2.5, 2.5};  // what the state machine asked for
  ThrusterVoltages sent_v{2.5, 2.5, 2.5, 2.5};     // what went to the vehicle
  bool neutral_forced = false;                     // sent neutral instead (no target)
};

struct LiveDockingResult {
  LiveDockingEnd end = LiveDockingEnd::kEndOfInput;
  DockingState final_state = DockingState::kSearch;
  double duration_s = 0;
  int periods = 0;
  std::vector<LiveDockingRow> log;
};

LiveDockingResult runLiveDocking(const DockingScenario& scenario, ObservationSource& source,
                                 DockingVehicle& vehicle, const LiveDockingOptions& options,
                                 const std::atomic<bool>& interrupt,
                                 const std::function<void(const LiveDockingRow&)>& on_period = {});

// log.csv of a live run: time_s, state, detected, fitness, the estimate (mm, deg), the
// navigation (depth mm, heading deg), the machine's and the sent voltages, neutral_forced.
void writeLiveDockingLogCsv(const std::filesystem::path& path,
                            const std::vector<LiveDockingRow>& log);

}  // namespace vdock
