#include "control/relative_pose_tracker.h"

#include <algorithm>
#include <cmath>

namespace vdock {

const char* trackUpdateName(TrackUpdate update) {
  switch (update) {
    case TrackUpdate::kNone:
      return "none";
    case TrackUpdate::kTentative:
      return "tentative";
    case TrackUpdate::kAccepted:
      return "accepted";
    case TrackUpdate::kRejected:
      return "rejected";
    case TrackUpdate::kCoasting:
      return "coasting";
    case TrackUpdate::kReplaced:
      return "replaced";
    case TrackUpdate::kPosition:
      return "position";
  }
  return "?";
}

void RelativePoseTracker::Axis::init(double z, double r, double rate_variance) {
  p = z;
  v = 0;
  a = r;
  b = 0;
  c = rate_variance;
}

void RelativePoseTracker::Axis::predict(double dt, double q) {
  p += v * dt;
  // P' = F P F^T + Q, F = [[1, dt], [0, 1]], Q = q [[dt^4/4, dt^3/2], [dt^3/2, dt^2]].
  const double a2 = a + 2 * dt * b + dt * dt * c + q * dt * dt * dt * dt / 4;
  const double b2 = b + dt * c + q * dt * dt * dt / 2;
  const double c2 = c + q * dt * dt;
  a = a2;
  b = b2;
  c = c2;
}

void RelativePoseTracker::Axis::correct(double z, double r) {
  const double s = a + r;
  const double k0 = a / s;
  const double k1 = b / s;
  const double nu = z - p;
  p += k0 * nu;
  v += k1 * nu;
  // P' = (I - K H) P, H = [1, 0].
  const double a2 = (1 - k0) * a;
  const double b2 = (1 - k0) * b;
  const double c2 = c - k1 * b;
  a = a2;
  b = b2;
  c = c2;
}

RelativePoseTracker::RelativePoseTracker(const RelativePoseTrackerConfig& config)
    : config_(config) {}

void RelativePoseTracker::reset() {
  have_track_ = false;
  confirmed_ = false;
  have_rival_ = false;
  last_chi2_ = 0;
}

RelativePoseTracker::Measurement RelativePoseTracker::toFilterAxes(const RelativePose& m) const {
  Measurement f;
  const double s = std::max(std::abs(m.x), 1.0) / config_.reference_range_mm;
  const double sx = config_.sigma_x_mm * s * s;
  const double sy = config_.sigma_y_mm * s;
  const double sz = config_.sigma_z_mm * s;
  const double syaw = config_.sigma_yaw * s;
  f.z = m.z;
  f.r[2] = sz * sz;
  f.r[3] = syaw * syaw;
  if (!has_heading_) {
    f.x = m.x;
    f.y = m.y;
    f.yaw = m.yaw;
    f.r[0] = sx * sx;
    f.r[1] = sy * sy;
    return f;
  }
  // Marker from the vehicle origin, turned into heading-stabilised axes.
  const double hx = m.x + config_.camera_x_mm, hy = m.y + config_.camera_y_mm;
  const double c = std::cos(heading_), sn = std::sin(heading_);
  f.x = c * hx - sn * hy;
  f.y = sn * hx + c * hy;
  f.yaw = std::remainder(m.yaw + heading_, 2 * M_PI);
  f.r[0] = c * c * sx * sx + sn * sn * sy * sy;
  f.r[1] = sn * sn * sx * sx + c * c * sy * sy;
  return f;
}

void RelativePoseTracker::init(Track& track, double time_s, const Measurement& m) const {
  // The rate is unknown at first: priors of 1 m/s (one standard deviation), above what the
  // vehicle reaches, and for yaw 1 rad/s, or with a heading the rate of the stabilised yaw,
  // which is still (marker fixed): its prior is what heading_yaw_accel gives in a second.
  track.x.init(m.x, m.r[0], 1000.0 * 1000.0);
  track.y.init(m.y, m.r[1], 1000.0 * 1000.0);
  track.z.init(m.z, m.r[2], 1000.0 * 1000.0);
  const double yaw_rate_sd = has_heading_ ? config_.heading_yaw_accel_rad_s2 * 1.0 : 1.0;
  track.yaw.init(m.yaw, m.r[3], yaw_rate_sd * yaw_rate_sd);
  track.time_s = time_s;
  track.updates = 1;
}

void RelativePoseTracker::predict(Track& track, double time_s) const {
  const double dt = std::max(0.0, time_s - track.time_s);
  const double q = config_.accel_mm_s2 * config_.accel_mm_s2;
  const double ya = has_heading_ ? config_.heading_yaw_accel_rad_s2 : config_.yaw_accel_rad_s2;
  track.x.predict(dt, q);
  track.y.predict(dt, q);
  track.z.predict(dt, q);
  track.yaw.predict(dt, ya * ya);
  track.yaw.p = std::remainder(track.yaw.p, 2 * M_PI);
  track.time_s = time_s;
}

double RelativePoseTracker::chi2(const Track& track, const Measurement& m) const {
  const double nx = m.x - track.x.p;
  const double ny = m.y - track.y.p;
  const double nz = m.z - track.z.p;
  const double nyaw = std::remainder(m.yaw - track.yaw.p, 2 * M_PI);
  return nx * nx / (track.x.a + m.r[0]) + ny * ny / (track.y.a + m.r[1]) +
         nz * nz / (track.z.a + m.r[2]) + nyaw * nyaw / (track.yaw.a + m.r[3]);
}

void RelativePoseTracker::correct(Track& track, const Measurement& m) const {
  track.x.correct(m.x, m.r[0]);
  track.y.correct(m.y, m.r[1]);
  track.z.correct(m.z, m.r[2]);
  // Yaw innovation on the circle.
  track.yaw.correct(track.yaw.p + std::remainder(m.yaw - track.yaw.p, 2 * M_PI), m.r[3]);
  track.yaw.p = std::remainder(track.yaw.p, 2 * M_PI);
  ++track.updates;
}

TrackUpdate RelativePoseTracker::update(double time_s, const RelativePose* measurement,
                                        double tilt_rad, const NavigationReading* navigation) {
  const bool has_heading = navigation && navigation->has_heading;
  if (have_track_ && has_heading != has_heading_) reset();  // the axes changed
  has_heading_ = has_heading;
  heading_ = has_heading ? navigation->heading : 0.0;
  yaw_rate_ = has_heading ? navigation->yaw_rate_radps : 0.0;
  return updateTrack(time_s, measurement, tilt_rad);
}

TrackUpdate RelativePoseTracker::updateTrack(double time_s, const RelativePose* measurement,
                                             double tilt_rad) {
  last_chi2_ = 0;
  if (measurement && config_.max_tilt > 0 && tilt_rad > config_.max_tilt) {
    // Not a pose an upright marker can have from a level vehicle.
    if (have_track_) predict(track_, time_s);
    if (confirmed_ && config_.tilted_position_only) {
      Measurement m = toFilterAxes(*measurement);
      const double k2 = config_.tilted_sigma_scale * config_.tilted_sigma_scale;
      for (double& r : m.r) r *= k2;
      const double nx = m.x - track_.x.p, ny = m.y - track_.y.p, nz = m.z - track_.z.p;
      last_chi2_ = nx * nx / (track_.x.a + m.r[0]) + ny * ny / (track_.y.a + m.r[1]) +
                   nz * nz / (track_.z.a + m.r[2]);
      if (last_chi2_ <= config_.position_gate_chi2) {
        track_.x.correct(m.x, m.r[0]);
        track_.y.correct(m.y, m.r[1]);
        track_.z.correct(m.z, m.r[2]);
        return TrackUpdate::kPosition;
      }
    }
    if (confirmed_) return TrackUpdate::kRejected;
    return have_track_ ? TrackUpdate::kTentative : TrackUpdate::kNone;
  }
  if (!measurement) {
    if (!have_track_) return TrackUpdate::kNone;
    predict(track_, time_s);
    if (!confirmed_) {
      // A tentative track needs consecutive consistent measurements.
      have_track_ = false;
      return TrackUpdate::kNone;
    }
    return TrackUpdate::kCoasting;
  }
  const Measurement m = toFilterAxes(*measurement);
  if (!have_track_) {
    init(track_, time_s, m);
    have_track_ = true;
    confirmed_ = config_.confirm_updates <= 1;
    have_rival_ = false;
    return confirmed_ ? TrackUpdate::kAccepted : TrackUpdate::kTentative;
  }
  predict(track_, time_s);
  last_chi2_ = chi2(track_, m);
  if (last_chi2_ <= config_.gate_chi2) {
    correct(track_, m);
    have_rival_ = false;
    if (!confirmed_) {
      confirmed_ = track_.updates >= config_.confirm_updates;
      return confirmed_ ? TrackUpdate::kAccepted : TrackUpdate::kTentative;
    }
    return TrackUpdate::kAccepted;
  }
  if (!confirmed_) {
    // Inconsistent with the tentative track: start over from this measurement.
    init(track_, time_s, m);
    return TrackUpdate::kTentative;
  }
  // Rejected by the confirmed track: does it agree with the earlier rejected ones?
  if (have_rival_) {
    predict(rival_, time_s);
    if (chi2(rival_, m) <= config_.gate_chi2) {
      correct(rival_, m);
    } else {
      init(rival_, time_s, m);
    }
  } else {
    init(rival_, time_s, m);
    have_rival_ = true;
  }
  if (rival_.updates >= config_.reinit_after_rejects) {
    track_ = rival_;
    have_rival_ = false;
    return TrackUpdate::kReplaced;
  }
  return TrackUpdate::kRejected;
}

// Without a heading, heading_ and yaw_rate_ are 0 and the filter's axes are the vehicle's.
Eigen::Vector2d RelativePoseTracker::toVehicleAxes(double x, double y) const {
  const double c = std::cos(heading_), s = std::sin(heading_);
  return {c * x + s * y, -s * x + c * y};
}

RelativePose RelativePoseTracker::pose() const {
  RelativePose p;
  const Eigen::Vector2d h = toVehicleAxes(track_.x.p, track_.y.p);
  // Back from the vehicle origin to the camera (the lever arm is used only with a heading).
  p.x = h.x() - (has_heading_ ? config_.camera_x_mm : 0.0);
  p.y = h.y() - (has_heading_ ? config_.camera_y_mm : 0.0);
  p.z = track_.z.p;
  p.yaw = std::remainder(track_.yaw.p - heading_, 2 * M_PI);
  p.eps3 = std::sin(p.yaw / 2);
  return p;
}

RelativePoseRate RelativePoseTracker::rate() const {
  // With a heading: the translation rate in vehicle axes (what surge and sway thrust act
  // on) and the relative yaw's rate from the gyro.
  RelativePoseRate r;
  const Eigen::Vector2d v = toVehicleAxes(track_.x.v, track_.y.v);
  r.x = v.x();
  r.y = v.y();
  r.z = track_.z.v;
  r.yaw = track_.yaw.v - yaw_rate_;
  r.eps3 = 0.5 * std::cos(pose().yaw / 2) * r.yaw;
  return r;
}

}  // namespace vdock
