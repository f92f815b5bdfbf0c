#include "experiment/arm_experiment.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/shard.h"
#include "geometry/se3.h"

namespace vdock::experiment {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Mean of the finite values, NaN when there is none.
double meanOf(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / n : kNaN;
}

double maxOf(const std::vector<double>& v) {
  double m = kNaN;
  for (double x : v)
    if (std::isfinite(x) && !(x <= m)) m = x;
  return m;
}

uint64_t trialSeed(uint64_t seed, size_t index) {
  uint64_t h = seed ^ (0x9e3779b97f4a7c15ull * (index + 1));  // splitmix64 finaliser
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}

Eigen::Vector3d rpyDeg(const Eigen::Matrix3d& R) {
  // R = Rz(rz) Ry(ry) Rx(rx): yawPitchRoll gives (rz, ry, rx).
  const Eigen::Vector3d ypr = yawPitchRoll(R) / kRadPerDeg;
  return {ypr.z(), ypr.y(), ypr.x()};
}

// Of the poses T * Rz(k * symmetry), the one nearest T_reference in rotation.
Eigen::Matrix3d nearestEquivalent(const Eigen::Isometry3d& T, const Eigen::Isometry3d& T_reference,
                                  double symmetry_deg) {
  Eigen::Matrix3d best = T.linear();
  double best_angle = 1e9;
  for (int k = 0; k * symmetry_deg < 360.0 - 1e-9; ++k) {
    const Eigen::Matrix3d R =
        T.linear() * Eigen::AngleAxisd(k * symmetry_deg * kRadPerDeg, Eigen::Vector3d::UnitZ())
                         .toRotationMatrix();
    const double a = rotationAngleBetween(R, T_reference.linear());
    if (a < best_angle) {
      best_angle = a;
      best = R;
    }
  }
  return best;
}

const std::vector<std::string>& detectorColours() {
  static const std::vector<std::string> c = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b"};
  return c;
}

}  // namespace

ArmRig makeArmRig(const ArmModel& arm_true, const Eigen::Isometry3d& T_base_connector_nominal,
                  const ArmRigOptions& options) {
  ArmRig rig;
  rig.T_base_connector_nominal = T_base_connector_nominal;
  rig.world.arm = arm_true;
  rig.world.sensor = d435iSensor(640);
  rig.world.scene.connector = seedConnector();
  rig.world.scene.tank_face_offset_mm = options.tank_face_offset_mm;
  rig.world.lighting.level = options.light_level;
  rig.world.T_base_connector = T_base_connector_nominal;

  // The start joint set is taught with the tool drawing and the nominal pose (no truth).
  ArmModel arm_known = arm_true;
  arm_known.T_flange_camera = options.given_T_flange_camera;
  rig.knowledge =
      makeArmDockingKnowledge(arm_known, rig.world.sensor.color, rig.world.scene.connector);
  if (!armStartJoints(rig.knowledge, T_base_connector_nominal, options.start_distance_mm,
                      &rig.q_start))
    throw InputError("arm", "start",
                     "no joint set within limits puts the tool " +
                         std::to_string(options.start_distance_mm) +
                         " mm before the nominal connector with an approach the planner accepts");
  if (options.calibrate_hand_eye) {
    rig.hand_eye =
        simulateHandEyeCalibration(arm_true, rig.q_start, options.seed, options.hand_eye);
    if (!rig.hand_eye.ok)
      throw InputError("arm", "hand_eye", "the simulated hand-eye calibration did not converge");
    rig.knowledge.arm.T_flange_camera = rig.hand_eye.T_flange_camera;
  }
  return rig;
}

std::vector<ArmTrialSpec> tableTrials(const std::vector<SeedDockingRow>& rows,
                                      const std::string& table_name) {
  std::vector<ArmTrialSpec> specs;
  for (const auto& r : rows)
    specs.push_back({table_name + "-" + std::to_string(r.no), r.no, r.T_base_connector, "", 0.0});
  return specs;
}

std::vector<ArmTrialSpec> rangeTrials(const Eigen::Isometry3d& T_nominal, double max_translation_mm,
                                      double translation_step_mm, double max_rotation_deg,
                                      double rotation_step_deg) {
  std::vector<ArmTrialSpec> specs;
  const Eigen::Vector3d rpy0 = rpyDeg(T_nominal.linear());
  const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  int index = 0;
  for (int a = 0; a < 6; ++a) {
    const bool rotation = a >= 3;
    const double step = rotation ? rotation_step_deg : translation_step_mm;
    const double max = rotation ? max_rotation_deg : max_translation_mm;
    const int n = static_cast<int>(std::floor(max / step + 1e-9));
    for (int k = -n; k <= n; ++k) {
      const double offset = k * step;
      Eigen::Isometry3d T = T_nominal;
      if (rotation) {
        Eigen::Vector3d rpy = rpy0;
        rpy[a - 3] += offset;
        T = seedPose(0, 0, 0, rpy.x(), rpy.y(), rpy.z());
        T.translation() = T_nominal.translation();
      } else {
        T.translation()[a] += offset;
      }
      std::ostringstream label;
      label << axes[a] << (offset >= 0 ? "+" : "") << offset;
      specs.push_back({label.str(), ++index, T, axes[a], offset});
    }
  }
  return specs;
}

std::vector<ArmTrialRow> runArmTrials(const ArmRig& rig, const std::vector<ArmTrialSpec>& specs,
                                      const std::vector<std::string>& detectors, uint64_t seed,
                                      const ArmTrialProgress& progress,
                                      const std::filesystem::path& frames_dir,
                                      const std::vector<int>* trials) {
  if (!frames_dir.empty()) std::filesystem::create_directories(frames_dir);
  std::vector<ConnectorDetectorFn> fns;
  for (const auto& d : detectors) fns.push_back(makeConnectorDetector(d, rig.knowledge.connector));
  std::vector<ArmTrialRow> rows;
  const int total = static_cast<int>((trials ? trials->size() : specs.size()) * detectors.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    if (trials && !std::binary_search(trials->begin(), trials->end(), static_cast<int>(i)))
      continue;
    ArmDockingWorld world = rig.world;
    world.T_base_connector = specs[i].T_base_connector;
    world.scene.texture_seed = trialSeed(seed, 1000 + i);
    ArmDockingTrialOptions options;
    options.tolerances = dockingTolerancesFor(rig.knowledge.connector);
    options.seed = trialSeed(seed, i);
    for (size_t d = 0; d < detectors.size(); ++d) {
      if (!frames_dir.empty())
        options.frame_prefix = (frames_dir / (specs[i].label + "_" + detectors[d] + "_")).string();
      ArmTrialRow row{specs[i], detectors[d],
                      runArmDockingTrial(world, rig.knowledge, fns[d], rig.q_start, options)};
      rows.push_back(row);
      if (progress) progress(rows.back(), static_cast<int>(rows.size()), total);
    }
  }
  return rows;
}

namespace {
nlohmann::json armPoseRow(const Eigen::Isometry3d& T) {
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) m.push_back(rowNumber(T.matrix()(r, k)));
  return m;
}
Eigen::Isometry3d armPoseFromRow(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 16) throw InputError("arm trial row", "pose", "16 numbers");
  Eigen::Isometry3d T;
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) T.matrix()(r, k) = rowDouble(j[static_cast<size_t>(4 * r + k)]);
  return T;
}
nlohmann::json armJointsRow(const JointVector& q) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < q.size(); ++i) a.push_back(rowNumber(q[i]));
  return a;
}
JointVector armJointsFromRow(const nlohmann::json& j) {
  JointVector q = JointVector::Zero();
  if (!j.is_array() || j.size() != static_cast<size_t>(q.size()))
    throw InputError("arm trial row", "joints", "6 numbers");
  for (int i = 0; i < q.size(); ++i) q[i] = rowDouble(j[static_cast<size_t>(i)]);
  return q;
}
}  // namespace

nlohmann::json armTrialRowJson(const ArmTrialRow& row) {
  const ArmDockingResult& r = row.result;
  return {{"detector", row.detector},
          {"outcome", static_cast<int>(r.outcome)},
          {"failure", r.failure},
          {"arm_moved", r.arm_moved},
          {"redetected", r.redetected},
          {"T_base_connector_truth", armPoseRow(r.T_base_connector_truth)},
          {"T_base_connector_first", armPoseRow(r.T_base_connector_first)},
          {"T_base_connector_final", armPoseRow(r.T_base_connector_final)},
          {"estimated", r.estimated},
          {"first_position_error_mm", rowNumber(r.first_position_error_mm)},
          {"first_attitude_error_deg", rowNumber(r.first_attitude_error_deg)},
          {"position_error_mm", rowNumber(r.position_error_mm)},
          {"attitude_error_deg", rowNumber(r.attitude_error_deg)},
          {"lateral_mm", rowNumber(r.lateral_mm)},
          {"tilt_deg", rowNumber(r.tilt_deg)},
          {"slot_angle_deg", rowNumber(r.slot_angle_deg)},
          {"axial_mm", rowNumber(r.axial_mm)},
          {"approach_s", rowNumber(r.approach_s)},
          {"insertion_s", rowNumber(r.insertion_s)},
          {"perception_ms", rowNumber(r.perception_ms)},
          {"first_perception_ms", rowNumber(r.first_perception_ms)},
          {"standoff_perception_ms", rowNumber(r.standoff_perception_ms)},
          {"first_perception_cpu_ms", rowNumber(r.first_perception_cpu_ms)},
          {"standoff_perception_cpu_ms", rowNumber(r.standoff_perception_cpu_ms)},
          {"dock_time_s", rowNumber(r.dock_time_s)},
          {"max_speed_ratio", rowNumber(r.max_speed_ratio)},
          {"q_start", armJointsRow(r.q_start)},
          {"q_final", armJointsRow(r.q_final)}};
}

ArmTrialRow armTrialRowFromJson(const nlohmann::json& j, const ArmTrialSpec& spec) {
  ArmTrialRow row;
  row.spec = spec;
  ArmDockingResult& r = row.result;
  try {
    row.detector = j.at("detector").get<std::string>();
    r.outcome = static_cast<DockingOutcome>(j.at("outcome").get<int>());
    r.failure = j.at("failure").get<std::string>();
    r.arm_moved = j.at("arm_moved").get<bool>();
    r.redetected = j.at("redetected").get<bool>();
    r.T_base_connector_truth = armPoseFromRow(j.at("T_base_connector_truth"));
    r.T_base_connector_first = armPoseFromRow(j.at("T_base_connector_first"));
    r.T_base_connector_final = armPoseFromRow(j.at("T_base_connector_final"));
    r.estimated = j.at("estimated").get<bool>();
    r.first_position_error_mm = rowDouble(j.at("first_position_error_mm"));
    r.first_attitude_error_deg = rowDouble(j.at("first_attitude_error_deg"));
    r.position_error_mm = rowDouble(j.at("position_error_mm"));
    r.attitude_error_deg = rowDouble(j.at("attitude_error_deg"));
    r.lateral_mm = rowDouble(j.at("lateral_mm"));
    r.tilt_deg = rowDouble(j.at("tilt_deg"));
    r.slot_angle_deg = rowDouble(j.at("slot_angle_deg"));
    r.axial_mm = rowDouble(j.at("axial_mm"));
    r.approach_s = rowDouble(j.at("approach_s"));
    r.insertion_s = rowDouble(j.at("insertion_s"));
    r.perception_ms = rowDouble(j.at("perception_ms"));
    r.first_perception_ms = rowDouble(j.at("first_perception_ms"));
    r.standoff_perception_ms = rowDouble(j.at("standoff_perception_ms"));
    r.first_perception_cpu_ms = rowDouble(j.at("first_perception_cpu_ms"));
    r.standoff_perception_cpu_ms = rowDouble(j.at("standoff_perception_cpu_ms"));
    r.dock_time_s = rowDouble(j.at("dock_time_s"));
    r.max_speed_ratio = rowDouble(j.at("max_speed_ratio"));
    r.q_start = armJointsFromRow(j.at("q_start"));
    r.q_final = armJointsFromRow(j.at("q_final"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("arm trial row", "", e.what());
  }
  return row;
}

std::string armResultsCsv(const std::vector<ArmTrialRow>& rows, double symmetry_deg) {
  std::ostringstream o;
  o << std::setprecision(8)
    << "label,no,axis,offset,detector,outcome,docked,failure,truth_x_mm,truth_y_mm,truth_z_mm,"
       "truth_rx_deg,truth_ry_deg,truth_rz_deg,est_x_mm,est_y_mm,est_z_mm,est_rx_deg,est_ry_deg,"
       "est_rz_deg,first_position_error_mm,first_attitude_error_deg,position_error_mm,"
       "attitude_error_deg,redetected,lateral_mm,tilt_deg,slot_angle_deg,axial_mm,approach_s,"
       "insertion_s,perception_ms,first_perception_ms,standoff_perception_ms,"
       "first_perception_cpu_ms,standoff_perception_cpu_ms,dock_time_s,"
       "max_speed_ratio,arm_moved\n";
  for (const auto& row : rows) {
    const ArmDockingResult& r = row.result;
    const Eigen::Vector3d t = r.T_base_connector_truth.translation();
    const Eigen::Vector3d rt = rpyDeg(r.T_base_connector_truth.linear());
    Eigen::Vector3d e = Eigen::Vector3d::Constant(kNaN), re = e;
    if (r.estimated) {
      e = r.T_base_connector_final.translation();
      // The estimate's equivalent pose (slot symmetry) nearest the truth, so that the
      // RPY columns compare.
      re = rpyDeg(
          nearestEquivalent(r.T_base_connector_final, r.T_base_connector_truth, symmetry_deg));
    }
    std::string failure = r.failure;
    std::replace(failure.begin(), failure.end(), ',', ';');
    std::replace(failure.begin(), failure.end(), '"', '\'');
    o << row.spec.label << "," << row.spec.no << "," << row.spec.axis << "," << row.spec.offset
      << "," << row.detector << "," << outcomeName(r.outcome) << "," << (r.docked() ? 1 : 0)
      << ",\"" << failure << "\"," << t.x() << "," << t.y() << "," << t.z() << "," << rt.x() << ","
      << rt.y() << "," << rt.z() << "," << e.x() << "," << e.y() << "," << e.z() << "," << re.x()
      << "," << re.y() << "," << re.z() << "," << r.first_position_error_mm << ","
      << r.first_attitude_error_deg << "," << r.position_error_mm << "," << r.attitude_error_deg
      << "," << (r.redetected ? 1 : 0) << "," << r.lateral_mm << "," << r.tilt_deg << ","
      << r.slot_angle_deg << "," << r.axial_mm << "," << r.approach_s << "," << r.insertion_s << ","
      << r.perception_ms << "," << r.first_perception_ms << "," << r.standoff_perception_ms << ","
      << r.first_perception_cpu_ms << "," << r.standoff_perception_cpu_ms << "," << r.dock_time_s
      << "," << r.max_speed_ratio << "," << (r.arm_moved ? 1 : 0) << "\n";
  }
  return o.str();
}

nlohmann::json armDetectorSummary(const std::vector<ArmTrialRow>& rows,
                                  const std::vector<std::string>& detectors) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& d : detectors) {
    int trials = 0, docked = 0, estimated = 0, redetected = 0;
    std::vector<double> pos, att, first_pos, first_att, time, frame_ms, frame_cpu_ms, lateral, tilt;
    std::map<std::string, int> outcomes;
    for (const auto& row : rows) {
      if (row.detector != d) continue;
      const ArmDockingResult& r = row.result;
      ++trials;
      ++outcomes[outcomeName(r.outcome)];
      if (r.docked()) {
        ++docked;
        time.push_back(r.dock_time_s);
      }
      if (r.estimated) {
        ++estimated;
        pos.push_back(r.position_error_mm);
        att.push_back(r.attitude_error_deg);
        first_pos.push_back(r.first_position_error_mm);
        first_att.push_back(r.first_attitude_error_deg);
      }
      redetected += r.redetected;
      frame_ms.push_back(r.first_perception_ms);
      frame_cpu_ms.push_back(r.first_perception_cpu_ms);
      if (r.arm_moved) {
        frame_ms.push_back(r.standoff_perception_ms);
        frame_cpu_ms.push_back(r.standoff_perception_cpu_ms);
      }
      lateral.push_back(r.lateral_mm);
      tilt.push_back(r.tilt_deg);
    }
    out[d] = {{"trials", trials},
              {"docked", docked},
              {"position_error_mm_mean", number(meanOf(pos))},
              {"attitude_error_deg_mean", number(meanOf(att))},
              {"dock_time_s_mean", number(meanOf(time))},
              {"estimated", estimated},
              {"redetected", redetected},
              {"position_error_mm_max", number(maxOf(pos))},
              {"attitude_error_deg_max", number(maxOf(att))},
              {"first_position_error_mm_mean", number(meanOf(first_pos))},
              {"first_attitude_error_deg_mean", number(meanOf(first_att))},
              {"lateral_mm_mean", number(meanOf(lateral))},
              {"tilt_deg_mean", number(meanOf(tilt))},
              {"perception_frames", frame_ms.size()},
              {"perception_ms_per_frame_mean", number(meanOf(frame_ms))},
              {"perception_cpu_ms_per_frame_mean", number(meanOf(frame_cpu_ms))},
              {"perception_cpu_ms_per_frame_max", number(maxOf(frame_cpu_ms))},
              {"outcomes", outcomes}};
  }
  return out;
}

nlohmann::json seedTableSummary(const std::vector<SeedDockingRow>& rows) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string m : {"opencv", "yolov8"}) {
    int docked = 0;
    std::vector<double> pos, att, time;
    for (const auto& r : rows) {
      const SeedMethodResult& s = m == "opencv" ? r.opencv : r.yolo;
      docked += s.docked;
      if (s.T_base_connector) {
        pos.push_back(
            (s.T_base_connector->translation() - r.T_base_connector.translation()).norm());
        att.push_back(rotationAngleBetween(*s.T_base_connector, r.T_base_connector) / kRadPerDeg);
      }
      if (s.time_s) time.push_back(*s.time_s);
    }
    out[m] = {{"trials", rows.size()},
              {"docked", docked},
              {"position_error_mm_mean", number(meanOf(pos))},
              {"attitude_error_deg_mean", number(meanOf(att))},
              {"dock_time_s_mean", number(meanOf(time))}};
  }
  return out;
}

nlohmann::json armRangeSummary(const std::vector<ArmTrialRow>& rows,
                               const std::vector<std::string>& detectors) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& d : detectors) {
    nlohmann::json per_axis = nlohmann::json::object();
    for (const std::string axis : {"x", "y", "z", "rx", "ry", "rz"}) {
      std::vector<std::pair<double, bool>> v;
      for (const auto& row : rows)
        if (row.detector == d && row.spec.axis == axis)
          v.push_back({row.spec.offset, row.result.docked()});
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      int docked = 0;
      for (const auto& p : v) docked += p.second;
      // The contiguous run of docked offsets through the offset nearest 0.
      size_t i0 = 0;
      for (size_t i = 1; i < v.size(); ++i)
        if (std::fabs(v[i].first) < std::fabs(v[i0].first)) i0 = i;
      nlohmann::json a = {{"unit", axis.size() == 1 ? "mm" : "deg"},
                          {"trials", v.size()},
                          {"docked", docked},
                          {"tested_min", v.front().first},
                          {"tested_max", v.back().first}};
      if (v[i0].second) {
        size_t lo = i0, hi = i0;
        while (lo > 0 && v[lo - 1].second) --lo;
        while (hi + 1 < v.size() && v[hi + 1].second) ++hi;
        a["min"] = v[lo].first;
        a["max"] = v[hi].first;
      } else {
        a["min"] = nullptr;
        a["max"] = nullptr;
      }
      per_axis[axis] = a;
    }
    out[d] = per_axis;
  }
  return out;
}

namespace {

std::string plotTitle(ArmFigureKind kind) {
  switch (kind) {
    case ArmFigureKind::kPosition:
      return "Table A1 (position changes)";
    case ArmFigureKind::kPose:
      return "Table A2 (position and attitude changes)";
    case ArmFigureKind::kTime:
      return "Table A3 (docking time)";
    case ArmFigureKind::kRange:
      return "platform sweep";
  }
  return "";
}

// Per detector, a table of no, errors, time, docked (one line per table row).
void writeDetectorTables(const std::filesystem::path& out, const std::vector<ArmTrialRow>& rows,
                         const std::vector<std::string>& detectors) {
  for (const auto& d : detectors) {
    std::vector<std::vector<double>> t;
    for (const auto& row : rows) {
      if (row.detector != d) continue;
      const ArmDockingResult& r = row.result;
      const Eigen::Vector3d p = r.T_base_connector_truth.translation();
      const Eigen::Vector3d e = r.estimated
                                    ? Eigen::Vector3d(r.T_base_connector_final.translation())
                                    : Eigen::Vector3d::Constant(kNaN);
      t.push_back({double(row.spec.no), row.spec.offset, r.position_error_mm, r.attitude_error_deg,
                   r.docked() ? r.dock_time_s : kNaN, r.docked() ? kNaN : r.dock_time_s,
                   r.docked() ? 1.0 : 0.0, p.x(), p.y(), p.z(), e.x(), e.y(), e.z(), r.lateral_mm});
    }
    writeGnuplotTable(out / ("plot_" + d + ".dat"),
                      {"no", "offset", "position_error_mm", "attitude_error_deg",
                       "dock_time_s_docked", "time_s_failed", "docked", "truth_x_mm", "truth_y_mm",
                       "truth_z_mm", "est_x_mm", "est_y_mm", "est_z_mm", "lateral_mm"},
                      t);
  }
}

void writeSeedTable(const std::filesystem::path& out, const std::vector<SeedDockingRow>& rows) {
  std::vector<std::vector<double>> t;
  for (const auto& r : rows) {
    std::vector<double> line = {double(r.no)};
    for (const SeedMethodResult* s : {&r.opencv, &r.yolo}) {
      double pos = kNaN, att = kNaN;
      Eigen::Vector3d e = Eigen::Vector3d::Constant(kNaN);
      if (s->T_base_connector) {
        e = s->T_base_connector->translation();
        pos = (e - r.T_base_connector.translation()).norm();
        att = rotationAngleBetween(*s->T_base_connector, r.T_base_connector) / kRadPerDeg;
      }
      const double time = s->time_s ? *s->time_s : kNaN;
      line.insert(line.end(),
                  {pos, att, s->docked ? time : kNaN, s->docked ? 1.0 : 0.0, e.x(), e.y(), e.z()});
    }
    t.push_back(line);
  }
  writeGnuplotTable(out / "plot_seed.dat",
                    {"no", "opencv_position_error_mm", "opencv_attitude_error_deg", "opencv_time_s",
                     "opencv_docked", "opencv_x_mm", "opencv_y_mm", "opencv_z_mm",
                     "yolo_position_error_mm", "yolo_attitude_error_deg", "yolo_time_s",
                     "yolo_docked", "yolo_x_mm", "yolo_y_mm", "yolo_z_mm"},
                    t);
}

}  // namespace

void writeArmFigures(const std::filesystem::path& out, ArmFigureKind kind,
                     const std::vector<ArmTrialRow>& rows,
                     const std::vector<std::string>& detectors,
                     const std::vector<SeedDockingRow>& seed_rows) {
  std::filesystem::create_directories(out);
  writeDetectorTables(out, rows, detectors);
  const bool seed = !seed_rows.empty();
  if (seed) writeSeedTable(out, seed_rows);
  const auto& colours = detectorColours();
  const int n_series = static_cast<int>(detectors.size()) + (seed ? 2 : 0);
  const double width = 0.8 / std::max(1, n_series);
  std::ostringstream gp;
  gp << "# Written by vdock (arm_experiment.cc); run with: gnuplot "
     << "arm_figures.gp\n"
     << "set datafile missing NaN\nset grid\nset key outside right top\n";
  // Clustered bars per trial: series s is offset by (s - (n-1)/2) * width.
  auto offset = [&](int s) { return (s - 0.5 * (n_series - 1)) * width; };
  auto bars = [&](int column_ours, int column_opencv, int column_yolo) {
    std::ostringstream p;
    p << "plot ";
    int s = 0;
    for (size_t d = 0; d < detectors.size(); ++d, ++s)
      p << (s ? ", " : "") << "'plot_" << detectors[d] << ".dat' u ($1+" << offset(s)
        << "):" << column_ours << " w boxes fs solid 0.8 lc rgb '" << colours[d % colours.size()]
        << "' t 'vdock " << detectors[d] << "'";
    if (seed) {
      p << ", 'plot_seed.dat' u ($1+" << offset(s) << "):" << column_opencv
        << " w boxes fs pattern 4 lc rgb '#ff7f0e' t 'seed 003 OpenCV'";
      ++s;
      p << ", 'plot_seed.dat' u ($1+" << offset(s) << "):" << column_yolo
        << " w boxes fs pattern 5 lc rgb '#d62728' t 'seed 003 YOLOv8'";
    }
    p << "\n";
    return p.str();
  };
  int max_no = 1;
  for (const auto& r : rows) max_no = std::max(max_no, r.spec.no);
  for (const auto& r : seed_rows) max_no = std::max(max_no, r.no);
  const std::string xr = "set xlabel 'trial (table row)'\nset xtics 1\nset xrange [0.4:" +
                         std::to_string(max_no + 0.6) + "]\nset boxwidth " + std::to_string(width) +
                         "\n";
  const std::string title = plotTitle(kind);
  if (kind == ArmFigureKind::kPosition) {
    gp << "set terminal pngcairo size 1000,800 font 'Sans,10'\nset output 'fig8_spatial.png'\n"
       << "set title "
       << gnuplotQuoted("Fig. 8 style: true and estimated connector positions, " + title)
       << "\nset xlabel 'x (mm, base)'\nset ylabel 'y (mm, base)'\nset zlabel 'z (mm, base)' "
          "rotate parallel\nset ticslevel 0\nset view 60,30\n"
       << "splot 'plot_" << detectors.front()
       << ".dat' u 8:9:10 w p pt 6 ps 2.2 lw 2 lc rgb "
          "'black' t 'true (platform)'";
    for (size_t d = 0; d < detectors.size(); ++d)
      gp << ", 'plot_" << detectors[d] << ".dat' u 11:12:13 w p pt 7 ps 1.0 lc rgb '"
         << colours[d % colours.size()] << "' t 'vdock " << detectors[d] << " estimate'";
    if (seed)
      gp << ", 'plot_seed.dat' u 6:7:8 w p pt 2 ps 1.2 lc rgb '#ff7f0e' t 'seed 003 OpenCV', "
            "'plot_seed.dat' u 13:14:15 w p pt 4 ps 1.2 lc rgb '#d62728' t 'seed 003 YOLOv8'";
    gp << "\n";
    gp << "set output 'fig9_position_error.png'\nset terminal pngcairo size 1000,500 font "
          "'Sans,10'\n"
       << "set title " << gnuplotQuoted("Fig. 9 style: position error of the estimate, " + title)
       << "\n"
       << xr << "set ylabel 'position error (mm)'\nset yrange [0:*]\n"
       << bars(3, 2, 9);
  } else if (kind == ArmFigureKind::kPose) {
    gp << "set terminal pngcairo size 1000,900 font 'Sans,10'\nset output 'fig10_pose_error.png'\n"
       << "set multiplot layout 2,1 title "
       << gnuplotQuoted("Fig. 10 style: estimate errors under different poses, " + title) << "\n"
       << xr << "set yrange [0:*]\nset ylabel 'position error (mm)'\n"
       << bars(3, 2, 9) << "set ylabel 'attitude error (deg)'\n"
       << bars(4, 3, 10) << "unset multiplot\n";
  } else if (kind == ArmFigureKind::kTime) {
    gp << "set terminal pngcairo size 1000,500 font 'Sans,10'\nset output 'fig11_dock_time.png'\n"
       << "set title "
       << gnuplotQuoted("Fig. 11 style: docking time per trial (red crosses: failed, no time), " +
                        title)
       << "\n"
       << xr << "set ylabel 'dock time (s)'\nset yrange [0:*]\n";
    std::string p = bars(5, 4, 11);
    p.pop_back();
    int s = 0;
    for (size_t d = 0; d < detectors.size(); ++d, ++s)
      p += ", 'plot_" + detectors[d] + ".dat' u ($1+" + std::to_string(offset(s)) +
           "):($7 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' " +
           (d ? "notitle" : "t 'vdock failed'");
    if (seed)
      p += ", 'plot_seed.dat' u ($1+" + std::to_string(offset(s)) +
           "):($5 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' t 'seed failed'"
           ", 'plot_seed.dat' u ($1+" +
           std::to_string(offset(s + 1)) +
           "):($12 > 0 ? NaN : 0.3) w p pt 2 ps 2 lw 2 lc rgb '#e41a1c' notitle";
    gp << p << "\n";
  } else {
    // Range: one panel per axis group; docked as 1/0 per offset, and the error.
    gp << "set terminal pngcairo size 1100,900 font 'Sans,10'\nset output 'range_success.png'\n"
       << "set multiplot layout 2,1 title "
       << gnuplotQuoted(
              "Docking success against platform offset, one axis at a time (curves offset "
              "vertically to stay apart)")
       << "\n"
       << "set yrange [-0.1:1.3]\nset ytics ('failed' 0, 'docked' 1)\n";
    for (const bool rotation : {false, true}) {
      gp << "set xlabel '" << (rotation ? "rotation offset (deg)" : "translation offset (mm)")
         << "'\nset autoscale x\nplot ";
      int s = 0;
      const char* names[] = {"x", "y", "z", "rx", "ry", "rz"};
      for (size_t d = 0; d < detectors.size(); ++d)
        for (int a = rotation ? 3 : 0; a < (rotation ? 6 : 3); ++a, ++s)
          gp << (s ? ", " : "") << "'range_" << detectors[d] << "_" << names[a] << ".dat' u 1:($2+"
             << 0.06 * (a % 3) + 0.02 * d << ") w lp pt " << 5 + 2 * (a % 3) << " lc "
             << (a % 3 + 1) << " dt " << d + 1 << " t '" << detectors[d] << " " << names[a] << "'";
      gp << "\n";
    }
    gp << "unset multiplot\nset ytics auto\n"
       << "set output 'range_error.png'\nset multiplot layout 2,1 title "
       << gnuplotQuoted("Final position error of the estimate against platform offset") << "\n"
       << "set yrange [0:*]\nset ylabel 'position error (mm)'\nset logscale y\nset yrange "
          "[0.01:*]\n";
    for (const bool rotation : {false, true}) {
      gp << "set xlabel '" << (rotation ? "rotation offset (deg)" : "translation offset (mm)")
         << "'\nplot ";
      int s = 0;
      const char* names[] = {"x", "y", "z", "rx", "ry", "rz"};
      for (size_t d = 0; d < detectors.size(); ++d)
        for (int a = rotation ? 3 : 0; a < (rotation ? 6 : 3); ++a, ++s)
          gp << (s ? ", " : "") << "'range_" << detectors[d] << "_" << names[a]
             << ".dat' u 1:3 w lp pt " << 5 + 2 * (a % 3) << " lc " << (a % 3 + 1) << " dt "
             << d + 1 << " t '" << detectors[d] << " " << names[a] << "'";
      gp << "\n";
    }
    gp << "unset multiplot\n";
    for (const auto& d : detectors)
      for (const std::string axis : {"x", "y", "z", "rx", "ry", "rz"}) {
        std::vector<std::vector<double>> t;
        for (const auto& row : rows)
          if (row.detector == d && row.spec.axis == axis)
            t.push_back({row.spec.offset, row.result.docked() ? 1.0 : 0.0,
                         row.result.position_error_mm, row.result.attitude_error_deg});
        std::sort(t.begin(), t.end());
        writeGnuplotTable(out / ("range_" + d + "_" + axis + ".dat"),
                          {"offset", "docked", "position_error_mm", "attitude_error_deg"}, t);
      }
  }
  writeTextFile(out / "arm_figures.gp", gp.str());
  runGnuplotScript(out / "arm_figures.gp");
}

}  // namespace vdock::experiment
