#include "control/docking_state_machine.h"

#include <algorithm>
#include <cmath>

#include "geometry/se3.h"

namespace vdock {

namespace {
// Control clocks are sums of periods; compare elapsed times with this slack so that
// 30 periods of 1/30 s count as one second.
constexpr double kTimeSlack_s = 1e-9;
}  // namespace

const char* dockingStateName(DockingState state) {
  switch (state) {
    case DockingState::kSearch:
      return "Search";
    case DockingState::kVisualServoing:
      return "VisualServoing";
    case DockingState::kDockingApproach:
      return "DockingApproach";
    case DockingState::kDocked:
      return "Docked";
    case DockingState::kLostTarget:
      return "LostTarget";
    case DockingState::kAborted:
      return "Aborted";
  }
  return "?";
}

DockingStateMachine::DockingStateMachine(const DockingThresholds& thresholds,
                                         const SeedPControllerConfig& controller,
                                         const RelativePoseAxes& axes)
    : thresholds_(thresholds), controller_(controller), axes_(axes), tracker_(thresholds.tracker) {}

ThrusterVoltages DockingStateMachine::neutral() const {
  return neutralVoltages(controller_.neutral_v);
}

bool DockingStateMachine::aligned(const RelativePose& p, const ServoSetpoint& s) const {
  return std::abs(p.y - s.y) <= thresholds_.align_tolerance_y_mm &&
         std::abs(p.z - s.z) <= thresholds_.align_tolerance_z_mm &&
         std::abs(std::remainder(p.yaw - s.yaw, 2 * M_PI)) <= thresholds_.align_tolerance_yaw;
}

bool DockingStateMachine::gate(const RelativePose& m, double time_s) const {
  if (!have_accepted_) return true;
  const double dt = std::max(0.0, time_s - accepted_time_s_);
  if (thresholds_.gate_position_mm > 0) {
    const double d = std::sqrt((m.x - accepted_.x) * (m.x - accepted_.x) +
                               (m.y - accepted_.y) * (m.y - accepted_.y) +
                               (m.z - accepted_.z) * (m.z - accepted_.z));
    if (d > thresholds_.gate_position_mm + thresholds_.gate_speed_mm_s * dt) return false;
  }
  if (thresholds_.gate_yaw > 0 && std::abs(std::remainder(m.yaw - accepted_.yaw, 2 * M_PI)) >
                                      thresholds_.gate_yaw + thresholds_.gate_yaw_rate * dt)
    return false;
  return true;
}

void DockingStateMachine::enter(DockingState next, double time_s) {
  lost_from_approach_ =
      next == DockingState::kLostTarget && state_ == DockingState::kDockingApproach;
  if (next == DockingState::kDockingApproach) {
    ramp_from_x_mm_ = thresholds_.approach_start_x_mm;
    ramp_from_s_ = time_s;
  }
  ramp_held_ = false;
  state_ = next;
  state_entered_s_ = time_s;
  if (next == DockingState::kSearch) have_search_heading_ = false;
  if (next == DockingState::kLostTarget) tracker_.reset();
  aligned_count_ = 0;
  missed_count_ = 0;
}

void DockingStateMachine::integrate(const RelativePose& m, const ServoSetpoint& s, double dt) {
  const IntegralGains& ki = controller_.integral_gains;
  const double dt_s = std::clamp(dt, 0.0, 0.2);  // a long gap is no long integration
  const auto add = [&](int channel, double gain, double error) {
    if (gain == 0 || std::abs(error) > controller_.integral_band_mm) return;
    integral_v_[channel] = std::clamp(integral_v_[channel] + gain * error * dt_s,
                                      -controller_.integral_limit_v, controller_.integral_limit_v);
  };
  add(kSurgeChannel, ki.x_v_per_mm_s, s.x - m.x);
  add(kHeaveChannel, ki.z_v_per_mm_s, s.z - m.z);
  add(kSwayChannel, ki.y_v_per_mm_s, s.y - m.y);
}

void DockingStateMachine::addIntegral(ThrusterVoltages& v) const {
  for (int channel = 0; channel < 4; ++channel) {
    if (integral_v_[channel] == 0) continue;
    v[channel] = std::clamp(
        v[channel] + integral_v_[channel],
        std::max(controller_.min_v, controller_.neutral_v - controller_.command_limit_v[channel]),
        std::min(controller_.max_v, controller_.neutral_v + controller_.command_limit_v[channel]));
  }
}

void DockingStateMachine::updateRate(const RelativePose& m, double time_s) {
  const double dt = time_s - previous_time_s_;
  if (!have_previous_ || dt <= 0) {
    rate_ = RelativePoseRate{};
  } else {
    const double a = dt / (controller_.rate_filter_time_s + dt);
    rate_.x += a * ((m.x - previous_.x) / dt - rate_.x);
    rate_.y += a * ((m.y - previous_.y) / dt - rate_.y);
    rate_.z += a * ((m.z - previous_.z) / dt - rate_.z);
    rate_.yaw += a * (std::remainder(m.yaw - previous_.yaw, 2 * M_PI) / dt - rate_.yaw);
    rate_.eps3 += a * ((m.eps3 - previous_.eps3) / dt - rate_.eps3);
  }
  previous_ = m;
  previous_time_s_ = time_s;
}

bool DockingStateMachine::readyToApproach(const RelativePose& m, const ServoSetpoint& s) const {
  return aligned(m, s) &&
         std::abs(m.x - thresholds_.servo_setpoint.x) <= thresholds_.align_tolerance_x_mm;
}

bool DockingStateMachine::acceptWithTracker(const RelativePose* raw, double tilt, double t,
                                            bool tracking, const NavigationReading* navigation,
                                            DockingCommand& command) {
  command.track = tracker_.update(t, raw, tilt, navigation);
  const bool accepted = command.track == TrackUpdate::kAccepted ||
                        command.track == TrackUpdate::kReplaced ||
                        command.track == TrackUpdate::kPosition;
  command.gated = raw && !accepted;
  if (accepted) {
    command.has_measurement = true;
    command.measured = tracker_.pose();
    command.rate = tracker_.rate();
  } else if (tracking && tracker_.confirmed() && thresholds_.coast_on_prediction) {
    command.coasting = true;
    command.measured = tracker_.pose();
    command.rate = tracker_.rate();
  }
  return accepted;
}

bool DockingStateMachine::acceptWithGate(bool usable, const RelativePose& raw, double t,
                                         bool tracking, DockingCommand& command) {
  if (usable && tracking && !gate(raw, t)) {
    usable = false;
    command.gated = true;
  }
  if (usable) {
    have_accepted_ = true;
    accepted_ = raw;
    accepted_time_s_ = t;
    // Smoothing (restarted whenever the previous period had no accepted estimate).
    if (have_smoothed_ && have_previous_ && t > smoothed_time_s_) {
      const double dt = t - smoothed_time_s_;
      const double a = dt / (thresholds_.estimate_filter_time_s + dt);
      const double b = dt / (thresholds_.yaw_filter_time_s + dt);
      smoothed_.x += a * (raw.x - smoothed_.x);
      smoothed_.y += a * (raw.y - smoothed_.y);
      smoothed_.z += a * (raw.z - smoothed_.z);
      smoothed_.yaw += b * std::remainder(raw.yaw - smoothed_.yaw, 2 * M_PI);
      smoothed_.eps3 += b * (raw.eps3 - smoothed_.eps3);
    } else {
      smoothed_ = raw;
    }
    have_smoothed_ = true;
    smoothed_time_s_ = t;
    command.has_measurement = true;
    command.measured = smoothed_;
    updateRate(command.measured, t);
    command.rate = rate_;
  }
  return usable;
}

void DockingStateMachine::searchAids(double t, bool usable, const NavigationReading* navigation,
                                     DockingCommand& command) {
  if (state_ == DockingState::kSearch) {
    double yaw_v = controller_.neutral_v + thresholds_.search_yaw_offset_v;
    const bool steering = thresholds_.search_candidate_fitness > 0 &&
                          t - candidate_s_ < thresholds_.search_candidate_hold_s - kTimeSlack_s;
    const double creep_v =
        !steering ? creepOffset(t, navigation)
        : candidate_x_mm_ > thresholds_.servo_setpoint.x + thresholds_.search_candidate_close_mm
            ? thresholds_.search_candidate_surge_v
            : 0.0;
    if (creep_v != 0)
      command.voltages_v[kSurgeChannel] =
          std::clamp(controller_.neutral_v + creep_v, controller_.min_v, controller_.max_v);
    if (navigation && navigation->has_heading && thresholds_.search_heading_hold_v_per_rad > 0) {
      if (!have_search_heading_) {  // reset on entering Search
        have_search_heading_ = true;
        search_heading_ =
            thresholds_.has_search_heading ? thresholds_.search_heading : navigation->heading;
      }
      double wanted = search_heading_;
      if (steering)
        wanted = candidate_heading_;
      else if (thresholds_.search_sweep > 0 && thresholds_.search_sweep_period_s > 0) {
        // The sweep's start: entering Search, or the end of the first creep's window.
        double sweep_from = state_entered_s_;
        if (thresholds_.search_sweep_after_creep && !ever_detected_)
          sweep_from = std::max(sweep_from, start_time_s_ + thresholds_.search_creep_s);
        if (t >= sweep_from)
          wanted += thresholds_.search_sweep *
                    std::sin(2 * M_PI * (t - sweep_from) / thresholds_.search_sweep_period_s);
      }
      // A heading to the right of the wanted one (larger) needs a left turn (below neutral).
      yaw_v += thresholds_.search_heading_hold_v_per_rad *
               std::remainder(wanted - navigation->heading, 2 * M_PI);
    }
    command.voltages_v[kYawChannel] = std::clamp(yaw_v, controller_.min_v, controller_.max_v);
  }
  if (!usable && navigation && navigation->has_depth && thresholds_.depth_hold_v_per_mm > 0) {
    if (!have_hold_depth_) {
      have_hold_depth_ = true;
      hold_depth_mm_ = navigation->depth_mm;
    }
    // Heave + pushes down: too deep (depth > hold) needs a voltage below neutral.
    command.voltages_v[kHeaveChannel] =
        std::clamp(controller_.neutral_v +
                       thresholds_.depth_hold_v_per_mm * (hold_depth_mm_ - navigation->depth_mm),
                   controller_.min_v, controller_.max_v);
  }
}

DockingCommand DockingStateMachine::update(const MarkerObservation& observation,
                                           const NavigationReading* navigation) {
  const double t = observation.time_s;
  if (!started_) {
    started_ = true;
    start_time_s_ = t;
    state_entered_s_ = t;
    creep_clock_s_ = t;
  }
  if (thresholds_.search_brake_fitness > 0 &&
      observation.fitness >= thresholds_.search_brake_fitness) {
    // A candidate: the creep stops now and restarts weak once the brake hold is over.
    last_candidate_s_ = t;
    creep_clock_s_ = t + thresholds_.search_brake_hold_s;
  }
  DockingCommand command;
  command.setpoint = thresholds_.servo_setpoint;
  command.voltages_v = neutral();

  bool usable = observation.detected && observation.fitness >= thresholds_.detect_fitness &&
                isValidPose(observation.T_left_marker, 1e-4);
  // Tracking: the gate applies; searching or lost: any detection re-acquires.
  const bool tracking =
      state_ == DockingState::kVisualServoing || state_ == DockingState::kDockingApproach;
  if (!tracking) have_accepted_ = false;
  RelativePose raw;
  if (usable) raw = relativePoseFromMarker(observation.T_left_marker, axes_);
  usable = thresholds_.tracker.enabled ? acceptWithTracker(usable ? &raw : nullptr, raw.tilt, t,
                                                           tracking, navigation, command)
                                       : acceptWithGate(usable, raw, t, tracking, command);
  if (thresholds_.search_candidate_fitness > 0) noteCandidate(observation, usable, navigation);
  have_previous_ = usable;
  if (usable) ever_detected_ = true;
  if (usable && navigation && navigation->has_depth) {
    // The depth to hold if the target is lost: where the vehicle last saw it.
    have_hold_depth_ = true;
    hold_depth_mm_ = navigation->depth_mm;
  }

  if (!finished() && t - start_time_s_ >= thresholds_.timeout_s - kTimeSlack_s)
    enter(DockingState::kAborted, t);

  switch (state_) {
    case DockingState::kDocked:
    case DockingState::kAborted:
      break;

    case DockingState::kSearch:
    case DockingState::kLostTarget:
      if (usable && resumesApproach(command.measured, t)) {
        // Back into the approach where the vehicle is, not back to 600 mm.
        enter(DockingState::kDockingApproach, t);
        ramp_from_x_mm_ = std::clamp(command.measured.x, thresholds_.approach_end_x_mm,
                                     thresholds_.approach_start_x_mm);
        command.setpoint.x = approachSetpoint(t);
        last_aligned_ = true;
        command.voltages_v =
            seedPControl(command.measured, command.setpoint, controller_, &command.rate);
      } else if (usable) {
        enter(DockingState::kVisualServoing, t);
        servo_x_mm_ = command.measured.x;  // the x setpoint ramp starts where the vehicle is
        command.setpoint.x = servoX(command.measured.x, 0);
        command.voltages_v =
            seedPControl(command.measured, command.setpoint, controller_, &command.rate);
        if (readyToApproach(command.measured, command.setpoint)) aligned_count_ = 1;
      } else if (state_ == DockingState::kLostTarget &&
                 t - state_entered_s_ >= thresholds_.lost_hold_s - kTimeSlack_s) {
        enter(DockingState::kSearch, t);
      }
      searchAids(t, usable, navigation, command);
      addIntegral(command.voltages_v);
      break;

    case DockingState::kVisualServoing:
    case DockingState::kDockingApproach: {
      const bool approaching = state_ == DockingState::kDockingApproach;
      if (approaching) {
        if (ramp_held_ && usable) {  // the hold is over: the ramp goes on from the held x
          ramp_held_ = false;
          ramp_from_x_mm_ = held_x_mm_;
          ramp_from_s_ = t;
        }
        command.setpoint.x = ramp_held_ ? held_x_mm_ : approachSetpoint(t);
      } else {
        command.setpoint.x = servoX(servo_x_mm_, t - last_update_s_);
      }
      if (!usable) {
        aligned_count_ = 0;
        // Inside the funnel, a short loss is coasted through with the ramp held.
        const bool hold = approaching && thresholds_.approach_hold_periods > 0 && last_aligned_ &&
                          command.coasting;
        const int limit =
            hold ? std::max(thresholds_.approach_hold_periods, thresholds_.missed_periods_to_lose)
                 : thresholds_.missed_periods_to_lose;
        if (++missed_count_ >= limit) {
          enter(DockingState::kLostTarget, t);
          command.coasting = false;
        } else if (command.coasting) {
          if (hold && !ramp_held_) {
            ramp_held_ = true;
            held_x_mm_ = command.setpoint.x;
          }
          command.voltages_v =
              seedPControl(command.measured, command.setpoint, controller_, &command.rate);
        }
        addIntegral(command.voltages_v);
        break;
      }
      missed_count_ = 0;
      last_aligned_ = aligned(command.measured, command.setpoint);
      integrate(command.measured, command.setpoint, t - last_update_s_);
      command.voltages_v =
          seedPControl(command.measured, command.setpoint, controller_, &command.rate);
      addIntegral(command.voltages_v);
      if (state_ == DockingState::kVisualServoing) {
        aligned_count_ =
            readyToApproach(command.measured, command.setpoint) ? aligned_count_ + 1 : 0;
        if (aligned_count_ >= thresholds_.align_periods) enter(DockingState::kDockingApproach, t);
      } else {
        const bool at_end =
            command.setpoint.x <= thresholds_.approach_end_x_mm &&
            command.measured.x <= thresholds_.approach_end_x_mm + thresholds_.docked_tolerance_x_mm;
        aligned_count_ =
            (aligned(command.measured, command.setpoint) && at_end) ? aligned_count_ + 1 : 0;
        if (aligned_count_ >= thresholds_.docked_periods) {
          enter(DockingState::kDocked, t);
          docked_time_s_ = t;
          command.voltages_v = neutral();
        }
      }
      break;
    }
  }
  command.state = state_;
  last_update_s_ = t;
  return command;
}

void DockingStateMachine::noteCandidate(const MarkerObservation& o, bool usable,
                                        const NavigationReading* navigation) {
  if (usable || !o.detected || o.fitness < thresholds_.search_candidate_fitness || !navigation ||
      !navigation->has_heading || !isValidPose(o.T_left_marker, 1e-4))
    return;
  const RelativePose c = relativePoseFromMarker(o.T_left_marker, axes_);
  if (!(c.x > 0)) return;  // behind the camera: not a marker
  // Its position from the vehicle origin (the camera's lever arm), in vehicle axes.
  const double x = c.x + thresholds_.tracker.camera_x_mm;
  const double y = c.y + thresholds_.tracker.camera_y_mm;
  candidate_s_ = o.time_s;
  candidate_heading_ = std::remainder(navigation->heading + std::atan2(y, x), 2 * M_PI);
  candidate_x_mm_ = c.x;
}

double DockingStateMachine::creepOffset(double t, const NavigationReading* navigation) const {
  const DockingThresholds& d = thresholds_;
  if (ever_detected_ || d.search_surge_offset_v == 0 ||
      t - start_time_s_ >= d.search_creep_s - kTimeSlack_s)
    return 0;
  if (d.search_brake_fitness > 0 && t - last_candidate_s_ < d.search_brake_hold_s - kTimeSlack_s)
    return 0;
  double v = d.search_surge_offset_v;
  if (d.search_creep_facing > 0 && navigation && navigation->has_heading && have_search_heading_ &&
      std::abs(std::remainder(navigation->heading - search_heading_, 2 * M_PI)) >
          d.search_creep_facing)
    return v;  // looking away from the dock: no more than the base creep
  const double ramp_s = t - creep_clock_s_ - d.search_creep_ramp_after_s;
  if (d.search_creep_ramp_v_per_s > 0 && ramp_s > 0)
    v = std::max(v, std::min(d.search_creep_max_v, v + d.search_creep_ramp_v_per_s * ramp_s));
  return v;
}

double DockingStateMachine::approachSetpoint(double t) const {
  return std::max(thresholds_.approach_end_x_mm,
                  ramp_from_x_mm_ - thresholds_.approach_speed_mm_s * (t - ramp_from_s_));
}

bool DockingStateMachine::resumesApproach(const RelativePose& m, double t) const {
  return state_ == DockingState::kLostTarget && lost_from_approach_ &&
         thresholds_.approach_resume_s > 0 &&
         t - state_entered_s_ <= thresholds_.approach_resume_s + kTimeSlack_s &&
         aligned(m, thresholds_.servo_setpoint) &&
         m.x <= thresholds_.approach_start_x_mm + thresholds_.align_tolerance_x_mm;
}

double DockingStateMachine::servoX(double from_mm, double dt_s) {
  const double target = thresholds_.servo_setpoint.x;
  if (thresholds_.servo_ramp_mm_s <= 0) return servo_x_mm_ = target;
  const double step = thresholds_.servo_ramp_mm_s * std::max(0.0, dt_s);
  servo_x_mm_ = from_mm + std::clamp(target - from_mm, -step, step);
  return servo_x_mm_;
}

}  // namespace vdock
