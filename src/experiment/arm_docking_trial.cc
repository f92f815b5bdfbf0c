#include "experiment/arm_docking_trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <time.h>

#include <opencv2/imgcodecs.hpp>

#include "control/quintic_time_scaling.h"
#include "geometry/se3.h"
#include "sim/connector_trials.h"
#include "vehicle/aubo_i10_inverse_kinematics.h"

namespace vdock::experiment {
namespace {

constexpr double kArmTrialRadPerDeg = std::numbers::pi / 180.0;

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

Eigen::Isometry3d toolPose(const ArmModel& arm, const JointVector& q) {
  return forwardKinematics(arm.dh, q) * arm.T_flange_tool;
}

RgbdFrame renderAt(const ArmDockingWorld& world, const JointVector& q_actual, uint64_t seed) {
  ConnectorScene scene = world.scene;
  const Eigen::Isometry3d T_base_camera =
      forwardKinematics(world.arm.dh, q_actual) * world.arm.T_flange_camera;
  scene.T_camera_connector = T_base_camera.inverse() * world.T_base_connector;
  const RgbdRenderer renderer(world.sensor);
  return renderer.render(scene, world.lighting, seed);
}

// Where the arm stops at the end of a trajectory: the last sample within repeatability.
JointVector stopAt(const JointVector& q_end, double sigma, std::mt19937_64* rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  JointVector q = q_end;
  for (int i = 0; i < 6; ++i) q[i] += sigma * g(*rng);
  return q;
}

void recordEstimateErrors(const ArmDockingWorld& world, const Eigen::Isometry3d& T_estimate,
                          double* position_error_mm, double* attitude_error_deg) {
  *position_error_mm = (T_estimate.translation() - world.T_base_connector.translation()).norm();
  *attitude_error_deg =
      connectorAttitudeError(T_estimate, world.T_base_connector, world.scene.connector) /
      kArmTrialRadPerDeg;
}

double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void saveFrame(const std::string& prefix, const std::string& name, const RgbdFrame& frame,
               const ConnectorDetectorFn& detector) {
  if (prefix.empty()) return;
  cv::imwrite(prefix + name + "_colour.png", frame.color);
  cv::imwrite(prefix + name + "_depth.png", frame.depth);
  cv::Mat overlay = frame.color.clone();
  drawConnectorDetection(&overlay, detector(frame.color));
  cv::imwrite(prefix + name + "_overlay.png", overlay);
}

}  // namespace

DockingTolerances dockingTolerancesFor(const ConnectorModel& model) {
  DockingTolerances t;
  const double half_slot = 0.5 * model.slot_width_mm;
  t.lateral_mm = half_slot;
  t.tilt_deg = std::atan(half_slot / model.outerRadiusMm()) / kArmTrialRadPerDeg;
  t.slot_angle_deg = t.tilt_deg;
  t.axial_mm = 0.5 * model.slot_depth_mm;
  return t;
}

ArmDockingKnowledge makeArmDockingKnowledge(const ArmModel& arm_calibrated,
                                            const PinholeCamera& camera,
                                            const ConnectorModel& connector) {
  ArmDockingKnowledge k{arm_calibrated, camera, connector, {}, {}};
  k.planner.standoff_mm = 100.0;
  k.planner.insertion_depth_mm = connector.slot_depth_mm;
  const double sym = connector.slotSymmetryDeg();
  k.planner.equivalent_rolls.clear();
  for (int i = 0; i * sym < 360.0 - 1e-9; ++i)
    k.planner.equivalent_rolls.push_back(i * sym * kArmTrialRadPerDeg);
  return k;
}

ConnectorSighting sightConnector(const ArmDockingKnowledge& knowledge,
                                 const ConnectorDetectorFn& detector, const cv::Mat& color,
                                 const cv::Mat& depth, const JointVector& q_reading) {
  ConnectorSighting s;
  const double c0 = processCpuMs();
  const auto t0 = std::chrono::steady_clock::now();
  const ConnectorDetection detection = detector(color);
  const auto t1 = std::chrono::steady_clock::now();
  ConnectorPose pose;
  if (detection.detected)
    pose = estimateConnectorPose(detection, color, depth, knowledge.camera, knowledge.connector,
                                 knowledge.pose);
  const auto t2 = std::chrono::steady_clock::now();
  s.perception_cpu_ms = processCpuMs() - c0;
  s.detection_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  s.perception_ms = std::chrono::duration<double, std::milli>(t2 - t0).count();
  if (!detection.detected) {
    s.failure = "no connector detected";
    return s;
  }
  if (!pose.detected) {
    s.failure = "connector detected but no pose: " + pose.reason;
    return s;
  }
  s.found = true;
  s.depth_used = pose.depth_used;
  s.T_camera_connector = pose.T_camera_connector;
  s.T_base_connector = forwardKinematics(knowledge.arm.dh, q_reading) *
                       knowledge.arm.T_flange_camera * pose.T_camera_connector;
  return s;
}

const char* outcomeName(DockingOutcome outcome) {
  switch (outcome) {
    case DockingOutcome::kDocked:
      return "docked";
    case DockingOutcome::kNotDetected:
      return "not_detected";
    case DockingOutcome::kApproachRefused:
      return "approach_refused";
    case DockingOutcome::kInsertionRefused:
      return "insertion_refused";
    case DockingOutcome::kLimitViolated:
      return "limit_violated";
    case DockingOutcome::kOutOfTolerance:
      return "out_of_tolerance";
  }
  return "unknown";
}

DockingErrors dockingErrors(const Eigen::Isometry3d& T_base_tool,
                            const Eigen::Isometry3d& T_base_connector, const ConnectorModel& model,
                            double insertion_depth_mm) {
  const Eigen::Isometry3d T_ct = T_base_connector.inverse() * T_base_tool;
  DockingErrors e;
  const Eigen::Vector3d p = T_ct.translation();
  e.lateral_mm = std::hypot(p.x(), p.y());
  e.axial_mm = p.z() - insertion_depth_mm;
  const Eigen::Matrix3d R = T_ct.linear();
  e.tilt_deg = std::acos(std::clamp(R(2, 2), -1.0, 1.0)) / kArmTrialRadPerDeg;
  // Roll of the tool about the connector axis: its x axis projected onto the face plane.
  const double roll_deg = std::atan2(R(1, 0), R(0, 0)) / kArmTrialRadPerDeg;
  e.slot_angle_deg = std::fabs(std::remainder(roll_deg, model.slotSymmetryDeg()));
  return e;
}

ArmDockingResult runArmDockingTrial(const ArmDockingWorld& world,
                                    const ArmDockingKnowledge& knowledge,
                                    const ConnectorDetectorFn& detector, const JointVector& q_start,
                                    const ArmDockingTrialOptions& options) {
  std::mt19937_64 rng(options.seed);
  ArmDockingResult r;
  r.T_base_connector_truth = world.T_base_connector;
  r.q_start = q_start;
  r.q_final = q_start;
  JointVector q = q_start;  // the arm's true joints, which its encoders report

  // 1. Look from the start.
  const RgbdFrame first = renderAt(world, q, rng());
  const ConnectorSighting s1 = sightConnector(knowledge, detector, first.color, first.depth, q);
  saveFrame(options.frame_prefix, "start", first, detector);  // after timing the sighting
  r.first_perception_ms = s1.perception_ms;
  r.first_perception_cpu_ms = s1.perception_cpu_ms;
  r.perception_ms = s1.perception_ms;
  r.dock_time_s = 1e-3 * r.perception_ms;
  if (!s1.found) {
    r.outcome = DockingOutcome::kNotDetected;
    r.failure = "start: " + s1.failure;
    return r;
  }
  r.estimated = true;
  r.T_base_connector_first = s1.T_base_connector;
  r.T_base_connector_final = s1.T_base_connector;
  recordEstimateErrors(world, s1.T_base_connector, &r.first_position_error_mm,
                       &r.first_attitude_error_deg);
  r.position_error_mm = r.first_position_error_mm;
  r.attitude_error_deg = r.first_attitude_error_deg;

  // 2. Plan the approach (refused targets end here, before the arm moves).
  ArmPlannerOptions approach_options = knowledge.planner;
  const Eigen::Vector3d p_standoff =
      s1.T_base_connector * Eigen::Vector3d(0, 0, -knowledge.planner.standoff_mm);
  approach_options.min_duration_s =
      std::max(knowledge.planner.min_duration_s,
               QuinticTimeScaling::kPeakRate *
                   (toolPose(knowledge.arm, q).translation() - p_standoff).norm() /
                   knowledge.approach_tool_speed_mm_s);
  const ArmPlan approach = planApproach(knowledge.arm, q, s1.T_base_connector, approach_options);
  if (!approach.ok()) {
    r.outcome = DockingOutcome::kApproachRefused;
    r.failure = "approach refused: " + approach.message;
    return r;
  }

  // 3. Move.
  const TrajectoryCheck a = checkTrajectory(world.arm, approach.trajectory);
  r.max_speed_ratio = a.max_speed_ratio;
  if (!a.within_limits || a.max_speed_ratio > 1.0 + 1e-9) {
    r.outcome = DockingOutcome::kLimitViolated;
    r.failure = "approach trajectory leaves the joint limits or speeds (speed ratio " +
                fixed(a.max_speed_ratio, 3) + ")";
    return r;
  }
  r.arm_moved = true;
  r.approach_s = approach.trajectory.durationS();
  q = stopAt(approach.trajectory.samples.back().q, world.joint_repeatability_rad, &rng);
  r.q_final = q;

  // 4. Look again from the stand-off.
  const RgbdFrame second = renderAt(world, q, rng());
  const ConnectorSighting s2 = sightConnector(knowledge, detector, second.color, second.depth, q);
  saveFrame(options.frame_prefix, "standoff", second, detector);
  r.standoff_perception_ms = s2.perception_ms;
  r.standoff_perception_cpu_ms = s2.perception_cpu_ms;
  r.perception_ms += s2.perception_ms;
  Eigen::Isometry3d T_base_connector = s1.T_base_connector;
  if (s2.found) {
    r.redetected = true;
    T_base_connector = s2.T_base_connector;
    r.T_base_connector_final = T_base_connector;
    recordEstimateErrors(world, T_base_connector, &r.position_error_mm, &r.attitude_error_deg);
  }

  // 5. Insert.
  ArmPlannerOptions insertion_options = knowledge.planner;
  const Eigen::Vector3d p_docked =
      T_base_connector * Eigen::Vector3d(0, 0, knowledge.planner.insertion_depth_mm);
  insertion_options.min_duration_s = std::max(
      knowledge.planner.min_duration_s,
      QuinticTimeScaling::kPeakRate * (toolPose(knowledge.arm, q).translation() - p_docked).norm() /
          knowledge.insertion_tool_speed_mm_s);
  const ArmPlan insertion = planInsertion(knowledge.arm, q, T_base_connector, insertion_options);
  r.dock_time_s = r.approach_s + 1e-3 * r.perception_ms;
  if (!insertion.ok()) {
    r.outcome = DockingOutcome::kInsertionRefused;
    r.failure = "insertion refused: " + insertion.message;
    return r;
  }
  const TrajectoryCheck b = checkTrajectory(world.arm, insertion.trajectory);
  r.max_speed_ratio = std::max(r.max_speed_ratio, b.max_speed_ratio);
  if (!b.within_limits || b.max_speed_ratio > 1.0 + 1e-9) {
    r.outcome = DockingOutcome::kLimitViolated;
    r.failure = "insertion trajectory leaves the joint limits or speeds (speed ratio " +
                fixed(b.max_speed_ratio, 3) + ")";
    return r;
  }
  r.insertion_s = insertion.trajectory.durationS();
  r.dock_time_s += r.insertion_s;
  q = stopAt(insertion.trajectory.samples.back().q, world.joint_repeatability_rad, &rng);
  r.q_final = q;

  // 6. Judge on the truth.
  const DockingErrors e =
      dockingErrors(toolPose(world.arm, q), world.T_base_connector, world.scene.connector,
                    knowledge.planner.insertion_depth_mm);
  r.lateral_mm = e.lateral_mm;
  r.tilt_deg = e.tilt_deg;
  r.slot_angle_deg = e.slot_angle_deg;
  r.axial_mm = e.axial_mm;
  const DockingTolerances& t = options.tolerances;
  std::string why;
  auto check = [&](double value, double limit, const char* name, const char* unit) {
    if (!(std::fabs(value) <= limit))
      why += std::string(why.empty() ? "" : ", ") + name + " " + fixed(value, 2) + " " + unit +
             " > " + fixed(limit, 2);
  };
  check(e.lateral_mm, t.lateral_mm, "lateral", "mm");
  check(e.tilt_deg, t.tilt_deg, "tilt", "deg");
  check(e.slot_angle_deg, t.slot_angle_deg, "slot angle", "deg");
  check(e.axial_mm, t.axial_mm, "axial", "mm");
  if (why.empty()) {
    r.outcome = DockingOutcome::kDocked;
  } else {
    r.outcome = DockingOutcome::kOutOfTolerance;
    r.failure = "out of tolerance: " + why;
  }
  return r;
}

bool armStartJoints(const ArmDockingKnowledge& knowledge,
                    const Eigen::Isometry3d& T_base_connector_nominal, double start_distance_mm,
                    JointVector* q_start) {
  Eigen::Isometry3d T_base_tool = T_base_connector_nominal;
  T_base_tool.translation() = T_base_connector_nominal * Eigen::Vector3d(0, 0, -start_distance_mm);
  std::vector<JointVector> solutions;
  solveAuboI10InverseKinematics(knowledge.arm, T_base_tool * knowledge.arm.T_flange_tool.inverse(),
                                &solutions);
  auto margin = [&](const JointVector& q) {
    return std::min((q - knowledge.arm.q_min).minCoeff(), (knowledge.arm.q_max - q).minCoeff());
  };
  std::sort(solutions.begin(), solutions.end(),
            [&](const JointVector& a, const JointVector& b) { return margin(a) > margin(b); });
  for (const auto& q : solutions) {
    if (!knowledge.arm.withinLimits(q, knowledge.planner.joint_margin)) continue;
    if (!planApproach(knowledge.arm, q, T_base_connector_nominal, knowledge.planner).ok()) continue;
    *q_start = q;
    return true;
  }
  return false;
}

}  // namespace vdock::experiment
