#pragma once
// One closed-loop docking of the Aubo-i10 onto the refuelling connector in simulation (seed
// 003, [Seed003]): at the start joints render RGB-D, detect (any ConnectorDetectorFn) and
// estimate T_camera_connector, carry it to the base with FK(q) and the calibrated
// T_flange_camera; plan and run the joint move to a stand-off on the connector axis
// (control/arm_planner.h; a refused target ends the trial before the arm moves); look again
// (the first estimate kept if not found); insert along the axis; judge from the TRUE tool
// and connector poses against DockingTolerances. Only the simulator and the judge read the
// truth; perception and planning see ArmDockingKnowledge, frames and joint readings. Dock
// time = trajectory times + measured perception time. In full: docs/arm_design_notes.md.

#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "control/arm_planner.h"
#include "estimate/connector_pose.h"
#include "experiment/connector_detectors.h"
#include "sim/rgbd_renderer.h"
#include "target/connector_model.h"
#include "vehicle/aubo_i10.h"

namespace vdock::experiment {

// Success at the end of insertion, measured in the true connector frame on the true
// tool pose T_connector_tool (tool z = its insertion direction, x = its first lug).
// dockingTolerancesFor derives them from the connector model: no point of the mating
// face (radius up to the outer radius R) may be displaced from its docked place by
// more than half a slot width w/2 by any one error component, so that each lug lands
// in its chamfered slot mouth:
//   lateral offset (x, y of the tool tip)       <= w / 2               (2.5 mm)
//   tilt (angle between tool z and axis z)      <= atan(w / 2 / R)     (4.76 deg)
//   slot angle (roll about z, mod the symmetry) <= atan(w / 2 / R)     (4.76 deg)
//   axial (z of the tip - insertion depth)      <= slot depth / 2      (5 mm)
// (seed connector: w = 5, R = 30, slot depth 10 mm).
struct DockingTolerances {
  double lateral_mm = 2.5;
  double tilt_deg = 4.76;
  double slot_angle_deg = 4.76;
  double axial_mm = 5.0;
};
DockingTolerances dockingTolerancesFor(const ConnectorModel& model);

// What the docking controller knows: calibrated models and settings, no truth.
struct ArmDockingKnowledge {
  ArmModel arm;          // nominal kinematics, tool drawing, calibrated T_flange_camera
  PinholeCamera camera;  // colour intrinsics; depth is aligned to colour
  ConnectorModel connector;
  ArmPlannerOptions planner;  // see makeArmDockingKnowledge
  ConnectorPoseOptions pose;
  double approach_tool_speed_mm_s = 100.0;  // peak tool speed to the stand-off
  double insertion_tool_speed_mm_s = 50.0;  // peak tool speed of the insertion
};

// Knowledge with the planner set for the connector: stand-off 100 mm, insertion to the
// slot depth (the lugs bottom in the slots), equivalent rolls k * slot symmetry.
ArmDockingKnowledge makeArmDockingKnowledge(const ArmModel& arm_calibrated,
                                            const PinholeCamera& camera,
                                            const ConnectorModel& connector);

// The simulated world (the truth).
struct ArmDockingWorld {
  ArmModel arm;  // the true flange mounts (camera and tool)
  RgbdSensorModel sensor;
  ConnectorScene scene;  // connector, tank face, textures; its T_camera_connector is set per frame
  Eigen::Isometry3d T_base_connector = Eigen::Isometry3d::Identity();  // the platform pose
  Lighting lighting;
  double joint_repeatability_rad = 1.5e-5;  // sigma per joint where the arm stops (~0.03 mm)
};

// One look at the connector.
struct ConnectorSighting {
  bool found = false;
  std::string failure;  // why not, when !found
  Eigen::Isometry3d T_camera_connector = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_base_connector = Eigen::Isometry3d::Identity();
  bool depth_used = false;
  double detection_ms = 0.0;
  double perception_ms = 0.0;      // detection + pose, wall clock
  double perception_cpu_ms = 0.0;  // the same, CPU time of the process (all threads)
};

// Perception from one RGB-D frame and the arm's joint reading q (knowledge only).
ConnectorSighting sightConnector(const ArmDockingKnowledge& knowledge,
                                 const ConnectorDetectorFn& detector, const cv::Mat& color,
                                 const cv::Mat& depth, const JointVector& q_reading);

enum class DockingOutcome {
  kDocked,
  kNotDetected,       // no connector at the start
  kApproachRefused,   // the planner refused the stand-off (the arm did not move)
  kInsertionRefused,  // the planner refused the insertion at the stand-off
  kLimitViolated,     // a planned trajectory left the joint limits or speeds
  kOutOfTolerance,    // inserted, but outside the tolerances
};
const char* outcomeName(DockingOutcome outcome);

struct ArmDockingResult {
  DockingOutcome outcome = DockingOutcome::kNotDetected;
  bool docked() const { return outcome == DockingOutcome::kDocked; }
  std::string failure;  // one line: why it did not dock (empty when docked)

  bool arm_moved = false;
  bool redetected = false;  // found again at the stand-off
  // Estimates (base frame) at the start and the final one (at the stand-off when
  // redetected), and their errors against the truth (attitude up to the slot symmetry).
  Eigen::Isometry3d T_base_connector_truth = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_base_connector_first = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_base_connector_final = Eigen::Isometry3d::Identity();
  bool estimated = false;  // T_base_connector_final is set
  double first_position_error_mm = NAN, first_attitude_error_deg = NAN;
  double position_error_mm = NAN, attitude_error_deg = NAN;  // of the final estimate
  // The true docking errors at the end of insertion (when inserted).
  double lateral_mm = NAN, tilt_deg = NAN, slot_angle_deg = NAN, axial_mm = NAN;
  // Times.
  double approach_s = 0.0, insertion_s = 0.0;
  double perception_ms = 0.0;  // both sightings, wall clock
  double first_perception_ms = 0.0, standoff_perception_ms = 0.0;
  double first_perception_cpu_ms = 0.0, standoff_perception_cpu_ms = 0.0;  // process CPU
  double dock_time_s = 0.0;  // approach + insertion + perception
  double max_speed_ratio = 0.0;
  JointVector q_start = JointVector::Zero(), q_final = JointVector::Zero();
};

struct ArmDockingTrialOptions {
  DockingTolerances tolerances;
  uint64_t seed = 1;  // render noise of both frames and the arm's stopping error
  // When set, the rendered frames are written there as <frame_prefix>start_colour.png,
  // start_depth.png, standoff_colour.png, standoff_depth.png, with the detection drawn
  // on *_overlay.png.
  std::string frame_prefix;
};

ArmDockingResult runArmDockingTrial(const ArmDockingWorld& world,
                                    const ArmDockingKnowledge& knowledge,
                                    const ConnectorDetectorFn& detector, const JointVector& q_start,
                                    const ArmDockingTrialOptions& options);

// The true docking errors of a tool pose against the connector (tolerance check).
struct DockingErrors {
  double lateral_mm, tilt_deg, slot_angle_deg, axial_mm;
};
DockingErrors dockingErrors(const Eigen::Isometry3d& T_base_tool,
                            const Eigen::Isometry3d& T_base_connector, const ConnectorModel& model,
                            double insertion_depth_mm);

// The start joint set (seed 003's "origin"): the tool on the axis of the nominal
// connector pose, its tip start_distance_mm in front of the face and its x toward the
// first slot. Of the IK solutions, the first (largest joint-limit margin) from which the
// planner accepts the approach to the nominal connector. False when there is none.
bool armStartJoints(const ArmDockingKnowledge& knowledge,
                    const Eigen::Isometry3d& T_base_connector_nominal, double start_distance_mm,
                    JointVector* q_start);

}  // namespace vdock::experiment
