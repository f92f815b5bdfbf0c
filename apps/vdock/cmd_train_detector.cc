// `vdock train-detector`: trains the learned connector detector on frames the RGB-D
// simulator renders on the fly (randomised pose over a range wider than seed 003's,
// light from dim to bright, tank and metal texture, sensor noise; labels from the
// known projection), deterministically from --seed, and writes the weights.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"
#include "learn/connector_detector_training.h"
#include "learn/learned_connector_detector.h"
#include "sim/connector_trials.h"
#include "sim/rgbd_renderer.h"
#include "target/connector_model.h"
#include "vision/connector_projection.h"

namespace vdock::app {
namespace {

struct TrainArgs {
  std::string out, connector;
  uint64_t seed = 1;
  int images = 3000;
  ConnectorTrainingOptions training;
  ConnectorTrialRange range;
  TrainArgs() {
    range.standoff_mm = 420.0;
    range.translation_mm = 160.0;
    range.tilt_deg = 20.0;
    range.light_min = 0.1;
    range.light_max = 2.2;
  }
};

const CommandRegistration kTrain("train-detector", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "train-detector",
      "Train the learned connector detector on simulated RGB-D frames (deterministic from --seed)");
  auto a = std::make_shared<TrainArgs>();
  cmd->add_option("--out", a->out, "weights file to write (e.g. data/models/connector_detector.pt)")
      ->required();
  cmd->add_option("--seed", a->seed, "seed of the scenes, the initial weights and the order");
  cmd->add_option("--connector", a->connector, "connector model (JSON); default: seed 003's");
  cmd->add_option("--images", a->images, "frames to render")->check(CLI::Range(2, 1000000));
  cmd->add_option("--epochs", a->training.epochs, "passes over the frames")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--batch", a->training.batch, "images per Adam step")->check(CLI::Range(2, 4096));
  cmd->add_option("--lr", a->training.learning_rate, "Adam learning rate (cosine decay)")
      ->check(CLI::Range(1e-6, 1.0));
  cmd->add_option("--standoff", a->range.standoff_mm, "nominal distance, mm")
      ->check(CLI::Range(100.0, 3000.0));
  cmd->add_option("--translation", a->range.translation_mm, "+-mm on each axis")
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--tilt", a->range.tilt_deg, "+-deg about each axis")
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--light-min", a->range.light_min, "dimmest light level")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--light-max", a->range.light_max, "brightest light level")
      ->check(CLI::Range(0.01, 10.0));
  cmd->callback([a] {
    const ConnectorModel model =
        a->connector.empty() ? seedConnector() : readConnectorModel(a->connector);
    const RgbdRenderer renderer(d435iSensor(640));
    const auto trials = seedRangeConnectorTrials(a->images, a->seed, a->range, model);
    std::mt19937_64 rng(a->seed ^ 0x5eedf00dull);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<ConnectorTrainingImage> images;
    int in_view = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < trials.size(); ++i) {
      ConnectorTrial t = trials[i];
      t.scene.tank_face_offset_mm = 10.0 + 50.0 * unit(rng);
      t.scene.bore_floor_mm = 25.0 + 35.0 * unit(rng);
      const RgbdFrame f = renderer.render(t.scene, t.lighting, t.noise_seed);
      ConnectorTrainingImage im;
      im.net_input = connectorNetInput(f.color);
      im.frame_size = f.color.size();
      im.truth = projectConnector(model, f.T_camera_connector, renderer.sensor().color);
      in_view += im.truth.detected;
      images.push_back(std::move(im));
      if ((i + 1) % 500 == 0 || i + 1 == trials.size())
        std::printf("rendered %zu/%zu frames (%d with the connector in view), %.0f s\n", i + 1,
                    trials.size(), in_view,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      std::fflush(stdout);
    }
    a->training.seed = a->seed;
    const auto result = trainConnectorDetector(
        images, model, a->training, a->out, [&](const ConnectorTrainingProgress& p) {
          std::printf("epoch %d/%d loss %.4f (heat %.4f, regression %.4f) validation %.4f %.0f s\n",
                      p.epoch, a->training.epochs, p.loss, p.heat_loss, p.regression_loss,
                      p.validation_loss, p.seconds);
          std::fflush(stdout);
        });
    const nlohmann::json summary = {
        {"out", a->out},
        {"images", a->images},
        {"in_view", in_view},
        {"epochs", a->training.epochs},
        {"parameters", result.parameters},
        {"final_loss", result.epochs.back().loss},
        {"final_validation_loss", result.epochs.back().validation_loss},
        {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    std::cout << summary.dump() << "\n";
  });
});

}  // namespace
}  // namespace vdock::app
