#pragma once
// The docking loop on the wall clock against a DockingVehicle (vehicle/docking_vehicle.h):
// a real autopilot over MAVLink, with the cameras from any input. The simulated-time loop
// is docking_loop.h; both drive the same DockingStateMachine.
//
// Per control period k (at k / frame_rate_hz after the start when pacing, else as fast as
// the source gives frames; a late period is not made up, so a slow estimator lowers the
// rate instead of bursting):
//   1. stop when interrupted (kInterrupted), when the vehicle is not alive (kVehicleLost),
//      after max_duration_s (kDurationReached);
//   2. the next observation from the source (false: kEndOfInput), stamped with the wall
//      time since the start;
//   3. the vehicle's navigation (heading, depth) into the state machine with it;
//   4. the command to the vehicle: the machine's voltages, except NEUTRAL whenever the
//      machine has no target to act on (Search, LostTarget) or is finished (Docked,
//      Aborted). So on a real vehicle the search aids' thrusts (creep, sweep, depth hold:
//      ArduSub's ALT_HOLD holds depth at neutral) are never sent: target loss means neutral.
//   5. the period's row to on_period, then stop on Docked (kDocked) or Aborted (kAborted).
// Whatever ends the loop, the last command sent is neutral. Disarming is the vehicle's
// business (MavlinkVehicle::shutdown), done by the caller after this returns.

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
