// `vdock experiment led-optimize --out DIR [--quick] [--ftu F --lux L] [--seed S]`: chooses
// the three LED currents automatically for each water and light and compares the
// recognition with seed 002's hand-picked currents (src/experiment/led_optimize.h).

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "apps/vdock/command.h"
#include "apps/vdock/sharded_run.h"
#include "core/error.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/led_optimize.h"

namespace vdock::app {
namespace {

struct LedOptimizeArgs {
  std::string out;
  bool quick = false;
  double ftu = -1, lux = -1;
  uint64_t seed = 1;
  ShardOptions shard;
};

void runLedOptimize(const LedOptimizeArgs& a, const CLI::App& cmd) {
  if (!gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");
  cv::setNumThreads(1);  // one core: the speed figures are per core
  if ((a.ftu < 0) != (a.lux < 0))
    throw InputError("vdock experiment led-optimize", a.ftu < 0 ? "--ftu" : "--lux",
                     "give both --ftu and --lux (or neither for the default waters)");
  LedOptimizeOptions o;
  o.seed = a.seed;
  o.search.frames = 2;
  o.search.warmup_frames = 2;
  o.evaluation.frames = 4;
  o.evaluation.warmup_frames = 2;
  if (a.ftu >= 0) o.waters = {{a.ftu, a.lux}};
  if (a.quick) {
    if (a.ftu < 0) o.waters = {{8.6, 0}};
    o.step_ma = 8;
    o.rounds = 1;
    o.search_poses = 1;
    o.search.frames = 1;
    o.evaluation_poses = 2;
    o.evaluation.frames = 1;
  }
  TrialExperiment e;
  e.name = "led-optimize";
  e.trials = static_cast<int>(o.waters.size());  // a trial is a water (search + evaluation)
  e.run = [&](const std::vector<int>& ids, const std::filesystem::path&, const EmitRow& emit) {
    const auto start = std::chrono::steady_clock::now();
    runLedOptimize(
        o,
        [&](const std::string& line) {
          std::printf(
              "%s  (%.1f s)\n", line.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
          std::fflush(stdout);
        },
        &ids, [&](int w, const LedOptimizeWaterResult& r) { emit(w, ledOptimizeWaterJson(r)); });
  };
  e.summarise = [&](const std::filesystem::path& out, const std::vector<nlohmann::json>& rows) {
    std::vector<LedOptimizeWaterResult> results;
    for (const auto& r : rows) results.push_back(ledOptimizeWaterFromJson(r));
    writeLedOptimize(out, o, results);
    std::cout << "wrote " << out.string()
              << "/{search.csv, evaluation.csv, summary.json, led_optimize.png}\n";
  };
  runTrialExperiment(cmd, a.shard, a.out, e);
}

const ExperimentRegistration kLedOptimizeReg("led-optimize", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "led-optimize",
      "Choose the LED currents automatically for a water and light (beyond seed 002)");
  auto a = std::make_shared<LedOptimizeArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_flag("--quick", a->quick, "one water, 8 mA grid, one round (seconds)");
  cmd->add_option("--ftu", a->ftu, "turbidity (with --lux; default: 8.6/0, 40/80, 40/1280)")
      ->check(CLI::Range(0.0, 200.0));
  cmd->add_option("--lux", a->lux, "ambient illuminance (with --ftu)")
      ->check(CLI::Range(0.0, 5000.0));
  cmd->add_option("--seed", a->seed, "camera noise and RM-GA seed");
  addShardOptions(cmd, &a->shard);
  cmd->callback([a, cmd] { runLedOptimize(*a, *cmd); });
});

}  // namespace
}  // namespace vdock::app
