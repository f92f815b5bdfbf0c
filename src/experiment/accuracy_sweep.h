#pragma once
// The accuracy sweep of issue 3: renders the seed marker (with an AprilTag on its box
// face) over turbidity x lighting x LEDs x seeded poses and runs every method on the
// same renders; only this sweep compares estimates with the truth, the estimators see
// the images and the calibration/marker files' contents only.
//
// Methods: "rmga" (refinement on), "rmga_norefine", "blobs", "apriltag".
// RM-GA protocol per pose: a cold start (reset) then `tracking_frames` further frames
// of the same pose with fresh noise, each with `generations` generations; the row
// reports the last frame (cold start only when tracking_frames = 0).
// Detection counts only when the estimator reports a pose within 20 mm of the truth.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "estimate/pose_estimate.h"

namespace vdock::experiment {

struct AccuracySweepOptions {
  std::vector<double> ftu = {0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60};
  std::vector<double> lux = {1280.0, 80.0};  // "day", "night"
  std::vector<bool> leds = {true, false};
  // LED currents (mA, by colour name) with the LEDs on, chosen for the light as an
  // operator (and seed 002) would: by day (lux >= 500) all at the maximum, so that the
  // LEDs outshine the daylit veil; by night (and in the dark) seed 002's red 7, green
  // 11, blue 2 mA, which at 16 mA would bloom and merge their halos over the dark water.
  std::vector<std::pair<std::string, double>> led_current_ma_day = {
      {"red", 16.0}, {"green", 16.0}, {"blue", 16.0}};
  std::vector<std::pair<std::string, double>> led_current_ma_night = {
      {"red", 7.0}, {"green", 11.0}, {"blue", 2.0}};
  int poses = 20;  // per condition, the same seeded poses in every condition
  double distance_min_mm = 400, distance_max_mm = 900;
  double lateral_mm = 100;  // x (horizontal) uniform in +-lateral_mm
  double vertical_mm = 50;  // y uniform in +-vertical_mm
  double tilt_deg = 25;     // yaw and pitch uniform in +-tilt_deg
  double roll_deg = 10;     // about the optical axis
  int generations = 9;
  int tracking_frames = 2;
  int tag_id = 0;
  double tag_size_mm = 50.0;
  double detection_limit_mm = 20.0;
  uint64_t seed = 1;
  bool verify = false;  // the RM-GA's verification stage (pose_verification.h)
};

struct AccuracyRow {  // one frame and method
  std::string method, lighting;
  std::string set, frame_id;  // image sets only (runAccuracyOnImages)
  double ftu = 0, lux = 0;
  bool leds = false;
  int pose_index = 0;
  Eigen::Isometry3d T_left_marker_truth, T_left_marker_estimate;
  bool reported = false;  // the estimator said "detected"
  double position_error_mm = 0, rotation_error_deg = 0;
  bool detected = false;  // reported and within the detection limit
  double fitness = 0, time_ms = 0;
  std::string reason;  // why the estimator did not report the pose (empty when it did)
  // The estimator's 1-sigma uncertainty of a reported pose (NaN when it gives none).
  double position_sigma_mm = std::numeric_limits<double>::quiet_NaN();
  double rotation_sigma_deg = std::numeric_limits<double>::quiet_NaN();
};

struct AccuracySummaryRow {
  std::string method, lighting;
  double ftu = 0;
  bool leds = false;
  int frames = 0;
  double detection_rate = 0;  // reported and within the detection limit, over all frames
  // Reported but off by the detection limit or more, over all frames.
  double false_detection_rate = 0;
  // Of the reported frames with an uncertainty: position and rotation error both within
  // 3 sigma (NaN when none).
  double within_3_sigma_rate = std::numeric_limits<double>::quiet_NaN();
  // Over the detected frames (NaN when none).
  double position_error_mm_median = 0, position_error_mm_p95 = 0;
  double rotation_error_deg_median = 0, rotation_error_deg_p95 = 0;
};

// The q-quantile (0..1) of v, linearly interpolated between order statistics; NaN when
// v is empty.
double quantile(std::vector<double> v, double q);

std::string lightingName(double lux);  // "day" (>= 500 lx), "night" (> 0), "dark"

// The row fields that come from an estimate scored against the truth: the poses, the
// errors, reported / detected (within detection_limit_mm), fitness, time, reason and sigmas.
void scoreEstimate(const PoseEstimate& e, const Eigen::Isometry3d& T_truth,
                   double detection_limit_mm, AccuracyRow* row);

// The seeded poses of the sweep (T_left_marker).
std::vector<Eigen::Isometry3d> sweepPoses(const AccuracySweepOptions& o);

// The sweep's trials are its conditions, c = (ftu index * lux count + lux index) * leds
// count + leds index; every frame's noise seed and the estimators' reset depend on c and
// the pose only, so any subset of conditions gives the rows the whole sweep gives them.
int accuracyConditionCount(const AccuracySweepOptions& o);

// Runs the sweep (or only `conditions`, ascending, when given); progress(done, total, line)
// and then condition(c, its rows) (optional) after each condition. Returns all rows in
// condition order.
std::vector<AccuracyRow> runAccuracySweep(
    const AccuracySweepOptions& o,
    const std::function<void(int, int, const std::string&)>& progress = {},
    const std::vector<int>* conditions = nullptr,
    const std::function<void(int, const std::vector<AccuracyRow>&)>& condition = {});

// A row as JSON (every field; numbers exact, NaN as "nan": experiment/shard.h) and back
// (throws InputError naming the field).
nlohmann::json accuracyRowJson(const AccuracyRow& row);
AccuracyRow accuracyRowFromJson(const nlohmann::json& j);

// Groups by method, ftu, lighting and LEDs; `filter` (optional) keeps rows.
std::vector<AccuracySummaryRow> summarise(
    const std::vector<AccuracyRow>& rows,
    const std::function<bool(const AccuracyRow&)>& filter = {});

}  // namespace vdock::experiment
