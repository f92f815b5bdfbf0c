// `vdock experiment arm-position|arm-pose|arm-time|arm-range --out DIR`: closed-loop
// docking of the Aubo-i10 onto the refuelling connector (src/experiment/arm_experiment.h)
// at the platform poses of seed 003's Tables A1, A2, A3, or swept one axis at a time out
// to +-20 cm and +-15 deg. Each writes results.csv (a row per trial and detector),
// summary.json ({"<detector>": {"trials", "docked", "position_error_mm_mean",
// "attitude_error_deg_mean", "dock_time_s_mean", ...}, "seed_003": {...}, "setup": {...}}),
// the gnuplot figures (Figs. 8-11 of the seed) with their data and script.

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "apps/vdock/sharded_run.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "experiment/arm_experiment.h"
#include "experiment/connector_detectors.h"
#include "geometry/se3.h"

#if __has_include("learn/learned_connector_detector.h")
#include "learn/learned_connector_detector.h"
#define VDOCK_ARM_HAS_LEARNED_DETECTOR 1
#endif

namespace vdock::app {
namespace {

using namespace vdock::experiment;

#ifdef VDOCK_ARM_HAS_LEARNED_DETECTOR
// The learned detector of src/learn (when the build has that layer), with its committed
// weights (defaultConnectorDetectorPath); loading fails with an InputError naming the file.
const ConnectorDetectorRegistration kLearnedDetector("learned", [](const ConnectorModel& model) {
  const LearnedConnectorDetector detector =
      LearnedConnectorDetector::load(defaultConnectorDetectorPath());
  return ConnectorDetectorFn(
      [detector, model](const cv::Mat& bgr) { return detector.detect(bgr, model); });
});
#endif

enum class ArmExperimentKind { kPosition, kPose, kTime, kRange };

struct ArmExperimentArgs {
  std::string out, detectors, table, arm = "data/seed003/arm.json", hand_eye;
  std::string origin_table = "data/seed003/table_A1.csv";
  std::string frames;
  bool quick = false;
  uint64_t seed = 1;
  double start_distance_mm = 300.0;
  ShardOptions shard;
};

std::string defaultTable(ArmExperimentKind kind) {
  switch (kind) {
    case ArmExperimentKind::kPose:
      return "data/seed003/table_A2.csv";
    case ArmExperimentKind::kTime:
      return "data/seed003/table_A3.csv";
    default:
      return "data/seed003/table_A1.csv";
  }
}

std::string progressLine(const ArmTrialRow& row) {
  std::ostringstream o;
  const ArmDockingResult& r = row.result;
  o << std::fixed << row.spec.label << " " << row.detector << ": "
    << (r.docked() ? "docked" : outcomeName(r.outcome));
  if (r.estimated)
    o << std::setprecision(2) << ", position error " << r.position_error_mm << " mm, attitude "
      << std::setprecision(3) << r.attitude_error_deg << " deg";
  if (r.docked())
    o << std::setprecision(2) << ", lateral " << r.lateral_mm << " mm, dock time " << r.dock_time_s
      << " s";
  o << std::setprecision(1) << ", perception " << r.perception_ms << " ms ("
    << r.first_perception_cpu_ms + r.standoff_perception_cpu_ms << " ms CPU)";
  if (!r.docked()) o << " (" << r.failure << ")";
  return o.str();
}

void runArmExperiment(ArmExperimentKind kind, const ArmExperimentArgs& a, const CLI::App& cmd) {
  const std::filesystem::path out(a.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(a.out, "", "cannot create output folder: " + ec.message());
  std::vector<std::string> detectors;
  if (a.detectors.empty()) {
    for (const auto& n : connectorDetectorNames())
      if (n.rfind("test_", 0) != 0) detectors.push_back(n);
  } else {
    detectors = parseDetectorList(a.detectors);
  }
  const std::string table = kind == ArmExperimentKind::kRange ? a.origin_table
                            : a.table.empty()                 ? defaultTable(kind)
                                                              : a.table;
  const std::vector<SeedDockingRow> seed_rows = readSeedDockingTable(table);
  const ArmModel arm_true = readArmModel(a.arm);
  ArmRigOptions rig_options;
  rig_options.seed = a.seed;
  rig_options.start_distance_mm = a.start_distance_mm;
  if (!a.hand_eye.empty()) {
    const nlohmann::json j = readJsonFile(a.hand_eye);
    rig_options.calibrate_hand_eye = false;
    rig_options.given_T_flange_camera = requirePose(j, "T_flange_camera", a.hand_eye);
  }
  // The origin (start joint set) is taught on the nominal pose: Table A1's first row
  // (also A3's; A2 starts off it).
  const ArmRig rig = makeArmRig(
      arm_true, readSeedDockingTable(a.origin_table).front().T_base_connector, rig_options);

  std::vector<ArmTrialSpec> specs;
  std::string name;
  ArmFigureKind figures = ArmFigureKind::kPosition;
  switch (kind) {
    case ArmExperimentKind::kPosition:
      name = "arm-position";
      specs = tableTrials(seed_rows, "A1");
      break;
    case ArmExperimentKind::kPose:
      name = "arm-pose";
      specs = tableTrials(seed_rows, "A2");
      figures = ArmFigureKind::kPose;
      break;
    case ArmExperimentKind::kTime:
      name = "arm-time";
      specs = tableTrials(seed_rows, "A3");
      figures = ArmFigureKind::kTime;
      break;
    case ArmExperimentKind::kRange:
      name = "arm-range";
      specs = a.quick ? rangeTrials(rig.T_base_connector_nominal, 200.0, 100.0, 15.0, 7.5)
                      : rangeTrials(rig.T_base_connector_nominal, 200.0, 25.0, 15.0, 2.5);
      figures = ArmFigureKind::kRange;
      break;
  }
  std::vector<SeedDockingRow> table_rows = seed_rows;
  if (a.quick && kind != ArmExperimentKind::kRange) {
    specs.resize(std::min<size_t>(specs.size(), 2));
    table_rows.resize(std::min<size_t>(table_rows.size(), 2));
  }
  std::string detector_text;
  for (const auto& d : detectors) detector_text += (detector_text.empty() ? "" : ", ") + d;
  std::cout << "experiment " << name << ": " << specs.size() << " platform poses x "
            << detectors.size() << " detector(s) (" << detector_text << "), table " << table << "\n"
            << std::flush;
  if (rig.hand_eye.ok)
    std::cout << std::fixed << std::setprecision(3) << "hand-eye (simulated, "
              << rig.hand_eye.motions_used << " motion pairs): mount error "
              << rig.hand_eye.position_error_mm << " mm, " << rig.hand_eye.rotation_error_deg
              << " deg\n"
              << std::defaultfloat << std::flush;
  TrialExperiment e;
  e.name = name;
  e.trials = static_cast<int>(specs.size());  // a trial is a platform pose, every detector
  e.run = [&](const std::vector<int>& ids, const std::filesystem::path&, const EmitRow& emit) {
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json pending = nlohmann::json::array();
    size_t next = 0;
    runArmTrials(
        rig, specs, detectors, a.seed,
        [&](const ArmTrialRow& row, int done, int total) {
          const double s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::cout << "[" << done << "/" << total << ", " << std::fixed << std::setprecision(0)
                    << s << " s] " << std::defaultfloat << progressLine(row) << "\n"
                    << std::flush;
          pending.push_back(armTrialRowJson(row));
          if (pending.size() == detectors.size()) {  // the pose's last detector
            emit(ids[next++], pending);
            pending = nlohmann::json::array();
          }
        },
        a.frames, &ids);
  };
  e.summarise = [&](const std::filesystem::path& out, const std::vector<nlohmann::json>& trials) {
    std::vector<ArmTrialRow> rows;
    for (size_t i = 0; i < trials.size(); ++i)
      for (const auto& r : trials[i]) rows.push_back(armTrialRowFromJson(r, specs[i]));
    writeTextFile(out / "results.csv",
                  armResultsCsv(rows, rig.knowledge.connector.slotSymmetryDeg()));

    nlohmann::json summary = armDetectorSummary(rows, detectors);
    if (kind != ArmExperimentKind::kRange)
      summary["seed_003"] = seedTableSummary(table_rows);
    else
      summary["range"] = armRangeSummary(rows, detectors);
    const DockingTolerances tol = dockingTolerancesFor(rig.knowledge.connector);
    const Eigen::Vector3d p_nominal = rig.T_base_connector_nominal.translation();
    summary["setup"] = {
        {"experiment", name},
        {"table", kind == ArmExperimentKind::kRange ? "" : table},
        {"origin_table", a.origin_table},
        {"arm", a.arm},
        {"seed", a.seed},
        {"quick", a.quick},
        {"start_joints_rad", std::vector<double>(rig.q_start.data(), rig.q_start.data() + 6)},
        {"start_distance_mm", a.start_distance_mm},
        {"nominal_position_mm", {p_nominal.x(), p_nominal.y(), p_nominal.z()}},
        {"hand_eye",
         rig.hand_eye.ok
             ? nlohmann::json{{"method", "park-martin on simulated stations"},
                              {"motions_used", rig.hand_eye.motions_used},
                              {"mount_position_error_mm", rig.hand_eye.position_error_mm},
                              {"mount_rotation_error_deg", rig.hand_eye.rotation_error_deg}}
             : nlohmann::json{{"method", "given"}, {"file", a.hand_eye}}},
        {"tolerances",
         {{"lateral_mm", tol.lateral_mm},
          {"tilt_deg", tol.tilt_deg},
          {"slot_angle_deg", tol.slot_angle_deg},
          {"axial_mm", tol.axial_mm}}},
        {"standoff_mm", rig.knowledge.planner.standoff_mm},
        {"insertion_depth_mm", rig.knowledge.planner.insertion_depth_mm},
        {"approach_tool_speed_mm_s", rig.knowledge.approach_tool_speed_mm_s},
        {"insertion_tool_speed_mm_s", rig.knowledge.insertion_tool_speed_mm_s},
        {"light_level", rig.world.lighting.level},
        {"camera", "D435i colour 640x480, fx = fy = 613.8, depth aligned"},
        {"errors",
         "final estimate (re-detected at the stand-off) against the platform pose; "
         "attitude up to the slot symmetry; means over trials with an estimate"},
        {"dock_time",
         "approach + insertion trajectory time + perception time; mean over docked "
         "trials"}};
    writeJsonFile(out / "summary.json", summary);
    writeArmFigures(out, figures, rows, detectors,
                    kind == ArmExperimentKind::kRange ? std::vector<SeedDockingRow>{} : table_rows);
    std::cout << "wrote " << (out / "results.csv").string() << ", summary.json and figures\n";
    for (const auto& d : detectors) {
      const auto& s = summary[d];
      std::cout << d << ": docked " << s["docked"] << "/" << s["trials"] << ", position error mean "
                << s["position_error_mm_mean"] << " mm, attitude error mean "
                << s["attitude_error_deg_mean"] << " deg, dock time mean " << s["dock_time_s_mean"]
                << " s, perception per frame " << s["perception_ms_per_frame_mean"] << " ms (CPU "
                << s["perception_cpu_ms_per_frame_mean"] << " ms)\n";
    }
  };
  runTrialExperiment(cmd, a.shard, a.out, e);
}

void addArmExperiment(CLI::App& experiment, const std::string& name, const std::string& help,
                      ArmExperimentKind kind) {
  auto* cmd = experiment.add_subcommand(name, help);
  auto a = std::make_shared<ArmExperimentArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--detectors", a->detectors,
                  "comma-separated detectors, e.g. classic,learned (default: every detector in "
                  "this build)");
  if (kind != ArmExperimentKind::kRange)
    cmd->add_option("--table", a->table,
                    "the seed table of platform poses (default " + defaultTable(kind) + ")");
  cmd->add_option("--origin-table", a->origin_table,
                  "the seed table whose first row is the nominal pose: the start joint set "
                  "and, for arm-range, the centre of the sweep");
  cmd->add_option("--arm", a->arm, "true flange mounts of the simulated arm (JSON)");
  cmd->add_option("--hand-eye", a->hand_eye,
                  "a JSON file with T_flange_camera (e.g. vdock handeye's output) to use instead "
                  "of the simulated hand-eye calibration");
  cmd->add_option("--start-distance", a->start_distance_mm,
                  "tool tip distance before the nominal connector at the start, mm")
      ->check(CLI::Range(150.0, 800.0));
  cmd->add_flag("--quick", a->quick,
                kind == ArmExperimentKind::kRange ? "coarse sweep (100 mm, 7.5 deg steps)"
                                                  : "the first two table rows only");
  cmd->add_option("--save-frames", a->frames,
                  "write every trial's rendered frames and detection overlays to this folder");
  cmd->add_option("--seed", a->seed, "seed of the hand-eye session, render noise and textures");
  addShardOptions(cmd, &a->shard);
  cmd->callback([a, kind, cmd] { runArmExperiment(kind, *a, *cmd); });
}

const ExperimentRegistration kArmPosition("arm-position", [](CLI::App& e) {
  addArmExperiment(e, "arm-position",
                   "Arm docking at seed 003 Table A1's platform positions (Figs. 8, 9)",
                   ArmExperimentKind::kPosition);
});
const ExperimentRegistration kArmPose("arm-pose", [](CLI::App& e) {
  addArmExperiment(e, "arm-pose", "Arm docking at seed 003 Table A2's platform poses (Fig. 10)",
                   ArmExperimentKind::kPose);
});
const ExperimentRegistration kArmTime("arm-time", [](CLI::App& e) {
  addArmExperiment(e, "arm-time", "Arm docking times at seed 003 Table A3's poses (Fig. 11)",
                   ArmExperimentKind::kTime);
});
const ExperimentRegistration kArmRange("arm-range", [](CLI::App& e) {
  addArmExperiment(e, "arm-range",
                   "Arm docking success range: the platform swept to +-20 cm and +-15 deg",
                   ArmExperimentKind::kRange);
});

}  // namespace
}  // namespace vdock::app
