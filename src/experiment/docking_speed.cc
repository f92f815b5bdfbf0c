#include "experiment/docking_speed.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"

namespace vdock {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ratio(double simulated_s, double spent_s) {
  return spent_s > 0 ? simulated_s / spent_s : 0.0;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

DockingScenario dockingHoldScenario(const DockingScenario& scenario, double hold_s) {
  DockingScenario s = scenario;
  s.timeout_s = hold_s;
  s.thresholds.timeout_s = hold_s;
  // More aligned periods than the run has: the approach never starts.
  s.thresholds.align_periods = std::numeric_limits<int>::max();
  s.source = scenario.source + " [hold " + fmt(hold_s) + " s]";
  return s;
}

std::vector<DockingSpeedRun> runDockingSpeed(
    const DockingSpeedOptions& o,
    const std::function<void(const DockingSpeedRun&, size_t total)>& progress) {
  struct Planned {
    std::string name, kind;
    DockingScenario scenario;
  };
  std::vector<Planned> plan;
  for (const auto& path : o.scenarios) {
    const DockingScenario s = readDockingScenario(path);
    const std::string name = path.stem().string();
    plan.push_back({name, "hold", dockingHoldScenario(s, o.hold_s)});
    if (o.docks) plan.push_back({name, "dock", s});
  }
  const size_t total = plan.size() * static_cast<size_t>(std::max(0, o.repeats));
  std::vector<DockingSpeedRun> runs;
  for (int r = 0; r < o.repeats; ++r)
    for (const Planned& p : plan) {
      DockingSpeedRun run;
      run.scenario = p.name;
      run.kind = p.kind;
      run.repeat = r;
      run.outcome = runDockingTrial(static_cast<int>(runs.size()), p.scenario, false);
      runs.push_back(run);
      if (progress) progress(runs.back(), total);
    }
  return runs;
}

nlohmann::json writeDockingSpeed(const std::filesystem::path& out, const DockingSpeedOptions& o,
                                 const std::vector<DockingSpeedRun>& runs) {
  std::filesystem::create_directories(out);
  std::ostringstream csv;
  csv << "scenario,kind,repeat,simulated_s,wall_s,cpu_s,realtime_ratio,realtime_ratio_cpu,"
         "render_ms_per_frame,estimate_ms_per_frame,detected_fraction,docked,dock_time_s,"
         "final_state\n";
  for (const auto& run : runs) {
    const DockingTrialOutcome& t = run.outcome;
    csv << run.scenario << "," << run.kind << "," << run.repeat << "," << fmt(t.simulated_s) << ","
        << fmt(t.wall_s) << "," << fmt(t.cpu_s) << "," << fmt(ratio(t.simulated_s, t.wall_s)) << ","
        << fmt(ratio(t.simulated_s, t.cpu_s)) << "," << fmt(t.render_ms_per_frame) << ","
        << fmt(t.estimate_ms_per_frame) << "," << fmt(t.detected_fraction) << ","
        << (t.docked ? 1 : 0) << "," << fmt(t.dock_time_s) << "," << t.final_state << "\n";
  }
  writeTextFile(out / "runs.csv", csv.str());

  // Groups in the order of their first run.
  std::vector<std::pair<std::string, std::string>> order;
  std::map<std::pair<std::string, std::string>, std::vector<const DockingTrialOutcome*>> groups;
  for (const auto& run : runs) {
    const auto key = std::make_pair(run.scenario, run.kind);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&run.outcome);
  }
  nlohmann::json j;
  j["experiment"] = "docking-speed";
  j["issue_target"] = {
      {"text", "a docking run of 30 s simulated time in <= 10 s of wall time on one core (>= 3x)"},
      {"realtime_ratio", o.target_ratio}};
  j["hold_s"] = o.hold_s;
  j["repeats"] = o.repeats;
  j["threads"] = cv::getNumThreads();  // OpenCV's; the command sets 1: the figure is per core
  nlohmann::json gs = nlohmann::json::array();
  std::ostringstream dat;
  dat << "# index median_ratio_cpu min max median_ratio_wall label\n";
  bool all_meet = !order.empty();
  double worst_median = std::numeric_limits<double>::infinity();
  double top = o.target_ratio;
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& g = groups[order[i]];
    std::vector<double> rc, rw, wall, cpu, sim, render, estimate;
    int docked = 0;
    for (const DockingTrialOutcome* t : g) {
      rc.push_back(ratio(t->simulated_s, t->cpu_s));
      rw.push_back(ratio(t->simulated_s, t->wall_s));
      wall.push_back(t->wall_s);
      cpu.push_back(t->cpu_s);
      sim.push_back(t->simulated_s);
      render.push_back(t->render_ms_per_frame);
      estimate.push_back(t->estimate_ms_per_frame);
      docked += t->docked;
    }
    const double med = median(rc);
    const auto [lo, hi] = std::minmax_element(rc.begin(), rc.end());
    const bool meets = med >= o.target_ratio;
    all_meet = all_meet && meets;
    worst_median = std::min(worst_median, med);
    top = std::max({top, *hi, *std::max_element(rw.begin(), rw.end())});
    const double est_render = median(render) > 0 ? median(estimate) / median(render) : NAN;
    gs.push_back({{"scenario", order[i].first},
                  {"kind", order[i].second},
                  {"runs", g.size()},
                  {"docked", docked},
                  {"simulated_s_median", median(sim)},
                  {"wall_s_median", median(wall)},
                  {"cpu_s_median", median(cpu)},
                  {"realtime_ratio_cpu_median", med},
                  {"realtime_ratio_cpu_min", *lo},
                  {"realtime_ratio_cpu_max", *hi},
                  {"realtime_ratio_median", median(rw)},
                  {"render_ms_per_frame_median", median(render)},
                  {"estimate_ms_per_frame_median", median(estimate)},
                  {"estimate_to_render",
                   std::isfinite(est_render) ? nlohmann::json(est_render) : nlohmann::json()},
                  {"meets_target", meets}});
    dat << i << " " << fmt(med) << " " << fmt(*lo) << " " << fmt(*hi) << " " << fmt(median(rw))
        << " " << gnuplotQuoted(order[i].first + " " + order[i].second) << "\n";
  }
  j["groups"] = gs;
  j["worst_group_median_ratio_cpu"] =
      std::isfinite(worst_median) ? nlohmann::json(worst_median) : nlohmann::json();
  j["all_groups_meet_target"] = all_meet;
  writeJsonFile(out / "summary.json", j);

  writeTextFile(out / "docking_speed.dat", dat.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,600 font ',11'\n"
     << "set output 'docking_speed.png'\n"
     << "set title "
     << gnuplotQuoted("Docking speed, one core: simulated s per CPU s (median of " +
                      std::to_string(o.repeats) + ", bars min-max); hold = " + fmt(o.hold_s) +
                      " s servoing on the marker")
     << "\n"
     << "set ylabel 'simulated time / CPU time (x real time)'\n"
     << "set termoption noenhanced\n"
     << "set yrange [0:" << fmt(1.25 * top) << "]\nset xrange [-0.6:" << order.size() - 0.4 << "]\n"
     << "set xtics rotate by -20\nset grid ytics\nset key top right horizontal opaque box\n"
     << "set style fill solid 0.5 border -1\nset boxwidth 0.6\n"
     << "plot 'docking_speed.dat' u 1:2:xtic(6) w boxes lc rgb '#3070b0' t 'median (CPU)',\\\n"
     << "     '' u 1:2:3:4 w yerrorbars lc rgb 'black' pt 0 t 'min-max (CPU)',\\\n"
     << "     '' u 1:5 w p pt 7 ps 1.2 lc rgb '#e07020' t 'median (wall clock)',\\\n"
     << "     " << o.target_ratio << " w l lw 2 dt 2 lc rgb '#c02020' t 'issue target "
     << fmt(o.target_ratio) << "x'\n";
  writeTextFile(out / "docking_speed.gp", gp.str());
  runGnuplotScript(out / "docking_speed.gp");
  return j;
}

}  // namespace vdock
