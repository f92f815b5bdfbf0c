#pragma once
// The seed's docking strategy (seed 000, §3.2) as a state machine driven once per
// control period by the estimator's MarkerObservation. It never sees ground truth.
//
//   Search          no marker: neutral thrust (plus an optional slow search turn).
//                   -> VisualServoing when detected and fitness >= detect_fitness.
//   VisualServoing  P control (seed_p_controller.h) toward servo_setpoint
//                   (x 600, y 15, z -20 mm, yaw 0). Counts consecutive periods with
//                   |x - x_d|, |y - y_d|, |z - z_d| <= align tolerance and
//                   |yaw - yaw_d| <= yaw tolerance;
//                   -> DockingApproach after align_periods of them (5 periods = 165 ms).
//                   The x test is ours: seed 000 §3.2 names +-40 mm of the desired pose for
//                   x too, but notes that its criterion used y, z and yaw only, so its
//                   approach began near x = 500 mm. A huge align_tolerance_x_mm gives that.
//   DockingApproach x_d steps to approach_start_x (550 mm) and ramps at approach_speed down
//                   to approach_end_x (350 mm), y, z, yaw as in servoing;
//                   -> Docked when x_d has reached the end and x <= end + docked_tolerance_x
//                   with y, z, yaw within the align tolerances for docked_periods periods.
//   Docked          terminal; neutral thrust.
//   LostTarget      entered from servoing or approach after missed_periods_to_lose periods
//                   without a usable detection; neutral thrust (hold).
//                   -> VisualServoing on re-acquisition, -> Search after lost_hold_s.
//   Aborted         terminal, from any non-terminal state once timeout_s has passed since
//                   the first update; neutral thrust.
// Outlier gate (ours, off when gate_position_mm = 0): a detection whose position moved more
// than gate_position_mm + gate_speed_mm_s * dt, or whose yaw moved more than gate_yaw +
// gate_yaw_rate * dt, from the last accepted estimate (dt since it) counts as a missed
// period (neutral thrust). The gate holds only while tracking: once the target is lost
// (missed_periods_to_lose periods, gated ones included) the next detection re-acquires
// without it, so a real jump is followed after a short neutral pause.
// Estimate smoothing (ours, off when the time constants are 0): the controller sees a
// first-order low-pass of the accepted estimates, estimate_filter_time_s for x, y, z and
// yaw_filter_time_s for yaw and eps3 (the RM-GA's yaw is its noisiest output at range),
// restarted on every (re-)acquisition; the alignment and docking tests use the same
// smoothed estimate.
// Pose tracker (ours, off unless tracker.enabled; relative_pose_tracker.h): replaces the gate
// and the smoothing. Only measurements the confirmed track accepts are usable; a new track
// (searching, lost) needs tracker.confirm_updates consistent detections before servoing
// starts; the controller sees the filtered pose and the filter's rate. A period whose
// measurement the track rejects, or that has none, counts as missed (toward
// missed_periods_to_lose); with coast_on_prediction the controller then acts on the
// track's prediction instead of giving neutral thrust. The track restarts on LostTarget.
// Depth hold (ours, off when depth_hold_v_per_mm = 0): in Search and LostTarget, when the
// caller passes a depth reading (a pressure sensor, vehicle/navigation_sensors.h), the heave
// channel holds the depth of the last usable estimate (or the first reading) by P control,
// instead of neutral thrust under which a slightly heavy vehicle sinks.
// Search aids (ours, each off when its gain or offset is 0):
//   - heading hold (search_heading_hold_v_per_rad, needs the AHRS heading): the yaw channel
//     holds the heading Search was entered with, or, when search_heading is set, that
//     heading (the dock's facing heading, surveyed when the station was installed: looking
//     along it from within the docking funnel puts the marker near the image centre
//     whatever heading the vehicle arrived with), plus a sweep of +-search_sweep
//     (sinusoidal, period search_sweep_period_s) that scans the cameras' view across it;
//     with search_sweep_after_creep the first creep (below) looks straight along the
//     heading: the sweep starts, from phase 0, once the creep window search_creep_s is
//     over without a detection, and in every Search after a first detection (a loss);
//     the sweep of a vehicle that starts facing a dock too far to see in turbid water
//     turns the marker out of view while the current carries it aside (docking-sweep's
//     never-detected runs at 45-48 FTU, docs/docking.md "Session 8");
//   - creep: before the marker was ever detected the vehicle, pointed at the station by
//     whatever brought it there, creeps forward at search_surge_offset_v for at most
//     search_creep_s from the start; after a loss it does not creep.
//     Creep ramp (off when search_creep_ramp_v_per_s = 0): after search_creep_ramp_after_s
//     without a candidate the offset grows at search_creep_ramp_v_per_s up to
//     search_creep_max_v (a current against the vehicle is not felt by any sensor; a
//     vehicle that has seen nothing for a while pushes harder), still within search_creep_s.
//     Creep brake (off when search_brake_fitness = 0): a period whose estimate has a fitness
//     >= search_brake_fitness (a candidate: detected or not, confirmed by the tracker or not)
//     stops the creep for search_brake_hold_s, and the ramp starts again from the base offset
//     after it, so a vehicle that has the marker faintly in view does not run past it.
//     Facing-gated creep (off when search_creep_facing = 0, needs the heading): the ramp's
//     extra offset applies only while the heading is within search_creep_facing of the
//     search heading (the sweep faces the dock); looking away, the creep is the base offset.
//     A strong creep while the cameras look away runs past the detection ring unseen.
//   - candidate steering (search_candidate_fitness > 0, needs the AHRS heading): a detection
//     the machine cannot use yet (F below detect_fitness, e.g. the estimator's rim-confirmed
//     detections at 0.15-0.4, or one the tracker has not confirmed) with F >=
//     search_candidate_fitness is a candidate: for search_candidate_hold_s after it the
//     heading hold turns toward the candidate's bearing (heading + atan2(y, x) of its
//     position from the vehicle origin) without the sweep, and the surge channel drives at
//     search_candidate_surge_v while the candidate's x is beyond servo x +
//     search_candidate_close_mm (neutral within it), overriding the creep and its brake; in
//     Search at any time, before or after a first detection. Why: at 28-48 FTU the
//     0.1 m/s current carries a vehicle that has seen only weak candidates out of view
//     before it is close enough for F >= 0.4; closing in on the candidate brings it there.
// Approach hold (ours, off when approach_hold_periods = 0; needs the tracker with
// coast_on_prediction): in DockingApproach, when the last usable measurement was aligned
// (y, z, yaw within the align tolerances: inside the approach funnel), up to
// approach_hold_periods consecutive missed periods (instead of missed_periods_to_lose) are
// coasted on the track's prediction, with the approach's x setpoint held where it was; the
// ramp resumes from there on the next usable measurement. Why: at 385-405 mm in the 40 FTU
// night run a sphere leaves the right image for ~5 periods and the seed's loss sends the
// vehicle back to 600 mm (~10 s).
// Approach resume (ours, off when approach_resume_s = 0): a LostTarget entered from the
// approach that re-acquires within approach_resume_s with an aligned pose whose x is at most
// approach_start_x + align_tolerance_x goes back to DockingApproach with the ramp starting at
// the measured x (not below approach_end_x), instead of VisualServoing toward 600 mm.
// Integral term (ours, off when controller.integral_gains are 0, seed_p_controller.h): while
// servoing or approaching, every period with a usable measurement adds ki * error * dt to a
// per-channel offset (surge from x, heave from z, sway from y; an axis only while its error
// is within integral_band_mm, each offset clamped to +-integral_limit_v). The offsets are
// added to the commands in every non-terminal state, LostTarget and Search included: they
// are what holds the vehicle against the current, which does not stop when the marker is
// lost. They are kept across losses (the current is) and cleared only by a new machine.
// The estimate's rate (for the optional derivative term) is a first-order filtered
// difference of consecutive usable estimates; it restarts from zero after any missed period.
// A missed period that does not (yet) lose the target gives neutral thrust and breaks any
// run of aligned periods. The seed states no behaviour for losing the target; this is ours.

#include <string>

#include "control/marker_observation.h"
#include "control/relative_pose.h"
#include "control/relative_pose_tracker.h"
#include "control/seed_p_controller.h"
#include "vehicle/navigation_sensors.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

enum class DockingState {
  kSearch,
  kVisualServoing,
  kDockingApproach,
  kDocked,
  kLostTarget,
  kAborted
};

// "Search", "VisualServoing", "DockingApproach", "Docked", "LostTarget", "Aborted".
const char* dockingStateName(DockingState state);

struct DockingThresholds {
  double detect_fitness = 0.4;
  ServoSetpoint servo_setpoint{600, 15, -20, 0};
  double align_tolerance_x_mm = 40;  // about servo x, for entering the approach (ours)
  double align_tolerance_y_mm = 40;
  double align_tolerance_z_mm = 40;
  double align_tolerance_yaw = 7.0 * M_PI / 180.0;  // rad
  int align_periods = 5;
  double approach_start_x_mm = 550;
  double approach_end_x_mm = 350;
  double approach_speed_mm_s = 20;  // ours: the seed took ~13 s from 550 to 350 mm
  // Ours (0 = off, the seed's step to x = 600 mm): in VisualServoing the x setpoint starts at
  // the estimate and moves toward servo x at this speed, so a far start is not a full-thrust
  // charge (at 900 mm the seed's gains saturate the surge thruster).
  double servo_ramp_mm_s = 0;
  double docked_tolerance_x_mm = 30;
  int docked_periods = 5;
  int missed_periods_to_lose = 5;  // ours: as long as the seed's 165 ms alignment window
  double lost_hold_s = 2.0;
  double timeout_s = 60.0;
  double search_yaw_offset_v = 0.0;  // added to neutral on the yaw channel while searching
  // Search aids (ours, off when 0, see above).
  double search_surge_offset_v = 0.0;
  double search_creep_s = 20.0;
  double search_creep_ramp_after_s = 3.0;  // s without a candidate before the ramp starts
  double search_creep_ramp_v_per_s = 0.0;  // 0: no ramp
  double search_creep_max_v = 0.4;         // the ramp's ceiling (offset from neutral)
  double search_brake_fitness = 0.0;       // 0: no brake
  double search_brake_hold_s = 1.0;
  // Candidate steering and facing-gated creep (ours, off when 0, see "Search aids" above).
  double search_candidate_fitness = 0.0;  // 0: off
  double search_candidate_hold_s = 2.0;
  double search_candidate_surge_v = 0.3;
  double search_candidate_close_mm = 100;  // no surge once x <= servo x + this
  double search_creep_facing = 0.0;        // rad; 0: the ramp ignores where the sweep looks
  bool search_sweep_after_creep = false;   // no sweep during the first creep (see above)
  double search_heading_hold_v_per_rad = 0.0;
  double search_sweep = 0.0;  // rad, amplitude of the heading sweep
  double search_sweep_period_s = 8.0;
  // The heading the search holds and sweeps around (rad, in the heading sensor's frame):
  // the dock's surveyed facing heading. Unset: the heading Search was entered with.
  bool has_search_heading = false;
  double search_heading = 0.0;
  // Outlier gate on consecutive estimates (0 = off), see above.
  double gate_position_mm = 0;
  double gate_speed_mm_s = 600;       // the vehicle's and estimate's plausible speed
  double gate_yaw = 0;                // rad; 0 = no yaw gate
  double gate_yaw_rate = 1.0;         // rad/s
  double estimate_filter_time_s = 0;  // low-pass of x, y, z the controller sees
  double yaw_filter_time_s = 0;       // low-pass of yaw and eps3 the controller sees
  RelativePoseTrackerConfig tracker;  // replaces gate and smoothing when enabled
  bool coast_on_prediction = true;    // with the tracker: control on the prediction when missed
  double depth_hold_v_per_mm = 0;     // > 0: heave P gain holding depth in Search/LostTarget
  // Approach through a short loss (ours, see "Approach hold" above; 0 = off).
  int approach_hold_periods = 0;  // missed periods coasted in the approach before LostTarget
  double approach_resume_s = 0;   // LostTarget from the approach: resume it within this time
};

struct DockingCommand {
  ThrusterVoltages voltages_v{2.5, 2.5, 2.5, 2.5};
  DockingState state = DockingState::kSearch;
  bool has_measurement = false;  // a usable detection this period (gated ones are not)
  bool gated = false;            // detected but rejected by the outlier gate
  bool coasting = false;         // no usable measurement, control acted on the track's prediction
  TrackUpdate track = TrackUpdate::kNone;  // what the tracker did (kNone when it is off)
  RelativePose measured;                   // valid when has_measurement or coasting
  RelativePoseRate rate;   // filtered rate of the estimate (zero on a fresh detection)
  ServoSetpoint setpoint;  // the setpoint in force (servoing / approach)
};

class DockingStateMachine {
 public:
  DockingStateMachine(const DockingThresholds& thresholds, const SeedPControllerConfig& controller,
                      const RelativePoseAxes& axes = RelativePoseAxes{});

  // One control period. Observations must come in non-decreasing time.
  // `navigation` (optional): the vehicle's depth (for the depth hold in Search and
  // LostTarget) and heading and yaw rate (for the tracker, relative_pose_tracker.h).
  DockingCommand update(const MarkerObservation& observation,
                        const NavigationReading* navigation = nullptr);

  DockingState state() const { return state_; }
  bool finished() const {
    return state_ == DockingState::kDocked || state_ == DockingState::kAborted;
  }
  // Time of the observation that entered Docked (valid when state() == kDocked).
  double dockedTime() const { return docked_time_s_; }

 private:
  bool aligned(const RelativePose& p, const ServoSetpoint& s) const;
  // aligned() and x within align_tolerance_x_mm of the servo x (the approach's entry test).
  bool readyToApproach(const RelativePose& p, const ServoSetpoint& s) const;
  // The two ways a detection becomes the controller's measurement; each fills command
  // (measured, rate, gated, ...) and returns whether the period has a usable measurement.
  bool acceptWithTracker(const RelativePose* raw, double tilt, double t, bool tracking,
                         const NavigationReading* navigation, DockingCommand& command);
  bool acceptWithGate(bool usable, const RelativePose& raw, double t, bool tracking,
                      DockingCommand& command);
  // Search's heading hold, sweep and creep, and the depth hold of Search and LostTarget.
  void searchAids(double t, bool usable, const NavigationReading* navigation,
                  DockingCommand& command);
  void enter(DockingState next, double time_s);
  // The integral term: accumulate on a usable measurement, add to a command.
  void integrate(const RelativePose& measured, const ServoSetpoint& setpoint, double dt_s);
  void addIntegral(ThrusterVoltages& voltages) const;
  ThrusterVoltages neutral() const;

  DockingThresholds thresholds_;
  SeedPControllerConfig controller_;
  RelativePoseAxes axes_;
  DockingState state_ = DockingState::kSearch;
  bool started_ = false;
  double start_time_s_ = 0;
  double state_entered_s_ = 0;
  double docked_time_s_ = 0;
  void updateRate(const RelativePose& measured, double time_s);

  bool gate(const RelativePose& m, double time_s) const;
  bool have_accepted_ = false;  // an accepted estimate while tracking (for the gate)
  RelativePose accepted_;       // the last accepted (raw) estimate
  double accepted_time_s_ = 0;
  bool have_smoothed_ = false;
  RelativePose smoothed_;
  double smoothed_time_s_ = 0;

  bool have_previous_ = false;  // a usable estimate in the previous period
  RelativePose previous_;
  double previous_time_s_ = 0;
  RelativePoseRate rate_;
  int aligned_count_ = 0;
  int missed_count_ = 0;
  RelativePoseTracker tracker_;
  double servoX(double from_mm, double dt_s);
  double servo_x_mm_ = 600;  // the ramped servo x setpoint
  double last_update_s_ = 0;
  bool ever_detected_ = false;
  // The approach ramp: x_d = max(end, ramp_from_x - speed * (t - ramp_from_s)).
  double ramp_from_x_mm_ = 550;
  double ramp_from_s_ = 0;
  bool ramp_held_ = false;  // in an approach hold: x_d stays at held_x_mm_
  double held_x_mm_ = 0;
  bool last_aligned_ = false;        // the last usable measurement was aligned (approach funnel)
  bool lost_from_approach_ = false;  // the current LostTarget was entered from the approach
  double approachSetpoint(double t) const;
  // A re-acquisition that goes back into the approach (see "Approach resume" above).
  bool resumesApproach(const RelativePose& measured, double t) const;
  double creep_clock_s_ = 0;  // when the creep (re)started: the start, or the end of a brake
  double last_candidate_s_ = -1e300;
  // The creep's surge offset at time t (0 when braked or over), see "Creep ramp" above.
  double creepOffset(double t, const NavigationReading* navigation) const;
  // Candidate steering (see "Search aids" above).
  void noteCandidate(const MarkerObservation& observation, bool usable,
                     const NavigationReading* navigation);
  double candidate_s_ = -1e300;   // time of the last candidate
  double candidate_heading_ = 0;  // rad, heading toward it when it was seen
  double candidate_x_mm_ = 0;     // its depth x
  bool have_search_heading_ = false;
  double search_heading_ = 0;
  ThrusterVoltages integral_v_{0, 0, 0, 0};  // offsets from the integral term per channel
  bool have_hold_depth_ = false;
  double hold_depth_mm_ = 0;
};

}  // namespace vdock
