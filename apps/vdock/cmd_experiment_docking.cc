// `vdock experiment docking-lighting --out DIR [--quick] [--scenario FILE]` (seed 000 Figs.
// 10-12: 17 consecutive dockings at 40 FTU, 1280 -> 80 lx) and
// `vdock experiment docking-sweep --out DIR [--runs N] [--seed S] [--survey-error-deg E]
// [--quick]` (beyond the seed: random starts +-150 mm / +-20 deg, a 0.1 m/s current, 0-50 FTU,
// a search heading surveyed to +-10 deg) and
// `vdock experiment docking-speed --out DIR [--repeats N] [--hold S] [--scenario FILE ...]`
// (issue 4's speed: 30 s simulated on one core). See src/experiment/docking_trials.h and
// docking_speed.h.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "apps/vdock/command.h"
#include "apps/vdock/sharded_run.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/docking_speed.h"
#include "experiment/docking_trials.h"
#include "experiment/gnuplot_plot.h"

namespace vdock::app {
namespace {

void requireGnuplot() {
  if (!gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");
  cv::setNumThreads(1);  // one core: the speed figures are per core
}

void printTrial(const DockingTrialOutcome& t, int total, double elapsed_s) {
  std::printf(
      "[%3d/%3d] %4.1f FTU %6.0f lx  %-10s %s%s  (%.1f s sim in %.1f s wall, %.2fx; total %.0f "
      "s)%s%s\n",
      t.index + 1, total, t.scenario.turbidity_ftu, t.scenario.illuminanceAt(0),
      t.docked ? "DOCKED" : "NOT docked",
      t.docked ? ("at " + std::to_string(t.dock_time_s).substr(0, 5) + " s").c_str() : "",
      t.docked == t.docked_by_estimate
          ? ""
          : (t.docked_by_estimate ? " [the estimate says docked]" : " [the estimate says not]"),
      t.simulated_s, t.wall_s, t.simulated_s / std::max(1e-9, t.wall_s), elapsed_s,
      t.failure.empty() ? "" : ": ", t.failure.c_str());
  std::fflush(stdout);
}

// The docking trials of `scenarios` as a sharded experiment (sharded_run.h): a progress line
// per trial; `keep_log(i)` says which trials keep their log and write their folder
// (`folder`), `summarise` writes the results from the outcomes in trial order.
TrialExperiment dockingTrials(
    const std::string& name, const std::vector<DockingScenario>& scenarios,
    const std::function<bool(size_t)>& keep_log,
    const std::function<void(const std::filesystem::path&, const DockingTrialOutcome&)>& folder,
    const std::function<void(const std::filesystem::path&,
                             const std::vector<DockingTrialOutcome>&)>& summarise) {
  TrialExperiment e;
  e.name = name;
  e.trials = static_cast<int>(scenarios.size());
  e.run = [&scenarios, keep_log, folder](const std::vector<int>& ids,
                                         const std::filesystem::path& files, const EmitRow& emit) {
    const auto start = std::chrono::steady_clock::now();
    for (int i : ids) {
      const DockingTrialOutcome t = runDockingTrial(i, scenarios[i], keep_log(i));
      printTrial(t, static_cast<int>(scenarios.size()),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      if (folder) folder(files, t);
      emit(i, dockingTrialRow(t));
    }
  };
  e.summarise = [&scenarios, summarise](const std::filesystem::path& out,
                                        const std::vector<nlohmann::json>& rows) {
    std::vector<DockingTrialOutcome> trials;
    for (size_t i = 0; i < rows.size(); ++i)
      trials.push_back(dockingTrialFromRow(rows[i], scenarios[i]));
    summarise(out, trials);
  };
  return e;
}

struct LightingArgs {
  std::string out, scenario = "data/scenarios/pool_40ftu_1280lx.json";
  bool quick = false;
  ShardOptions shard;
};

void runLighting(const LightingArgs& a, const CLI::App& cmd) {
  requireGnuplot();
  DockingLightingOptions o;
  o.base_scenario = a.scenario;
  if (a.quick) {
    o.trials = 2;
    o.timeout_s = 6;
  }
  const auto scenarios = dockingLightingTrials(o);
  // The first and last trials keep their logs and plots (brightest and darkest).
  const auto e = dockingTrials(
      "docking-lighting", scenarios, [&](size_t i) { return i == 0 || i + 1 == scenarios.size(); },
      writeDockingLightingTrialFolder,
      [&](const std::filesystem::path& out, const std::vector<DockingTrialOutcome>& trials) {
        const auto j = writeDockingLighting(out, o, trials);
        std::cout << j["docked"].get<int>() << " of " << j["trials"].get<int>()
                  << " docked by the true pose (seed 000: 17 of 17), "
                  << j["within_25_s"].get<int>() << " within 25 s; by the estimate "
                  << j["docked_by_estimate"].get<int>() << ", disagreements "
                  << j["disagreements"].get<int>() << "; dock times " << j["dock_time_s"].dump()
                  << " s\nwrote " << out.string()
                  << "/{trials.csv, summary.json, docking_lighting.png, trial_*/}\n";
      });
  runTrialExperiment(cmd, a.shard, a.out, e);
}

struct SweepArgs {
  std::string out, scenario = "data/scenarios/pool_40ftu_1280lx.json";
  int runs = 100;
  uint64_t seed = 1;
  bool quick = false;
  bool write_scenarios = false;
  double timeout_s = 0;
  double survey_error_deg = 10;
  ShardOptions shard;
};

void runSweep(const SweepArgs& a, const CLI::App& cmd) {
  requireGnuplot();
  DockingSweepOptions o;
  o.base_scenario = a.scenario;
  o.runs = a.runs;
  o.seed = a.seed;
  o.timeout_s = a.timeout_s;
  o.survey_error_deg = a.survey_error_deg;
  if (a.quick) {
    o.runs = 2;
    o.timeout_s = 6;
  }
  const auto scenarios = dockingSweepRuns(o);
  if (a.write_scenarios) {
    // Each run as a scenario file, for `vdock dock --scenario DIR/run_NN.json` (no runs).
    std::filesystem::create_directories(a.out);
    for (size_t i = 0; i < scenarios.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "run_%02zu.json", i);
      writeJsonFile(std::filesystem::path(a.out) / name, dockingScenarioToJson(scenarios[i]));
    }
    std::printf("wrote %zu scenarios to %s/run_NN.json (NN = the run index of runs.csv)\n",
                scenarios.size(), a.out.c_str());
    return;
  }
  auto e = dockingTrials(
      "docking-sweep", scenarios, [](size_t) { return false; }, {},
      [&](const std::filesystem::path& out, const std::vector<DockingTrialOutcome>& runs) {
        const auto j = writeDockingSweep(out, o, runs);
        if (runs.size() < scenarios.size()) return;  // results so far (every 10 runs)
        const auto docked =
            std::count_if(runs.begin(), runs.end(), [](const auto& t) { return t.docked; });
        std::printf(
            "%ld of %zu docked by the true pose (%.1f %%; target >= 95 %%); by the estimate %d, "
            "disagreements %d\nwrote %s/{runs.csv, summary.json, docking_sweep.png}\n",
            static_cast<long>(docked), runs.size(), j["docked_percent"].get<double>(),
            j["docked_by_estimate"].get<int>(), j["disagreements"].get<int>(),
            out.string().c_str());
      });
  // Results so far, so a long sweep can be stopped and still reported.
  e.checkpoint_every = 10;
  runTrialExperiment(cmd, a.shard, a.out, e);
}

struct SpeedArgs {
  std::string out;
  std::vector<std::string> scenarios;
  int repeats = 3;
  double hold_s = 30;
  bool no_docks = false;
  bool quick = false;
};

void runSpeed(const SpeedArgs& a) {
  requireGnuplot();
  DockingSpeedOptions o;
  if (!a.scenarios.empty()) o.scenarios.assign(a.scenarios.begin(), a.scenarios.end());
  o.repeats = a.repeats;
  o.hold_s = a.hold_s;
  o.docks = !a.no_docks;
  if (a.quick) {
    o.scenarios.resize(1);
    o.repeats = 1;
    o.hold_s = 2;
    o.docks = false;
  }
  const auto start = std::chrono::steady_clock::now();
  const auto runs = runDockingSpeed(o, [&](const DockingSpeedRun& r, size_t total) {
    const DockingTrialOutcome& t = r.outcome;
    std::printf(
        "[%3d/%3zu] %-22s %-4s %5.1f s sim in %5.2f s CPU (%.2fx), %5.2f s wall (%.2fx); "
        "render %.2f, estimate %.2f ms a frame%s (total %.0f s)\n",
        t.index + 1, total, r.scenario.c_str(), r.kind.c_str(), t.simulated_s, t.cpu_s,
        t.simulated_s / std::max(1e-9, t.cpu_s), t.wall_s, t.simulated_s / std::max(1e-9, t.wall_s),
        t.render_ms_per_frame, t.estimate_ms_per_frame, t.docked ? ", docked" : "",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::fflush(stdout);
  });
  const auto j = writeDockingSpeed(a.out, o, runs);
  for (const auto& g : j["groups"])
    std::printf(
        "%-22s %-4s median %.2fx real time on one core (CPU; min %.2f, max %.2f; wall "
        "%.2fx)%s\n",
        g["scenario"].get<std::string>().c_str(), g["kind"].get<std::string>().c_str(),
        g["realtime_ratio_cpu_median"].get<double>(), g["realtime_ratio_cpu_min"].get<double>(),
        g["realtime_ratio_cpu_max"].get<double>(), g["realtime_ratio_median"].get<double>(),
        g["meets_target"].get<bool>() ? "" : "  BELOW the target");
  std::printf(
      "target %.1fx: %s\nwrote %s/{runs.csv, summary.json, docking_speed.png}\n", o.target_ratio,
      j["all_groups_meet_target"].get<bool>() ? "met by every group" : "NOT met", a.out.c_str());
}

const ExperimentRegistration kSpeed("docking-speed", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "docking-speed",
      "Issue 4's speed: 30 s runs holding on the marker and the shipped docks, one core");
  auto a = std::make_shared<SpeedArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--scenario", a->scenarios,
                  "docking scenarios (default: the three of data/scenarios/)");
  cmd->add_option("--repeats", a->repeats, "runs of each kind per scenario (default 3)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--hold", a->hold_s, "simulated seconds of each hold run (default 30)")
      ->check(CLI::Range(0.5, 3600.0));
  cmd->add_flag("--no-docks", a->no_docks, "only the hold runs");
  cmd->add_flag("--quick", a->quick, "one hold run of 2 s of the first scenario");
  cmd->callback([a] { runSpeed(*a); });
});

const ExperimentRegistration kLighting("docking-lighting", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "docking-lighting", "Seed 000 Figs. 10-12: 17 dockings at 40 FTU, 1280 -> 80 lx");
  auto a = std::make_shared<LightingArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--scenario", a->scenario, "base docking scenario (start, marker, controller)");
  cmd->add_flag("--quick", a->quick, "2 trials (1280 and 80 lx) of 6 s (seconds)");
  addShardOptions(cmd, &a->shard);
  cmd->callback([a, cmd] { runLighting(*a, *cmd); });
});

const ExperimentRegistration kSweep("docking-sweep", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "docking-sweep",
      "Seeded dockings from random starts (+-150 mm, +-20 deg), 0.1 m/s current, 0-50 FTU");
  auto a = std::make_shared<SweepArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--scenario", a->scenario, "base docking scenario (start, marker, controller)");
  cmd->add_option("--runs", a->runs, "number of runs (default 100)")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "seed of the random starts, currents and waters");
  cmd->add_option("--timeout", a->timeout_s, "per-run timeout in s (default: the scenario's)")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--survey-error-deg", a->survey_error_deg,
                  "bound of the uniform error of the surveyed dock heading the search holds "
                  "(default 10; 0: the dock's true facing)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_flag("--quick", a->quick, "2 runs of 6 s (seconds)");
  cmd->add_flag("--write-scenarios", a->write_scenarios,
                "only write each run's scenario as OUT/run_NN.json (for vdock dock), run nothing");
  addShardOptions(cmd, &a->shard);
  cmd->callback([a, cmd] { runSweep(*a, *cmd); });
});

}  // namespace
}  // namespace vdock::app
