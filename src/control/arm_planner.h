#pragma once
// Docking motion of the arm onto a connector (seed 003): a joint-space move to a
// stand-off on the connector axis, then (after the caller re-detects the connector) a
// straight-line Cartesian insertion along the axis. Both use quintic time scaling,
// stretched until every joint stays within its speed limit, and both are checked
// against the joint limits before they are returned: a target that cannot be reached
// is refused before the arm moves.
//
// Frames: T_base_connector has its origin at the centre of the connector's front face
// and z along its axis into the tank. The tool's z axis is its insertion direction.
// Docked: T_base_tool = T_base_connector * Rz(roll) * Tz(insertion_depth_mm);
// stand-off: T_base_tool = T_base_connector * Rz(roll) * Tz(-standoff_mm), roll one of
// the equivalent slot angles.

#include <string>
#include <vector>

#include "vehicle/aubo_i10.h"

namespace vdock {

struct ArmTrajectorySample {
  double t_s = 0.0;
  JointVector q;
};

struct ArmTrajectory {
  std::vector<ArmTrajectorySample> samples;
  double durationS() const { return samples.empty() ? 0.0 : samples.back().t_s; }
};

struct ArmPlannerOptions {
  double standoff_mm = 100.0;
  double insertion_depth_mm = 30.0;
  double sample_period_s = 0.01;
  double speed_fraction = 0.8;  // of each joint's speed limit
  double joint_margin = 0.02;   // rad kept from the joint limits
  // Largest joint change between samples of the Cartesian path; more means the path
  // crosses a singularity or leaves the chosen IK branch.
  double max_joint_step = 0.05;
  double min_duration_s = 0.5;
  // Rotations about the connector axis that dock equally (the slot symmetry), rad.
  std::vector<double> equivalent_rolls = {0.0};
};

enum class PlanStatus {
  kOk,
  kStartOutsideLimits,   // the current joint set is already outside the joint limits
  kUnreachableStandoff,  // no IK solution within limits at the stand-off
  kUnreachableDock,      // no IK solution within limits at the docked pose
  kInsertionBlocked,     // the straight insertion leaves the limits or its IK branch
};

struct ArmPlan {
  PlanStatus status = PlanStatus::kOk;
  std::string message;  // why, when status != kOk
  ArmTrajectory trajectory;
  bool ok() const { return status == PlanStatus::kOk; }
};

// The tool poses of the approach and of the end of insertion, for one roll.
Eigen::Isometry3d standoffToolPose(const Eigen::Isometry3d& T_base_connector, double roll,
                                   const ArmPlannerOptions& options);
Eigen::Isometry3d dockedToolPose(const Eigen::Isometry3d& T_base_connector, double roll,
                                 const ArmPlannerOptions& options);

// Joint-space move from q_now to the stand-off. Chooses the roll and IK branch that
// reach the stand-off soonest among those from which the straight insertion to the
// docked pose is also feasible.
ArmPlan planApproach(const ArmModel& arm, const JointVector& q_now,
                     const Eigen::Isometry3d& T_base_connector,
                     const ArmPlannerOptions& options = {});

// Straight-line insertion from the tool pose at q_start to the docked pose of the
// (re-detected) connector, with the roll nearest to the current tool roll.
ArmPlan planInsertion(const ArmModel& arm, const JointVector& q_start,
                      const Eigen::Isometry3d& T_base_connector,
                      const ArmPlannerOptions& options = {});

struct TrajectoryCheck {
  bool within_limits = true;
  double max_speed_ratio = 0.0;  // max over samples and joints of |dq/dt| / speed limit
};

// Finite-difference check of a trajectory against the arm's limits.
TrajectoryCheck checkTrajectory(const ArmModel& arm, const ArmTrajectory& trajectory);

}  // namespace vdock
