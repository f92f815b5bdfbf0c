#pragma once
// A track of the relative pose (x, y, z in mm, yaw in rad; relative_pose.h axes) between the
// estimator and the docking controller (ours; the seeds feed the raw estimate to the P
// controller). Input: the estimator's relative poses with their times, optionally the
// vehicle's heading and yaw rate; output: the filtered pose and rate, and per measurement
// whether it was taken, rejected or started a new track. Method: a constant-velocity Kalman
// filter [Kalman1960] with range-dependent measurement noise, a chi-square innovation gate,
// confirmation after confirm_updates consistent measurements, a rival track after
// reinit_after_rejects, heading-stabilised axes with a heading sensor, an optional tilt test.
// It never sees ground truth. Details: docs/docking.md, "relative_pose_tracker.h".

#include <Eigen/Core>

#include "control/relative_pose.h"
#include "control/seed_p_controller.h"
#include "vehicle/navigation_sensors.h"

namespace vdock {

struct RelativePoseTrackerConfig {
  bool enabled = false;
  double reference_range_mm = 600;
  // Measurement standard deviations at reference_range_mm (x as range^2, y, z, yaw as range;
  // mm, rad), > 0. Why these defaults: docs/docking.md,
  // "control/relative_pose_tracker.h".
  double sigma_x_mm = 10;
  double sigma_y_mm = 5;
  double sigma_z_mm = 5;
  double sigma_yaw = 6.0 * M_PI / 180.0;  // rad
  // White-acceleration process noise (standard deviation of the acceleration).
  double accel_mm_s2 = 1000;
  double yaw_accel_rad_s2 = 3.0;  // without a heading: the vehicle's yaw acceleration
  double heading_yaw_accel_rad_s2 = 1.0 * M_PI / 180.0;  // with one: drift, bias changes
  // The left camera's horizontal position on the vehicle (vehicle axes, mm), from the
  // scenario's camera mounting (for the heading-stabilised filter).
  double camera_x_mm = 0;
  double camera_y_mm = 0;
  double gate_chi2 = 18.5;
  int confirm_updates = 3;
  int reinit_after_rejects = 4;
  double max_tilt = 0;                // rad; 0 = no tilt test
  bool tilted_position_only = false;  // take a tilted measurement's position, not its yaw
  double tilted_sigma_scale = 2.0;
  double position_gate_chi2 = 16.3;
};

enum class TrackUpdate {
  kNone,       // no track (nothing detected yet, or reset)
  kTentative,  // measurement taken into a track that is not yet confirmed
  kAccepted,   // confirmed track updated with the measurement
  kRejected,   // confirmed track; measurement rejected (gate or tilt), coasting
  kCoasting,   // confirmed track; no measurement this period
  kReplaced,   // the confirmed track was replaced by a consistent rival
  kPosition,   // confirmed track updated with a tilted measurement's position only
};

const char* trackUpdateName(TrackUpdate update);

class RelativePoseTracker {
 public:
  explicit RelativePoseTracker(const RelativePoseTrackerConfig& config);

  // One period. measurement == nullptr: no detection this period. Times non-decreasing.
  // navigation: its heading and yaw rate are used when has_heading (see above).
  TrackUpdate update(double time_s, const RelativePose* measurement, double tilt_rad,
                     const NavigationReading* navigation = nullptr);

  bool confirmed() const { return confirmed_; }
  // Filtered pose and rate at the last update time (eps3 = sin(yaw / 2)).
  RelativePose pose() const;
  RelativePoseRate rate() const;
  // Squared Mahalanobis distance of the last measurement's innovation (0 if none).
  double lastInnovationChi2() const { return last_chi2_; }

  void reset();

 private:
  // Constant-velocity filter of one axis: state (p, v), covariance [[a, b], [b, c]].
  struct Axis {
    double p = 0, v = 0;
    double a = 0, b = 0, c = 0;
    void init(double z, double r, double rate_variance);
    void predict(double dt, double q);
    double innovation(double z) const { return z - p; }
    void correct(double z, double r);
  };
  struct Track {
    Axis x, y, z, yaw;
    double time_s = 0;
    int updates = 0;
  };
  // A measurement in the filter's axes with its variances.
  struct Measurement {
    double x = 0, y = 0, z = 0, yaw = 0;
    double r[4] = {0, 0, 0, 0};
  };
  Measurement toFilterAxes(const RelativePose& m) const;
  void init(Track& track, double time_s, const Measurement& m) const;
  void predict(Track& track, double time_s) const;
  double chi2(const Track& track, const Measurement& m) const;
  void correct(Track& track, const Measurement& m) const;
  TrackUpdate updateTrack(double time_s, const RelativePose* measurement, double tilt_rad);
  Eigen::Vector2d toVehicleAxes(double x, double y) const;

  RelativePoseTrackerConfig config_;
  bool have_track_ = false;
  bool confirmed_ = false;
  Track track_;
  bool have_rival_ = false;
  Track rival_;
  double last_chi2_ = 0;
  double heading_ = 0;   // rad, latest heading (0 without a sensor)
  double yaw_rate_ = 0;  // rad/s, latest gyro rate
  bool has_heading_ = false;
};

}  // namespace vdock
