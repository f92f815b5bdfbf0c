#include "experiment/docking_trials.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/json_file.h"
#include "experiment/docking_plots.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/rendered_stereo_perception.h"
#include "experiment/shard.h"

namespace vdock {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
std::string csvNumber(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

// Wall time of all trials and the simulated time per wall and per CPU second.
void addTimeTotals(const std::vector<DockingTrialOutcome>& trials, nlohmann::json* j) {
  double wall = 0, sim = 0, cpu = 0;
  for (const auto& t : trials) wall += t.wall_s, sim += t.simulated_s, cpu += t.cpu_s;
  (*j)["wall_s"] = wall;
  (*j)["realtime_ratio"] = wall > 0 ? sim / wall : 0.0;
  (*j)["realtime_ratio_cpu"] = cpu > 0 ? sim / cpu : 0.0;
}

nlohmann::json toleranceJson(const DockTolerance& t) {
  return {{"x_mm", t.x_mm}, {"y_mm", t.y_mm}, {"z_mm", t.z_mm}, {"yaw_deg", t.yaw * kDegPerRad}};
}

// The trials whose two verdicts differ: index (key, counted from first), both verdicts, the
// true final pose's offsets from the seat and the failure reason.
nlohmann::json disagreementsJson(const std::vector<DockingTrialOutcome>& trials,
                                 const std::string& key, int first) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& t : trials) {
    if (t.docked == t.docked_by_estimate) continue;
    list.push_back({{key, t.index + first},
                    {"docked", t.docked},
                    {"docked_by_estimate", t.docked_by_estimate},
                    {"final_true_from_seat",
                     {{"x_mm", number(t.final_x_mm - t.scenario.thresholds.approach_end_x_mm)},
                      {"y_mm", number(t.final_y_error_mm)},
                      {"z_mm", number(t.final_z_error_mm)},
                      {"yaw_deg", number(t.final_yaw_error_deg)}}},
                    {"reason", t.failure}});
  }
  return list;
}

void setTimeout(DockingScenario& s, double timeout_s) {
  if (timeout_s <= 0) return;
  s.timeout_s = timeout_s;
  s.thresholds.timeout_s = timeout_s;
}
}  // namespace

std::string dockingFailureReason(const DockingScenario& scenario, const DockingRunResult& result) {
  if (result.docked) return "";
  const auto& log = result.log;
  char b[256];
  if (result.docked_by_estimate && !log.empty()) {
    const RelativePose d = offsetFromSeat(dockSeat(scenario.thresholds), log.back().true_relative);
    std::snprintf(b, sizeof b,
                  "docked by estimate only: true pose outside the tolerance (x %+.0f, y %+.0f, "
                  "z %+.0f mm, yaw %+.1f deg from the seat)",
                  d.x, d.y, d.z, d.yaw * kDegPerRad);
    return b;
  }
  const DockingLogRow* last_estimate = nullptr;
  bool approached = false;
  for (const auto& r : log) {
    if (r.has_estimate) last_estimate = &r;
    if (r.state == DockingState::kDockingApproach) approached = true;
  }
  if (!last_estimate) return "marker never detected";
  const DockingState final_state = result.final_state;
  const DockingState before_abort = log.size() >= 2 ? log[log.size() - 2].state : final_state;
  if (before_abort == DockingState::kSearch || before_abort == DockingState::kLostTarget) {
    std::snprintf(b, sizeof b, "lost the target (last estimate at t = %.1f s)",
                  last_estimate->time_s);
    return b;
  }
  if (before_abort == DockingState::kDockingApproach || approached) {
    const RelativePose& t = log.back().true_relative;
    std::snprintf(b, sizeof b, "approach not completed (true x %.0f mm, y err %.0f, z err %.0f mm)",
                  t.x, t.y - scenario.thresholds.servo_setpoint.y,
                  t.z - scenario.thresholds.servo_setpoint.z);
    return b;
  }
  // Servoing until the timeout: which tolerance held it (fraction of the last 5 s out).
  const DockingThresholds& th = scenario.thresholds;
  int n = 0, out_x = 0, out_y = 0, out_z = 0, out_yaw = 0;
  for (auto it = log.rbegin(); it != log.rend() && it->time_s > log.back().time_s - 5; ++it) {
    if (!it->has_estimate) continue;
    ++n;
    const RelativePose& e = it->estimated;
    out_x += std::abs(e.x - th.servo_setpoint.x) > th.align_tolerance_x_mm;
    out_y += std::abs(e.y - th.servo_setpoint.y) > th.align_tolerance_y_mm;
    out_z += std::abs(e.z - th.servo_setpoint.z) > th.align_tolerance_z_mm;
    out_yaw += std::abs(e.yaw - th.servo_setpoint.yaw) > th.align_tolerance_yaw;
  }
  std::snprintf(b, sizeof b,
                "never aligned (last 5 s out of tolerance: x %d%%, y %d%%, z %d%%, yaw %d%% of "
                "%d estimates)",
                n ? 100 * out_x / n : 0, n ? 100 * out_y / n : 0, n ? 100 * out_z / n : 0,
                n ? 100 * out_yaw / n : 0, n);
  return b;
}

DockingTrialOutcome runDockingTrial(int index, const DockingScenario& scenario, bool keep_log) {
  DockingTrialOutcome o;
  o.index = index;
  o.scenario = scenario;
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = processCpuSeconds();
  RenderedStereoPerception perception(scenario);
  DockingLoop loop(scenario, perception);
  DockingRunResult r = loop.run();
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.cpu_s = processCpuSeconds() - cpu0;
  o.docked = r.docked;
  o.docked_by_estimate = r.docked_by_estimate;
  o.dock_time_s = r.docked ? r.dock_time_s : NAN;
  o.final_state = dockingStateName(r.final_state);
  o.simulated_s = r.simulated_s;
  const double frames = std::max<size_t>(1, r.log.size());
  o.render_ms_per_frame = perception.totalRenderMs() / frames;
  o.estimate_ms_per_frame = perception.totalEstimateMs() / frames;
  int detected = 0;
  for (const auto& row : r.log) detected += row.detected;
  o.detected_fraction = detected / frames;
  o.failure = dockingFailureReason(scenario, r);
  if (!r.log.empty()) {
    const RelativePose& t = r.log.back().true_relative;
    const ServoSetpoint& sp = scenario.thresholds.servo_setpoint;
    o.final_x_mm = t.x;
    o.final_y_error_mm = t.y - sp.y;
    o.final_z_error_mm = t.z - sp.z;
    o.final_yaw_error_deg = (t.yaw - sp.yaw) * kDegPerRad;
  }
  if (keep_log) o.log = std::move(r.log);
  return o;
}

DockingVerdictCounts countDockingVerdicts(const std::vector<DockingTrialOutcome>& trials) {
  DockingVerdictCounts c;
  for (const auto& t : trials) {
    ++c.trials;
    c.docked += t.docked;
    c.docked_by_estimate += t.docked_by_estimate;
    c.estimate_only += t.docked_by_estimate && !t.docked;
    c.truth_only += t.docked && !t.docked_by_estimate;
  }
  return c;
}

void addDockingVerdicts(const DockingVerdictCounts& c, nlohmann::json* j) {
  (*j)["docked"] = c.docked;
  (*j)["docked_by_estimate"] = c.docked_by_estimate;
  (*j)["disagreements"] = c.disagreements();
  (*j)["docked_by_estimate_only"] = c.estimate_only;
  (*j)["docked_by_truth_only"] = c.truth_only;
  (*j)["judged_by"] =
      "docked: the vehicle's true final pose within the scenario's docking.tolerance about the "
      "seat; docked_by_estimate: the state machine entered Docked";
}

std::string dockingTrialsCsv(const std::vector<DockingTrialOutcome>& trials) {
  std::ostringstream c;
  c << "trial,seed,ftu,lux,start_x_mm,start_y_mm,start_z_mm,start_yaw_deg,current_x_mps,"
       "current_y_mps,docked,docked_by_estimate,disagreement,search_heading_error_deg,"
       "dock_time_s,final_state,simulated_s,wall_s,realtime_ratio,cpu_s,"
       "detected_fraction,render_ms_per_frame,estimate_ms_per_frame,final_x_mm,"
       "final_y_error_mm,final_z_error_mm,final_yaw_error_deg,failure\n";
  for (const auto& t : trials) {
    const DockingScenario& s = t.scenario;
    const Eigen::Vector3d p = s.start.p_world_m * 1000.0;
    c << t.index << "," << s.seed << "," << s.turbidity_ftu << "," << csvNumber(s.illuminanceAt(0))
      << "," << csvNumber(p.x()) << "," << csvNumber(p.y()) << "," << csvNumber(p.z()) << ","
      << csvNumber(s.start.yaw * kDegPerRad) << "," << csvNumber(s.current_world_mps.x()) << ","
      << csvNumber(s.current_world_mps.y()) << "," << (t.docked ? 1 : 0) << ","
      << (t.docked_by_estimate ? 1 : 0) << "," << (t.docked != t.docked_by_estimate ? 1 : 0) << ","
      << (s.thresholds.has_search_heading
              ? csvNumber(
                    std::remainder(s.thresholds.search_heading - s.marker_facing_yaw, 2 * M_PI) *
                    kDegPerRad)
              : std::string())
      << "," << csvNumber(t.dock_time_s) << "," << t.final_state << "," << csvNumber(t.simulated_s)
      << "," << csvNumber(t.wall_s) << "," << csvNumber(t.simulated_s / std::max(1e-9, t.wall_s))
      << "," << csvNumber(t.cpu_s) << "," << csvNumber(t.detected_fraction) << ","
      << csvNumber(t.render_ms_per_frame) << "," << csvNumber(t.estimate_ms_per_frame) << ","
      << csvNumber(t.final_x_mm) << "," << csvNumber(t.final_y_error_mm) << ","
      << csvNumber(t.final_z_error_mm) << "," << csvNumber(t.final_yaw_error_deg) << ",\""
      << t.failure << "\"\n";
  }
  return c.str();
}

std::vector<DockingScenario> dockingLightingTrials(const DockingLightingOptions& o) {
  const DockingScenario base = readDockingScenario(o.base_scenario);
  std::vector<DockingScenario> trials;
  for (int i = 0; i < o.trials; ++i) {
    DockingScenario s = base;
    const double f = o.trials > 1 ? static_cast<double>(i) / (o.trials - 1) : 0.0;
    s.illuminance_lux = o.first_lux * std::pow(o.last_lux / o.first_lux, f);
    s.illuminance_schedule.clear();
    s.turbidity_ftu = o.ftu;
    s.seed = base.seed + static_cast<uint64_t>(i);
    s.source = base.source + " [trial " + std::to_string(i + 1) + ", " +
               std::to_string(static_cast<int>(std::lround(s.illuminance_lux))) + " lx]";
    setTimeout(s, o.timeout_s);
    trials.push_back(s);
  }
  return trials;
}

double surveyedDockHeading(double true_facing, double survey_error_deg, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return std::remainder(true_facing + survey_error_deg / kDegPerRad * u(rng), 2 * M_PI);
}

std::vector<DockingScenario> dockingSweepRuns(const DockingSweepOptions& o) {
  const DockingScenario base = readDockingScenario(o.base_scenario);
  std::vector<DockingScenario> runs;
  for (int i = 0; i < o.runs; ++i) {
    std::mt19937_64 rng((o.seed + static_cast<uint64_t>(i)) * 0x9E3779B97F4A7C15ULL + 11);
    std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
    DockingScenario s = base;
    s.seed = o.seed * 1000 + static_cast<uint64_t>(i);
    s.source = base.source + " [sweep run " + std::to_string(i + 1) + "]";
    const Eigen::Vector3d p_mm =
        base.start.p_world_m * 1000.0 + o.start_offset_mm * Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.start = vehicleStateAt(p_mm, base.start.yaw + o.start_yaw_deg / kDegPerRad * u(rng));
    const double heading = M_PI * u(rng);
    s.current_world_mps =
        o.current_mps * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
    s.turbidity_ftu = o.max_ftu * u01(rng);
    s.illuminance_lux = o.min_lux * std::pow(o.max_lux / o.min_lux, u01(rng));
    s.illuminance_schedule.clear();
    // Drawn last, so that the draws above are those of a sweep without a survey error.
    const double surveyed = surveyedDockHeading(base.marker_facing_yaw, o.survey_error_deg, rng);
    if (base.thresholds.has_search_heading) s.thresholds.search_heading = surveyed;
    setTimeout(s, o.timeout_s);
    runs.push_back(s);
  }
  return runs;
}

void writeDockingLightingTrialFolder(const std::filesystem::path& out,
                                     const DockingTrialOutcome& t) {
  if (t.log.empty()) return;
  char name[64];
  std::snprintf(name, sizeof name, "trial_%02d_%.0flx", t.index + 1, t.scenario.illuminanceAt(0));
  const std::filesystem::path dir = out / name;
  std::filesystem::create_directories(dir);
  writeDockingLogCsv(dir / "log.csv", t.log);
  writeDockingPlots(dir, t.scenario, t.log);
  writeJsonFile(dir / "scenario.json", dockingScenarioToJson(t.scenario));
}

nlohmann::json dockingTrialRow(const DockingTrialOutcome& t) {
  using experiment::rowNumber;
  return {{"index", t.index},
          {"docked", t.docked},
          {"docked_by_estimate", t.docked_by_estimate},
          {"dock_time_s", rowNumber(t.dock_time_s)},
          {"final_state", t.final_state},
          {"simulated_s", rowNumber(t.simulated_s)},
          {"wall_s", rowNumber(t.wall_s)},
          {"cpu_s", rowNumber(t.cpu_s)},
          {"detected_fraction", rowNumber(t.detected_fraction)},
          {"render_ms_per_frame", rowNumber(t.render_ms_per_frame)},
          {"estimate_ms_per_frame", rowNumber(t.estimate_ms_per_frame)},
          {"failure", t.failure},
          {"final_x_mm", rowNumber(t.final_x_mm)},
          {"final_y_error_mm", rowNumber(t.final_y_error_mm)},
          {"final_z_error_mm", rowNumber(t.final_z_error_mm)},
          {"final_yaw_error_deg", rowNumber(t.final_yaw_error_deg)}};
}

DockingTrialOutcome dockingTrialFromRow(const nlohmann::json& row, const DockingScenario& s) {
  using experiment::rowDouble;
  DockingTrialOutcome t;
  try {
    t.index = row.at("index").get<int>();
    t.scenario = s;
    t.docked = row.at("docked").get<bool>();
    t.docked_by_estimate = row.at("docked_by_estimate").get<bool>();
    t.dock_time_s = rowDouble(row.at("dock_time_s"));
    t.final_state = row.at("final_state").get<std::string>();
    t.simulated_s = rowDouble(row.at("simulated_s"));
    t.wall_s = rowDouble(row.at("wall_s"));
    t.cpu_s = rowDouble(row.at("cpu_s"));
    t.detected_fraction = rowDouble(row.at("detected_fraction"));
    t.render_ms_per_frame = rowDouble(row.at("render_ms_per_frame"));
    t.estimate_ms_per_frame = rowDouble(row.at("estimate_ms_per_frame"));
    t.failure = row.at("failure").get<std::string>();
    t.final_x_mm = rowDouble(row.at("final_x_mm"));
    t.final_y_error_mm = rowDouble(row.at("final_y_error_mm"));
    t.final_z_error_mm = rowDouble(row.at("final_z_error_mm"));
    t.final_yaw_error_deg = rowDouble(row.at("final_yaw_error_deg"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("docking trial row", "", e.what());
  }
  return t;
}

nlohmann::json writeDockingLighting(const std::filesystem::path& out,
                                    const DockingLightingOptions& o,
                                    const std::vector<DockingTrialOutcome>& trials) {
  std::filesystem::create_directories(out);
  writeTextFile(out / "trials.csv", dockingTrialsCsv(trials));
  std::vector<std::vector<double>> table;
  nlohmann::json times = nlohmann::json::array(), lux = nlohmann::json::array(),
                 failures = nlohmann::json::array();
  double worst = 0;
  for (const auto& t : trials) {
    if (t.docked) worst = std::max(worst, t.dock_time_s);
    times.push_back(number(t.dock_time_s));
    lux.push_back(t.scenario.illuminanceAt(0));
    if (!t.docked)
      failures.push_back(
          {{"trial", t.index + 1}, {"lux", t.scenario.illuminanceAt(0)}, {"reason", t.failure}});
    table.push_back({static_cast<double>(t.index + 1), t.scenario.illuminanceAt(0),
                     t.docked ? t.dock_time_s : NAN, t.docked ? NAN : t.simulated_s});
  }
  writeGnuplotTable(out / "docking_lighting.dat", {"trial", "lux", "dock_time_s", "failed_at_s"},
                    table);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,800 font 'Sans,11'\nset output 'docking_lighting.png'\n"
     << "set multiplot layout 2,1 title 'Consecutive dockings at " << o.ftu
     << " FTU while the light steps from day to night (seed 000 Figs. 10-12)'\n"
     << "set grid\nset xrange [0.5:" << trials.size() + 0.5 << "]\nset xtics 1\n"
     << "set style fill solid 0.6\nset key top right box opaque\n"
     << "set title 'Illuminance per docking (seed 000 Fig. 10; its steps between 1280 and 80 lx "
        "are not given, ours geometric)'\n"
     << "set xlabel 'docking trial'\nset ylabel 'illuminance [lx]'\nset yrange [0:1400]\n"
     << "plot 'docking_lighting.dat' u 1:2:(0.6) w boxes lc rgb '#e0b030' t 'illuminance'\n"
     << "set title 'Docking time per trial'\nset ylabel 'time [s]'\nset yrange [0:"
     << std::max(30.0, trials.empty() ? 30.0 : trials.front().scenario.timeout_s + 2) << "]\n"
     << "plot 'docking_lighting.dat' u 1:3 w lp lw 2 pt 7 ps 1.5 lc rgb '#2060c0' t 'vdock: "
        "docked at',\\\n"
     << " '' u 1:4 w p pt 2 ps 2.5 lw 2 lc rgb '#c02020' t 'vdock: not docked (timeout)',\\\n"
     << " 25 w l dt 2 lw 2 lc rgb '#404040' t 'seed 000: 25 s (80 lx, Fig. 12)',\\\n"
     << " 20 w l dt 3 lw 2 lc rgb '#808080' t 'seed 000: about 20 s (1280 lx, Fig. 11)'\n"
     << "unset multiplot\n";
  writeTextFile(out / "docking_lighting.gp", gp.str());
  runGnuplotScript(out / "docking_lighting.gp");
  // The first (day) and last (night) trial in the style of Figs. 11 and 12.
  for (const DockingTrialOutcome* t : {&trials.front(), &trials.back()})
    writeDockingLightingTrialFolder(out, *t);
  nlohmann::json j;
  j["experiment"] = "docking-lighting";
  j["base_scenario"] = o.base_scenario.string();
  j["ftu"] = o.ftu;
  j["trials"] = trials.size();
  const DockingVerdictCounts verdicts = countDockingVerdicts(trials);
  addDockingVerdicts(verdicts, &j);
  if (!trials.empty()) j["tolerance"] = toleranceJson(trials.front().scenario.dock_tolerance);
  j["dock_time_s"] = times;
  j["lux"] = lux;
  j["worst_dock_time_s"] = verdicts.docked ? nlohmann::json(worst) : nlohmann::json();
  j["within_25_s"] = std::count_if(trials.begin(), trials.end(),
                                   [](const auto& t) { return t.docked && t.dock_time_s <= 25.0; });
  j["failures"] = failures;
  j["disagreeing_trials"] = disagreementsJson(trials, "trial", 1);
  j["seed000"] = {{"trials", 17},
                  {"docked", 17},
                  {"dock_time_s_at_1280_lx", 20},
                  {"dock_time_s_at_80_lx", 25},
                  {"source", "seed 000 §3.2 (Figs. 10-12; 'approximately 20 s', '25 s')"}};
  addTimeTotals(trials, &j);
  writeJsonFile(out / "summary.json", j);
  return j;
}

nlohmann::json writeDockingSweep(const std::filesystem::path& out, const DockingSweepOptions& o,
                                 const std::vector<DockingTrialOutcome>& runs) {
  std::filesystem::create_directories(out);
  writeTextFile(out / "runs.csv", dockingTrialsCsv(runs));
  const DockingScenario base = readDockingScenario(o.base_scenario);
  const Eigen::Vector3d p0 = base.start.p_world_m * 1000.0;
  std::vector<std::vector<double>> ok, bad;
  int docked = 0;
  std::vector<double> times;
  // Bands of 10 FTU.
  const int bands = std::max(1, static_cast<int>(std::ceil(o.max_ftu / 10.0 - 1e-9)));
  std::vector<int> band_runs(bands, 0), band_docked(bands, 0), band_by_estimate(bands, 0);
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& t : runs) {
    const DockingScenario& s = t.scenario;
    const Eigen::Vector3d d = s.start.p_world_m * 1000.0 - p0;
    const std::vector<double> row = {s.turbidity_ftu, d.norm(),
                                     (s.start.yaw - base.start.yaw) * kDegPerRad,
                                     t.docked ? t.dock_time_s : t.simulated_s, s.illuminanceAt(0)};
    (t.docked ? ok : bad).push_back(row);
    const int b = std::min(bands - 1, static_cast<int>(s.turbidity_ftu / 10.0));
    ++band_runs[b];
    band_by_estimate[b] += t.docked_by_estimate;
    if (t.docked) {
      ++docked;
      ++band_docked[b];
      times.push_back(t.dock_time_s);
    } else {
      failures.push_back({{"run", t.index},
                          {"ftu", s.turbidity_ftu},
                          {"lux", s.illuminanceAt(0)},
                          {"start_offset_mm", {d.x(), d.y(), d.z()}},
                          {"start_yaw_offset_deg", (s.start.yaw - base.start.yaw) * kDegPerRad},
                          {"reason", t.failure}});
    }
  }
  writeGnuplotTable(out / "sweep_docked.dat",
                    {"ftu", "offset_mm", "yaw_offset_deg", "time_s", "lux"}, ok);
  writeGnuplotTable(out / "sweep_failed.dat",
                    {"ftu", "offset_mm", "yaw_offset_deg", "time_s", "lux"}, bad);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1300,500 font 'Sans,10'\nset output 'docking_sweep.png'\n"
     << "set grid\nset key top left box opaque font 'Sans,9'\n"
     << "set multiplot layout 1,2 title '" << runs.size() << " seeded docking runs: start +-"
     << o.start_offset_mm << " mm, +-" << o.start_yaw_deg << " deg, current " << o.current_mps
     << " m/s, 0-" << o.max_ftu << " FTU, " << o.min_lux << "-" << o.max_lux << " lx: " << docked
     << " docked'\n"
     << "set title 'Outcome against turbidity and start yaw offset'\n"
     << "set xlabel 'turbidity [FTU]'\nset ylabel 'start yaw offset [deg]'\n"
     << "set xrange [-1:" << o.max_ftu + 1 << "]\nset yrange [" << -o.start_yaw_deg - 2 << ":"
     << o.start_yaw_deg + 8 << "]\n"
     << "plot 'sweep_docked.dat' u 1:3 w p pt 7 ps 1.2 lc rgb '#20a040' t 'docked',\\\n"
     << " 'sweep_failed.dat' u 1:3 w p pt 2 ps 2 lw 2 lc rgb '#c02020' t 'not docked'\n"
     << "set title 'Dock time (docked) or end of run (not docked)'\n"
     << "set ylabel 'time [s]'\nset yrange [0:" << base.timeout_s + 5 << "]\n"
     << "plot 'sweep_docked.dat' u 1:4 w p pt 7 ps 1.2 lc rgb '#20a040' t 'docked at',\\\n"
     << " 'sweep_failed.dat' u 1:4 w p pt 2 ps 2 lw 2 lc rgb '#c02020' t 'not docked (timeout)'\n"
     << "unset multiplot\n";
  writeTextFile(out / "docking_sweep.gp", gp.str());
  runGnuplotScript(out / "docking_sweep.gp");

  nlohmann::json j;
  j["experiment"] = "docking-sweep";
  j["base_scenario"] = o.base_scenario.string();
  j["runs"] = runs.size();
  addDockingVerdicts(countDockingVerdicts(runs), &j);
  j["docked_percent"] = runs.empty() ? 0.0 : 100.0 * docked / runs.size();
  j["tolerance"] = toleranceJson(base.dock_tolerance);
  j["target_percent"] = 95;
  j["settings"] = {{"seed", o.seed},
                   {"start_offset_mm", o.start_offset_mm},
                   {"start_yaw_deg", o.start_yaw_deg},
                   {"current_mps", o.current_mps},
                   {"max_ftu", o.max_ftu},
                   {"survey_error_deg", o.survey_error_deg},
                   {"lux_range", {o.min_lux, o.max_lux}}};
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    j["dock_time_s_median"] = times[times.size() / 2];
    j["dock_time_s_max"] = times.back();
  }
  nlohmann::json by = nlohmann::json::array();
  for (int b = 0; b < bands; ++b)
    by.push_back({{"ftu_from", 10 * b},
                  {"ftu_to", std::min(o.max_ftu, 10.0 * (b + 1))},
                  {"runs", band_runs[b]},
                  {"docked", band_docked[b]},
                  {"docked_by_estimate", band_by_estimate[b]}});
  j["by_turbidity"] = by;
  j["failures"] = failures;
  j["disagreeing_runs"] = disagreementsJson(runs, "run", 0);
  addTimeTotals(runs, &j);
  writeJsonFile(out / "summary.json", j);
  return j;
}

}  // namespace vdock
