#pragma once
// The seed's docking strategy (seed 000 §3.2, [Seed000]) as a state machine, one update
// per control period: Search -> VisualServoing -> DockingApproach -> Docked, with
// LostTarget (hold) and Aborted (timeout_s). Input: the estimator's MarkerObservation
// (T_left_marker in mm, fitness, detected) and optionally the vehicle's depth and heading
// (NavigationReading); output: four thruster voltages (surge, yaw, heave, sway; 2.5 V
// neutral) and the state. It never sees ground truth. Beyond the seed, each off unless
// its threshold is set: outlier gate, estimate smoothing, pose tracker, depth hold, search
// aids, approach hold/resume, integral term. What each state and option does, in full:
// docs/docking.md, "State machine in detail".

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
  // Search aids (ours, off when 0; docs/docking.md, "Search aids").
  double search_surge_offset_v = 0.0;
  double search_creep_s = 20.0;
  double search_creep_ramp_after_s = 3.0;  // s without a candidate before the ramp starts
  double search_creep_ramp_v_per_s = 0.0;  // 0: no ramp
  double search_creep_max_v = 0.4;         // the ramp's ceiling (offset from neutral)
  double search_brake_fitness = 0.0;       // 0: no brake
  double search_brake_hold_s = 1.0;
  // Candidate steering and facing-gated creep (ours, off when 0, docs/docking.md, "Search aids").
  double search_candidate_fitness = 0.0;  // 0: off
  double search_candidate_hold_s = 2.0;
  double search_candidate_surge_v = 0.3;
  double search_candidate_close_mm = 100;  // no surge once x <= servo x + this
  double search_creep_facing = 0.0;        // rad; 0: the ramp ignores where the sweep looks
  bool search_sweep_after_creep = false;   // no sweep during the first creep (docs/docking.md)
  double search_heading_hold_v_per_rad = 0.0;
  double search_sweep = 0.0;  // rad, amplitude of the heading sweep
  double search_sweep_period_s = 8.0;
  // The heading the search holds and sweeps around (rad, in the heading sensor's frame):
  // the dock's surveyed facing heading. Unset: the heading Search was entered with.
  bool has_search_heading = false;
  double search_heading = 0.0;
  // Outlier gate on consecutive estimates (0 = off; docs/docking.md, "Outlier gate").
  double gate_position_mm = 0;
  double gate_speed_mm_s = 600;       // the vehicle's and estimate's plausible speed
  double gate_yaw = 0;                // rad; 0 = no yaw gate
  double gate_yaw_rate = 1.0;         // rad/s
  double estimate_filter_time_s = 0;  // low-pass of x, y, z the controller sees
  double yaw_filter_time_s = 0;       // low-pass of yaw and eps3 the controller sees
  RelativePoseTrackerConfig tracker;  // replaces gate and smoothing when enabled
  bool coast_on_prediction = true;    // with the tracker: control on the prediction when missed
  double depth_hold_v_per_mm = 0;     // > 0: heave P gain holding depth in Search/LostTarget
  // Approach through a short loss (ours, 0 = off; docs/docking.md, "Approach hold").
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
  // A re-acquisition that goes back into the approach (docs/docking.md, "Approach resume").
  bool resumesApproach(const RelativePose& measured, double t) const;
  double creep_clock_s_ = 0;  // when the creep (re)started: the start, or the end of a brake
  double last_candidate_s_ = -1e300;
  // The creep's surge offset at time t (0 when braked or over), docs/docking.md, "Creep ramp".
  double creepOffset(double t, const NavigationReading* navigation) const;
  // Candidate steering (docs/docking.md, "Search aids").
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
