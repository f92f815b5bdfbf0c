// `vdock train-detector`: trains the learned connector detector on a mix of
//  - frames the RGB-D simulator renders on the fly (randomised pose over a range wider
//    than seed 003's, light from dim to bright, tank and metal texture, sensor noise),
//    a fraction --randomize of them with domain randomisation (sim/rgbd_randomization.h:
//    materials, tank faces, light direction, white balance, exposure, blur, noise,
//    cut-outs, a tool bar), labels from the known projection;
//  - with --cycles DIR, the views of a path-traced training set (tools/cycles/rgbd; NOT
//    the validation set), each --cycles-repeat times per epoch, labelled by projecting
//    the connector with their truth.json pose. DIR is either a set in the Cycles format
//    (colour images) or its compact form written by --pack-cycles (the network's input
//    images, vNNNN_net.png, named by a "net_input" field in truth.json);
// deterministically from --seed, and writes the weights. `--cycles SRC --pack-cycles
// DST` only writes the compact form of SRC (camera.yaml, connector.json, truth.json and
// the net inputs) and trains nothing. Bad input: one line naming the file and field.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "core/json_file.h"
#include "core/pose_json.h"
#include "learn/connector_detector_training.h"
#include "learn/learned_connector_detector.h"
#include "sim/connector_trials.h"
#include "sim/rgbd_randomization.h"
#include "sim/rgbd_renderer.h"
#include "target/connector_model.h"
#include "vision/connector_projection.h"

namespace vdock::app {
namespace {

struct TrainArgs {
  std::string out, connector, cycles, pack_cycles, preview;
  uint64_t seed = 1;
  int images = 3000;
  double randomize = 0.0;  // fraction of rendered frames with domain randomisation, 0..1
  int cycles_repeat = 3;   // copies of each Cycles view per epoch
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

bool sameGeometry(const ConnectorModel& a, const ConnectorModel& b) {
  return std::fabs(a.outer_diameter_mm - b.outer_diameter_mm) < 1e-6 &&
         std::fabs(a.bore_diameter_mm - b.bore_diameter_mm) < 1e-6 &&
         std::fabs(a.slot_width_mm - b.slot_width_mm) < 1e-6 &&
         a.slot_angles_deg == b.slot_angles_deg;
}

struct CyclesTrainingView {
  std::string id;
  cv::Mat net_input;
  nlohmann::json entry;  // its truth.json entry
};

struct CyclesTrainingSet {
  PinholeCamera camera;
  std::vector<CyclesTrainingView> views;
};

// The views of a Cycles training set (full or compact form), their net inputs read or
// computed. Throws InputError naming the file and field.
CyclesTrainingSet readCyclesTrainingSet(const std::filesystem::path& dir,
                                        const ConnectorModel& model) {
  for (const char* name : {"camera.yaml", "connector.json", "truth.json"})
    if (!std::filesystem::is_regular_file(dir / name))
      throw InputError((dir / name).string(), "", "file not found (--cycles needs a set)");
  CyclesTrainingSet set;
  set.camera = readCamera(dir / "camera.yaml");
  if (!sameGeometry(readConnectorModel(dir / "connector.json"), model))
    throw InputError((dir / "connector.json").string(), "",
                     "differs from the connector being trained for (--connector)");
  const std::string source = (dir / "truth.json").string();
  const nlohmann::json truth = readJsonFile(dir / "truth.json");
  if (!truth.is_object() || truth.empty())
    throw InputError(source, "", "expected an object mapping each view id to its truth");
  const cv::Size frame(set.camera.width(), set.camera.height());
  const cv::Size net_size = connectorNetInput(cv::Mat(frame, CV_8UC1, cv::Scalar(0))).size();
  for (const auto& [id, entry] : truth.items()) {
    CyclesTrainingView v;
    v.id = id;
    v.entry = entry;
    requirePose(entry, "T_camera_connector", source, id + ".");
    const bool compact = entry.contains("net_input");
    const char* field = compact ? "net_input" : "color";
    if (!entry.contains(field) || !entry[field].is_string())
      throw InputError(source, id + "." + field, "expected a file name");
    const std::string file = (dir / entry[field].get<std::string>()).string();
    const cv::Mat im = cv::imread(file, compact ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (im.empty()) throw InputError(file, "", "cannot read as an image");
    if (im.size() != (compact ? net_size : frame))
      throw InputError(file, "",
                       "image is " + std::to_string(im.cols) + "x" + std::to_string(im.rows) +
                           ", expected " + std::to_string((compact ? net_size : frame).width) +
                           "x" + std::to_string((compact ? net_size : frame).height));
    v.net_input = compact ? im : connectorNetInput(im);
    set.views.push_back(std::move(v));
  }
  return set;
}

// --pack-cycles: the compact form of a Cycles set.
void packCyclesTrainingSet(const std::filesystem::path& src, const std::filesystem::path& dst,
                           const ConnectorModel& model) {
  const CyclesTrainingSet set = readCyclesTrainingSet(src, model);
  std::filesystem::create_directories(dst);
  std::filesystem::copy_file(src / "camera.yaml", dst / "camera.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(src / "connector.json", dst / "connector.json",
                             std::filesystem::copy_options::overwrite_existing);
  nlohmann::json truth = nlohmann::json::object();
  for (const CyclesTrainingView& v : set.views) {
    const std::string name = v.id + "_net.png";
    if (!cv::imwrite((dst / name).string(), v.net_input, {cv::IMWRITE_PNG_COMPRESSION, 9}))
      throw InputError((dst / name).string(), "", "cannot write");
    nlohmann::json e = {{"net_input", name}, {"T_camera_connector", v.entry["T_camera_connector"]}};
    for (const char* keep : {"in_seed_range", "conditions"})
      if (v.entry.contains(keep)) e[keep] = v.entry[keep];
    truth[v.id] = e;
  }
  writeJsonFile(dst / "truth.json", truth);
  std::printf("packed %zu views of %s into %s\n", set.views.size(), src.string().c_str(),
              dst.string().c_str());
}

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
  cmd->add_option("--randomize", a->randomize,
                  "fraction of rendered frames with domain randomisation (0 = vdock's look only)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--cycles", a->cycles,
                  "path-traced TRAINING set (tools/cycles/rgbd format or its --pack-cycles "
                  "form); never the validation set");
  cmd->add_option("--cycles-repeat", a->cycles_repeat, "copies of each --cycles view per epoch")
      ->check(CLI::Range(1, 100));
  cmd->add_flag(
      "--jitter", a->training.photometric_jitter,
      "augment with contrast, brightness and blur too (learn/connector_detector_training.h)");
  cmd->add_option(
      "--preview", a->preview,
      "write the first 24 rendered training frames (as trained: after the effects) here");
  cmd->add_option("--pack-cycles", a->pack_cycles,
                  "write the compact form of --cycles here and exit (no training)");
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
    if (!a->pack_cycles.empty()) {
      if (a->cycles.empty()) throw InputError("--pack-cycles", "", "needs --cycles SRC");
      packCyclesTrainingSet(a->cycles, a->pack_cycles, model);
      return;
    }
    const RgbdRenderer renderer(d435iSensor(640));
    const auto trials = seedRangeConnectorTrials(a->images, a->seed, a->range, model);
    std::mt19937_64 rng(a->seed ^ 0x5eedf00dull);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // A generator of its own: with --randomize 0 the frames are the ones before it.
    std::mt19937_64 look_rng(a->seed ^ 0xd0a1c0deull);
    std::vector<ConnectorTrainingImage> images;
    int in_view = 0, randomized = 0, cycles_views = 0;
    const auto t0 = std::chrono::steady_clock::now();
    // Step 1: the Cycles training views first (the validation images are the last ones:
    // rendered frames).
    if (!a->cycles.empty()) {
      const CyclesTrainingSet set = readCyclesTrainingSet(a->cycles, model);
      for (const CyclesTrainingView& v : set.views) {
        ConnectorTrainingImage im;
        im.net_input = v.net_input;
        im.frame_size = cv::Size(set.camera.width(), set.camera.height());
        im.truth = projectConnector(model, requirePose(v.entry, "T_camera_connector", a->cycles),
                                    set.camera);
        for (int k = 0; k < a->cycles_repeat; ++k) images.push_back(im);
        ++cycles_views;
      }
      std::printf("read %d Cycles training views from %s (x%d)\n", cycles_views, a->cycles.c_str(),
                  a->cycles_repeat);
    }
    // Step 2: the rendered frames.
    for (size_t i = 0; i < trials.size(); ++i) {
      ConnectorTrial t = trials[i];
      t.scene.tank_face_offset_mm = 10.0 + 50.0 * unit(rng);
      t.scene.bore_floor_mm = 25.0 + 35.0 * unit(rng);
      const bool randomize = std::uniform_real_distribution<double>(0, 1)(look_rng) < a->randomize;
      if (randomize) {
        t.scene.appearance = randomConnectorAppearance(look_rng, model);
        t.lighting = randomLighting(look_rng, t.scene.T_camera_connector.translation());
      }
      const RgbdFrame f = renderer.render(t.scene, t.lighting, t.noise_seed);
      ConnectorTrainingImage im;
      im.frame_size = f.color.size();
      im.truth = projectConnector(model, f.T_camera_connector, renderer.sensor().color);
      cv::Mat colour = f.color;
      if (randomize) {
        const double r =
            0.25 * (im.truth.rim_ellipse.size.width + im.truth.rim_ellipse.size.height);
        colour = applyRandomImageEffects(f.color, im.truth.center_px, im.truth.detected ? r : 0.0,
                                         look_rng);
        ++randomized;
      }
      im.net_input = connectorNetInput(colour);
      if (!a->preview.empty() && i < 24) {
        std::filesystem::create_directories(a->preview);
        char name[32];
        std::snprintf(name, sizeof name, "frame_%02zu.jpg", i);
        cv::imwrite((std::filesystem::path(a->preview) / name).string(), colour);
      }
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
        {"randomized", randomized},
        {"cycles_views", cycles_views},
        {"cycles_repeat", a->cycles_repeat},
        {"randomize", a->randomize},
        {"jitter", a->training.photometric_jitter},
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
