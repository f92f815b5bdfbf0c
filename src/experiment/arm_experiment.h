#pragma once
// The arm-docking experiments of issue 5 (vdock experiment arm-position, arm-pose,
// arm-time, arm-range): closed-loop docking trials (arm_docking_trial.h) at the
// platform poses of seed 003's Tables A1-A3, or swept out to +-20 cm and +-15 deg, for
// each detector, scored and written as results.csv, summary.json and gnuplot figures
// like the seed's Figs. 8-11.
//
// The rig, built once per run:
//  - the true flange mounts from an arm file (data/seed003/arm.json);
//  - the start joint set ("origin", seed 003 sec. 3.3): the tool on the axis of the
//    nominal pose (the table's first row, the same pose in A1-A3), its tip
//    start_distance_mm before the face, so that the connector is near the image centre;
//  - T_flange_camera calibrated by a simulated hand-eye session at the start joint set
//    (simulated_hand_eye.h), or given;
//  - the D435i colour camera at 640x480 (reference.md) with aligned depth, seed 003's
//    connector, lighting level 1 ("general lighting").
// Each trial renders with its own seed (the same for every detector, so detectors see
// the same frames).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/arm_docking_trial.h"
#include "experiment/seed003_table.h"
#include "experiment/simulated_hand_eye.h"

namespace vdock::experiment {

struct ArmRigOptions {
  double start_distance_mm = 300.0;
  double light_level = 1.0;
  double tank_face_offset_mm = 30.0;
  bool calibrate_hand_eye = true;  // else use given_T_flange_camera
  Eigen::Isometry3d given_T_flange_camera = Eigen::Isometry3d::Identity();
  SimulatedHandEyeOptions hand_eye;
  uint64_t seed = 1;
};

struct ArmRig {
  ArmDockingWorld world;  // T_base_connector is set per trial
  ArmDockingKnowledge knowledge;
  JointVector q_start = JointVector::Zero();
  SimulatedHandEye hand_eye;  // when calibrated
  Eigen::Isometry3d T_base_connector_nominal = Eigen::Isometry3d::Identity();
};

// Throws InputError (source "arm") when the start joint set cannot be reached or the
// hand-eye calibration fails.
ArmRig makeArmRig(const ArmModel& arm_true, const Eigen::Isometry3d& T_base_connector_nominal,
                  const ArmRigOptions& options);

// One platform pose to dock onto.
struct ArmTrialSpec {
  std::string label;  // "A1-3", "x+50"
  int no = 0;         // table row number or sweep index
  Eigen::Isometry3d T_base_connector = Eigen::Isometry3d::Identity();
  std::string axis;     // sweep axis (x, y, z, rx, ry, rz), empty for table rows
  double offset = 0.0;  // sweep offset (mm or deg)
};

struct ArmTrialRow {
  ArmTrialSpec spec;
  std::string detector;
  ArmDockingResult result;
};

std::vector<ArmTrialSpec> tableTrials(const std::vector<SeedDockingRow>& rows,
                                      const std::string& table_name);

// One axis at a time from the nominal pose: x, y, z (base frame) in steps of
// translation_step_mm out to +-max_translation_mm, and rx, ry, rz (added to the RPY
// angles, as the tables vary them) in steps of rotation_step_deg out to +-max_rotation_deg.
std::vector<ArmTrialSpec> rangeTrials(const Eigen::Isometry3d& T_base_connector_nominal,
                                      double max_translation_mm, double translation_step_mm,
                                      double max_rotation_deg, double rotation_step_deg);

using ArmTrialProgress = std::function<void(const ArmTrialRow& row, int done, int total)>;

// frames_dir, when not empty: each trial's frames as <label>_<detector>_start_colour.png ...
// The trials of a sharded run are the specs: spec i renders and moves with seeds of
// (seed, i) alone, so `trials` (indices into specs, ascending; optional) runs only those and
// gives them the rows the whole run gives them.
std::vector<ArmTrialRow> runArmTrials(const ArmRig& rig, const std::vector<ArmTrialSpec>& specs,
                                      const std::vector<std::string>& detectors, uint64_t seed,
                                      const ArmTrialProgress& progress = {},
                                      const std::filesystem::path& frames_dir = {},
                                      const std::vector<int>* trials = nullptr);

// A row's detector and result as JSON (numbers exact: experiment/shard.h), and back with
// its spec; throws InputError naming the field.
nlohmann::json armTrialRowJson(const ArmTrialRow& row);
ArmTrialRow armTrialRowFromJson(const nlohmann::json& j, const ArmTrialSpec& spec);

// results.csv: a row per trial and detector. The estimate's RPY columns show its
// slot-symmetric equivalent nearest the truth (symmetry_deg: the connector's).
std::string armResultsCsv(const std::vector<ArmTrialRow>& rows, double symmetry_deg);

// {"<detector>": {"trials", "docked", "position_error_mm_mean", "attitude_error_deg_mean",
//  "dock_time_s_mean", ...}, ...}: errors over trials with an estimate (final estimate),
// dock time over docked trials; null where there is nothing to average.
nlohmann::json armDetectorSummary(const std::vector<ArmTrialRow>& rows,
                                  const std::vector<std::string>& detectors);

// The same figures for the seed's methods from its table (opencv, yolov8): errors of the
// recovered poses where the table gives them, dock times where it gives them.
nlohmann::json seedTableSummary(const std::vector<SeedDockingRow>& rows);

// The success range of a sweep per axis: the contiguous offsets around 0 that docked,
// {"x": {"min": -150, "max": 175, "unit": "mm", "docked": n, "trials": m}, ...} per detector.
nlohmann::json armRangeSummary(const std::vector<ArmTrialRow>& rows,
                               const std::vector<std::string>& detectors);

// Figures (gnuplot PNG, with their data and .gp scripts in `out`):
//  position: fig8_spatial.png (true and estimated positions), fig9_position_error.png
//  pose:     fig10_pose_error.png (position and attitude error per trial)
//  time:     fig11_dock_time.png (dock time per trial, failures marked)
//  range:    range_success.png (docked against offset per axis), range_error.png
// The seed's values are drawn beside ours where its table gives them.
enum class ArmFigureKind { kPosition, kPose, kTime, kRange };
void writeArmFigures(const std::filesystem::path& out, ArmFigureKind kind,
                     const std::vector<ArmTrialRow>& rows,
                     const std::vector<std::string>& detectors,
                     const std::vector<SeedDockingRow>& seed_rows);

}  // namespace vdock::experiment
