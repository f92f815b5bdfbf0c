// `vdock experiment fitness-turbidity --out DIR [--quick] [--frames N] [--seed S]`: seed 000
// Fig. 9, the fitness of the still marker at 600 mm against turbidity, day and night
// (src/experiment/fitness_turbidity.h).

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <opencv2/core.hpp>

#include "apps/vdock/command.h"
#include "apps/vdock/sharded_run.h"
#include "core/error.h"
#include "experiment/fitness_turbidity.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/shard.h"

namespace vdock::app {
namespace {

struct FitnessTurbidityArgs {
  std::string out;
  bool quick = false;
  int frames = 10;
  uint64_t seed = 1;
  ShardOptions shard;
};

void runFitnessTurbidity(const FitnessTurbidityArgs& a, const CLI::App& cmd) {
  if (!gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");
  cv::setNumThreads(1);  // one core: the speed figures are per core
  FitnessTurbidityOptions o;
  o.recognition.frames = a.frames;
  o.recognition.seed = a.seed;
  if (a.quick) {
    o.ftu = {0, 20, 40, 50.2};
    o.recognition.frames = 2;
    o.recognition.warmup_frames = 2;
  }
  TrialExperiment e;
  e.name = "fitness-turbidity";
  e.trials = fitnessTurbidityConditionCount(o);  // a trial is a (turbidity, lighting) condition
  e.run = [&](const std::vector<int>& ids, const std::filesystem::path&, const EmitRow& emit) {
    const auto start = std::chrono::steady_clock::now();
    size_t next = 0;
    runFitnessTurbidity(
        o,
        [&](const FitnessTurbidityRow& r, int done, int total) {
          std::printf(
              "[%2d/%2d] %5.1f FTU %-5s  seed-faithful F %.3f  RM-GA F %.3f  detected %3.0f %%  "
              "(%.1f s)\n",
              done, total, r.ftu, r.lighting.c_str(), r.result.seed_fitness, r.result.fitness,
              100 * r.result.detection_rate,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
          std::fflush(stdout);
          emit(ids[next++], {{"ftu", experiment::rowNumber(r.ftu)},
                             {"lighting", r.lighting},
                             {"lux", experiment::rowNumber(r.lux)},
                             {"result", recognitionResultJson(r.result)}});
        },
        &ids);
  };
  e.summarise = [&](const std::filesystem::path& out, const std::vector<nlohmann::json>& trials) {
    std::vector<FitnessTurbidityRow> rows;
    for (const auto& t : trials) {
      FitnessTurbidityRow r;
      r.ftu = experiment::rowDouble(t.at("ftu"));
      r.lighting = t.at("lighting").get<std::string>();
      r.lux = experiment::rowDouble(t.at("lux"));
      r.result = recognitionResultFromJson(t.at("result"));
      rows.push_back(r);
    }
    const auto j = writeFitnessTurbidity(out, o, rows);
    std::cout << "seed 000: day 1.3 -> 0.1, night 0.6 -> 0.1 at 50.2 FTU; ours (seed-faithful): "
              << j["ours_seed_faithful"].dump() << "\nwrote " << out.string()
              << "/{results.csv, summary.json, fitness_turbidity.png, "
                 "fitness_turbidity_ratio.png}\n";
  };
  runTrialExperiment(cmd, a.shard, a.out, e);
}

const ExperimentRegistration kFitnessTurbidityReg("fitness-turbidity", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "fitness-turbidity", "Seed 000 Fig. 9: fitness at 600 mm against turbidity, day and night");
  auto a = std::make_shared<FitnessTurbidityArgs>();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_flag("--quick", a->quick, "4 turbidities, 2 frames each (seconds)");
  cmd->add_option("--frames", a->frames, "scored frames per condition")->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", a->seed, "camera noise and RM-GA seed");
  addShardOptions(cmd, &a->shard);
  cmd->callback([a, cmd] { runFitnessTurbidity(*a, *cmd); });
});

}  // namespace
}  // namespace vdock::app
