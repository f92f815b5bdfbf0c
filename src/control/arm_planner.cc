#include "control/arm_planner.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "control/quintic_time_scaling.h"
#include "geometry/se3.h"
#include "vehicle/aubo_i10_inverse_kinematics.h"
#include "vehicle/damped_least_squares_ik.h"

namespace vdock {
namespace {

Eigen::Isometry3d rollAndOffset(double roll, double z_mm) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << 0.0, 0.0, z_mm;
  return T;
}

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double s) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(s, qb).toRotationMatrix();
  T.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return T;
}

std::string jointsText(const JointVector& q) {
  std::ostringstream out;
  out.precision(3);
  out << "[" << q.transpose() << "]";
  return out.str();
}

// One IK step along a path: DLS from the previous joint set, then the checks.
bool trackPose(const ArmModel& arm, const Eigen::Isometry3d& T_base_tool,
               const ArmPlannerOptions& options, JointVector* q, std::string* why) {
  const JointVector q_prev = *q;
  const Eigen::Isometry3d T_base_flange = T_base_tool * arm.T_flange_tool.inverse();
  refineInverseKinematics(arm.dh, T_base_flange, q);
  const auto e = flangePoseError(arm.dh, T_base_flange, *q);
  if (e.head<3>().norm() > 1e-6 || e.tail<3>().norm() > 1e-8) {
    *why = "the path passes a singularity (IK did not converge)";
    return false;
  }
  if ((*q - q_prev).cwiseAbs().maxCoeff() > options.max_joint_step) {
    *why = "the path leaves its IK branch (joint step over " +
           std::to_string(options.max_joint_step) + " rad)";
    return false;
  }
  if (!arm.withinLimits(*q, options.joint_margin)) {
    *why = "the path reaches a joint limit at " + jointsText(*q);
    return false;
  }
  return true;
}

// The straight line from T_start to T_goal (tool poses), starting at q_start. First a
// geometric pass (fine steps in s) for the path rate dq/ds, which sets the duration;
// then the timed samples, re-stretched if finite differences still exceed the speeds.
bool planLine(const ArmModel& arm, const JointVector& q_start, const Eigen::Isometry3d& T_start,
              const Eigen::Isometry3d& T_goal, const ArmPlannerOptions& options,
              ArmTrajectory* trajectory, std::string* why) {
  const double length = (T_goal.translation() - T_start.translation()).norm();
  const double angle = rotationAngleBetween(T_start, T_goal);
  const int nodes = std::max(10, static_cast<int>(std::ceil(std::max(length / 1.0, angle / 0.01))));
  JointVector q = q_start;
  JointVector rate = JointVector::Zero();
  for (int k = 1; k <= nodes; ++k) {
    const JointVector q_prev = q;
    if (!trackPose(arm, interpolatePose(T_start, T_goal, double(k) / nodes), options, &q, why))
      return false;
    rate = rate.cwiseMax((q - q_prev).cwiseAbs() * nodes);
  }
  if (trajectory == nullptr) return true;

  double duration = options.min_duration_s;
  for (int i = 0; i < 6; ++i)
    duration = std::max(duration, QuinticTimeScaling::durationFor(
                                      rate[i], options.speed_fraction * arm.max_speed[i]));
  for (int attempt = 0; attempt < 5; ++attempt) {
    const QuinticTimeScaling timing{duration};
    const int steps = static_cast<int>(std::ceil(duration / options.sample_period_s));
    trajectory->samples.clear();
    q = q_start;
    for (int k = 0; k <= steps; ++k) {
      const double t = std::min(duration, k * options.sample_period_s);
      if (k > 0 && !trackPose(arm, interpolatePose(T_start, T_goal, timing.s(t)), options, &q, why))
        return false;
      trajectory->samples.push_back({t, q});
    }
    const TrajectoryCheck check = checkTrajectory(arm, *trajectory);
    if (check.max_speed_ratio <= 1.0) return true;
    duration *= check.max_speed_ratio * 1.02;
  }
  *why = "could not time the insertion within the joint speeds";
  return false;
}

ArmTrajectory jointMove(const ArmModel& arm, const JointVector& q0, const JointVector& q1,
                        const ArmPlannerOptions& options) {
  double duration = options.min_duration_s;
  for (int i = 0; i < 6; ++i)
    duration =
        std::max(duration, QuinticTimeScaling::durationFor(
                               std::abs(q1[i] - q0[i]), options.speed_fraction * arm.max_speed[i]));
  const QuinticTimeScaling timing{duration};
  const int steps = static_cast<int>(std::ceil(duration / options.sample_period_s));
  ArmTrajectory trajectory;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(duration, k * options.sample_period_s);
    trajectory.samples.push_back({t, q0 + timing.s(t) * (q1 - q0)});
  }
  return trajectory;
}

std::vector<JointVector> toolIk(const ArmModel& arm, const Eigen::Isometry3d& T_base_tool,
                                double margin) {
  std::vector<JointVector> solutions, kept;
  solveAuboI10InverseKinematics(arm, T_base_tool * arm.T_flange_tool.inverse(), &solutions);
  for (const auto& q : solutions)
    if (arm.withinLimits(q, margin)) kept.push_back(q);
  return kept;
}

}  // namespace

Eigen::Isometry3d standoffToolPose(const Eigen::Isometry3d& T_base_connector, double roll,
                                   const ArmPlannerOptions& options) {
  return T_base_connector * rollAndOffset(roll, -options.standoff_mm);
}

Eigen::Isometry3d dockedToolPose(const Eigen::Isometry3d& T_base_connector, double roll,
                                 const ArmPlannerOptions& options) {
  return T_base_connector * rollAndOffset(roll, options.insertion_depth_mm);
}

ArmPlan planApproach(const ArmModel& arm, const JointVector& q_now,
                     const Eigen::Isometry3d& T_base_connector, const ArmPlannerOptions& options) {
  ArmPlan plan;
  if (!arm.withinLimits(q_now)) {
    plan.status = PlanStatus::kStartOutsideLimits;
    plan.message = "the current joint set " + jointsText(q_now) + " is outside the joint limits";
    return plan;
  }
  struct Candidate {
    double time_s;
    JointVector q;
    double roll;
  };
  std::vector<Candidate> candidates;
  bool dock_reachable = false;
  for (double roll : options.equivalent_rolls) {
    if (!toolIk(arm, dockedToolPose(T_base_connector, roll, options), options.joint_margin).empty())
      dock_reachable = true;
    for (const auto& q :
         toolIk(arm, standoffToolPose(T_base_connector, roll, options), options.joint_margin)) {
      const double t = ((q - q_now).cwiseAbs().cwiseQuotient(arm.max_speed)).maxCoeff();
      candidates.push_back({t, q, roll});
    }
  }
  const Eigen::Vector3d p = T_base_connector.translation();
  std::ostringstream where;
  where << "connector at (" << p.x() << ", " << p.y() << ", " << p.z() << ") mm";
  if (candidates.empty()) {
    plan.status = PlanStatus::kUnreachableStandoff;
    plan.message = "no joint set within limits reaches the stand-off of the " + where.str();
    return plan;
  }
  if (!dock_reachable) {
    plan.status = PlanStatus::kUnreachableDock;
    plan.message = "no joint set within limits reaches the docked pose of the " + where.str();
    return plan;
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.time_s < b.time_s; });
  std::string why;
  for (const auto& c : candidates) {
    if (!planLine(arm, c.q, standoffToolPose(T_base_connector, c.roll, options),
                  dockedToolPose(T_base_connector, c.roll, options), options, nullptr, &why))
      continue;
    plan.trajectory = jointMove(arm, q_now, c.q, options);
    return plan;
  }
  plan.status = PlanStatus::kInsertionBlocked;
  plan.message =
      "no stand-off joint set allows a straight insertion into the " + where.str() + ": " + why;
  return plan;
}

ArmPlan planInsertion(const ArmModel& arm, const JointVector& q_start,
                      const Eigen::Isometry3d& T_base_connector, const ArmPlannerOptions& options) {
  ArmPlan plan;
  const Eigen::Isometry3d T_start = forwardKinematics(arm.dh, q_start) * arm.T_flange_tool;
  double best_roll = options.equivalent_rolls.empty() ? 0.0 : options.equivalent_rolls.front();
  double best_angle = 1e9;
  for (double roll : options.equivalent_rolls) {
    const double a = rotationAngleBetween(T_start, dockedToolPose(T_base_connector, roll, options));
    if (a < best_angle) {
      best_angle = a;
      best_roll = roll;
    }
  }
  const Eigen::Isometry3d T_goal = dockedToolPose(T_base_connector, best_roll, options);
  if (toolIk(arm, T_goal, options.joint_margin).empty()) {
    plan.status = PlanStatus::kUnreachableDock;
    plan.message = "no joint set within limits reaches the docked pose";
    return plan;
  }
  std::string why;
  if (!planLine(arm, q_start, T_start, T_goal, options, &plan.trajectory, &why)) {
    plan.trajectory.samples.clear();
    plan.status = PlanStatus::kInsertionBlocked;
    plan.message = "straight insertion refused: " + why;
  }
  return plan;
}

TrajectoryCheck checkTrajectory(const ArmModel& arm, const ArmTrajectory& trajectory) {
  TrajectoryCheck check;
  const auto& s = trajectory.samples;
  for (size_t k = 0; k < s.size(); ++k) {
    if (!arm.withinLimits(s[k].q)) check.within_limits = false;
    if (k == 0) continue;
    const double dt = s[k].t_s - s[k - 1].t_s;
    if (dt <= 0.0) continue;
    const JointVector v = (s[k].q - s[k - 1].q).cwiseAbs() / dt;
    check.max_speed_ratio =
        std::max(check.max_speed_ratio, v.cwiseQuotient(arm.max_speed).maxCoeff());
  }
  return check;
}

}  // namespace vdock
