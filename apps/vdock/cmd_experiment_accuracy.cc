// `vdock experiment accuracy --out DIR [--quick]`: the accuracy sweep of issue 3
// (src/experiment/accuracy_sweep.h). Writes results.csv (a row per frame and method),
// summary.json ({"rows": [...]}, per method, turbidity, lighting and LEDs),
// summary_600mm.json (the same over poses 500..700 mm), protocol.json, the gnuplot
// script and detection.png / position_error.png against turbidity.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "apps/vdock/sharded_run.h"
#include "core/error.h"
#include "core/json_file.h"
#include "experiment/accuracy_images.h"
#include "experiment/accuracy_sweep.h"
#include "geometry/se3.h"

namespace vdock::app {
namespace {

using experiment::AccuracyRow;
using experiment::AccuracySummaryRow;

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json summaryJson(const std::vector<AccuracySummaryRow>& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : s)
    rows.push_back({{"method", r.method},
                    {"ftu", r.ftu},
                    {"lighting", r.lighting},
                    {"leds", r.leds ? "on" : "off"},
                    {"frames", r.frames},
                    {"detection_rate", r.detection_rate},
                    {"false_detection_rate", r.false_detection_rate},
                    {"within_3_sigma_rate", number(r.within_3_sigma_rate)},
                    {"position_error_mm_median", number(r.position_error_mm_median)},
                    {"position_error_mm_p95", number(r.position_error_mm_p95)},
                    {"rotation_error_deg_median", number(r.rotation_error_deg_median)},
                    {"rotation_error_deg_p95", number(r.rotation_error_deg_p95)}});
  return {{"rows", rows}};
}

// Per method over every frame: the headline figures of an image-set run.
nlohmann::json totalsJson(const std::vector<AccuracyRow>& rows) {
  std::vector<AccuracyRow> all = rows;
  for (auto& r : all) r.ftu = -1, r.lighting = "all", r.leds = true;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& s : experiment::summarise(all))
    t[s.method] = {{"frames", s.frames},
                   {"detection_rate", s.detection_rate},
                   {"false_detection_rate", s.false_detection_rate},
                   {"within_3_sigma_rate", number(s.within_3_sigma_rate)},
                   {"position_error_mm_median", number(s.position_error_mm_median)},
                   {"rotation_error_deg_median", number(s.rotation_error_deg_median)}};
  return t;
}

std::string resultsCsv(const std::vector<AccuracyRow>& rows) {
  std::ostringstream o;
  o << std::setprecision(6)
    << "method,ftu,lighting,lux,leds,pose,distance_mm,truth_x_mm,truth_y_mm,truth_z_mm,"
       "truth_yaw_deg,truth_pitch_deg,truth_roll_deg,est_x_mm,est_y_mm,est_z_mm,est_yaw_deg,"
       "est_pitch_deg,est_roll_deg,reported,position_error_mm,rotation_error_deg,detected,"
       "fitness,time_ms,set,frame,reason,position_sigma_mm,rotation_sigma_deg\n";
  const double k = 180.0 / 3.14159265358979323846;
  for (const auto& r : rows) {
    const Eigen::Vector3d t = r.T_left_marker_truth.translation(),
                          e = r.T_left_marker_estimate.translation();
    const Eigen::Vector3d yt = yawPitchRoll(r.T_left_marker_truth.linear()) * k,
                          ye = yawPitchRoll(r.T_left_marker_estimate.linear()) * k;
    o << r.method << "," << r.ftu << "," << r.lighting << "," << r.lux << ","
      << (r.leds ? "on" : "off") << "," << r.pose_index << "," << t.norm() << "," << t.x() << ","
      << t.y() << "," << t.z() << "," << yt.x() << "," << yt.y() << "," << yt.z() << "," << e.x()
      << "," << e.y() << "," << e.z() << "," << ye.x() << "," << ye.y() << "," << ye.z() << ","
      << r.reported << "," << r.position_error_mm << "," << r.rotation_error_deg << ","
      << r.detected << "," << r.fitness << "," << r.time_ms << "," << r.set << "," << r.frame_id
      << ",\"" << r.reason << "\"," << r.position_sigma_mm << "," << r.rotation_sigma_deg << "\n";
  }
  return o.str();
}

// A progress callback printing "[done/total, elapsed s] line" from the time it is made.
std::function<void(int, int, const std::string&)> progressPrinter() {
  const auto t0 = std::chrono::steady_clock::now();
  return [t0](int done, int total, const std::string& l) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[" << done << "/" << total << ", " << std::fixed << std::setprecision(0) << s
              << " s] " << std::defaultfloat << l << "\n"
              << std::flush;
  };
}

// One data file per (method, lighting, leds) for gnuplot: ftu rate median_mm. The
// script's paths are relative to `out` (run gnuplot there: `cd out && gnuplot accuracy.gp`).
void writePlots(const std::filesystem::path& out, const std::vector<AccuracySummaryRow>& s,
                const std::string& what_was_seen, const std::string& day_label,
                const std::string& night_label) {
  const std::vector<std::string> methods = {"rmga", "rmga_norefine", "blobs", "apriltag"};
  const std::vector<std::string> colours = {"#c03020", "#e09020", "#2060c0", "#208040"};
  std::ostringstream gp;
  const std::filesystem::path data = out / "plot_data";
  std::filesystem::create_directories(data);
  for (const auto& m : methods)
    for (const std::string light : {"day", "night"})
      for (const bool leds : {true, false}) {
        std::ostringstream d;
        d << "# ftu detection_rate position_error_mm_median rotation_error_deg_median\n";
        // In order of turbidity (an image set lists its conditions in frame order).
        std::vector<const AccuracySummaryRow*> rows;
        for (const auto& r : s)
          if (r.method == m && r.lighting == light && r.leds == leds) rows.push_back(&r);
        std::stable_sort(rows.begin(), rows.end(),
                         [](const auto* a, const auto* b) { return a->ftu < b->ftu; });
        for (const auto* r : rows)
          d << r->ftu << " " << r->detection_rate << " "
            << (std::isfinite(r->position_error_mm_median) ? r->position_error_mm_median : NAN)
            << " " << r->rotation_error_deg_median << "\n";
        const std::string name = m + "_" + light + (leds ? "_on" : "_off") + ".dat";
        writeTextFile(data / name, d.str());
      }
  for (const std::string what : {"detection", "position_error"}) {
    gp << "set terminal pngcairo size 1200,800 font 'Sans,10'\n"
       << "set output '" << what << ".png'\n"
       << "set multiplot layout 2,2 title '"
       << (what == "detection" ? "Detection rate (pose within 20 mm of truth)"
                               : "Median position error of detections")
       << " against turbidity, " << what_was_seen << "'\n"
       << "set grid\nset xlabel 'turbidity (FTU)'\nset xrange [-2:62]\n"
       << "set datafile missing 'nan'\n";
    if (what == "detection")
      gp << "set ylabel 'detection rate'\nset yrange [-0.02:1.05]\nset key bottom left\n";
    else
      gp << "set ylabel 'median position error (mm)'\nset logscale y\nset yrange [0.1:30]\n"
         << "set key top left\n";
    const int col = what == "detection" ? 2 : 3;
    for (const std::string light : {"day", "night"})
      for (const bool leds : {true, false}) {
        gp << "set title '" << (light == "day" ? day_label : night_label) << ", LEDs "
           << (leds ? "on" : "off") << "'\nplot ";
        for (size_t i = 0; i < methods.size(); ++i) {
          const std::string name = methods[i] + "_" + light + (leds ? "_on" : "_off") + ".dat";
          gp << (i ? ", " : "") << "'plot_data/" << name << "' u 1:" << col
             << " w lp pt 7 lw 2 lc rgb '" << colours[i] << "' t '" << methods[i] << "' noenhanced";
        }
        gp << "\n";
      }
    gp << "unset multiplot\nunset logscale y\n";
  }
  writeTextFile(out / "accuracy.gp", gp.str());
  // Paths in the script are relative to the folder (it redraws after a copy or a move).
  const std::string cmd = "cd '" + out.string() + "' && gnuplot accuracy.gp";
  if (std::system(cmd.c_str()) != 0) std::cerr << "experiment accuracy: gnuplot failed\n";
}

// A trial's rows (one per pose and method, or per method) as one JSON row, and back.
nlohmann::json rowsJson(const std::vector<AccuracyRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows) a.push_back(experiment::accuracyRowJson(r));
  return a;
}
std::vector<AccuracyRow> rowsFromJson(const std::vector<nlohmann::json>& trials) {
  std::vector<AccuracyRow> rows;
  for (const auto& t : trials)
    for (const auto& r : t) rows.push_back(experiment::accuracyRowFromJson(r));
  return rows;
}

void createOutput(const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir, "", "cannot create output folder: " + ec.message());
}

void runAccuracy(const std::string& out_dir, bool quick, int poses, uint64_t seed, bool verify,
                 const std::vector<double>& leds_day, const std::vector<double>& leds_night,
                 const std::vector<double>& ftu, const CLI::App& cmd, const ShardOptions& shard) {
  createOutput(out_dir);
  experiment::AccuracySweepOptions o;
  o.seed = seed;
  o.verify = verify;
  if (quick) {
    o.ftu = {0, 20, 40, 60};
    o.poses = 4;
  }
  if (poses > 0) o.poses = poses;
  if (!ftu.empty()) o.ftu = ftu;
  const auto currents = [](const std::vector<double>& v) {
    return std::vector<std::pair<std::string, double>>{
        {"red", v[0]}, {"green", v[1]}, {"blue", v[2]}};
  };
  if (!leds_day.empty()) o.led_current_ma_day = currents(leds_day);
  if (!leds_night.empty()) o.led_current_ma_night = currents(leds_night);
  nlohmann::json leds_json = {{"day", nlohmann::json::object()},
                              {"night", nlohmann::json::object()}};
  for (const auto& [k, v] : o.led_current_ma_day) leds_json["day"][k] = v;
  for (const auto& [k, v] : o.led_current_ma_night) leds_json["night"][k] = v;
  const nlohmann::json protocol = {
      {"ftu", o.ftu},
      {"lux", o.lux},
      {"leds", {"on", "off"}},
      {"led_current_ma", leds_json},
      {"poses_per_condition", o.poses},
      {"distance_mm", {o.distance_min_mm, o.distance_max_mm}},
      {"lateral_x_mm", o.lateral_mm},
      {"vertical_y_mm", o.vertical_mm},
      {"yaw_pitch_deg", o.tilt_deg},
      {"roll_deg", o.roll_deg},
      {"rmga", "cold start (reset, smart start) then " + std::to_string(o.tracking_frames) +
                   " tracking frames of the same pose with fresh noise, " +
                   std::to_string(o.generations) + " generations each; the row is the last frame"},
      {"blobs_apriltag", "single frame (the first render of the pose)"},
      {"apriltag", {{"family", "tag36h11"}, {"id", o.tag_id}, {"size_mm", o.tag_size_mm}}},
      {"detection", "reported and position error < 20 mm; errors over detections only"},
      {"verify", verify},
      {"seed", seed}};
  std::cout << "experiment accuracy: " << o.ftu.size() << " turbidities x 2 lightings x 2 LED "
            << "states x " << o.poses << " poses, methods rmga, rmga_norefine, blobs, apriltag\n"
            << std::flush;
  TrialExperiment e;
  e.name = "accuracy";
  e.trials = experiment::accuracyConditionCount(o);  // a trial is a condition
  e.run = [&](const std::vector<int>& ids, const std::filesystem::path&, const EmitRow& emit) {
    experiment::runAccuracySweep(
        o, progressPrinter(), &ids,
        [&](int c, const std::vector<AccuracyRow>& rows) { emit(c, rowsJson(rows)); });
  };
  e.summarise = [&](const std::filesystem::path& out, const std::vector<nlohmann::json>& trials) {
    const std::vector<AccuracyRow> rows = rowsFromJson(trials);
    writeJsonFile(out / "protocol.json", protocol);
    writeTextFile(out / "results.csv", resultsCsv(rows));
    const auto summary = experiment::summarise(rows);
    writeJsonFile(out / "summary.json", summaryJson(summary));
    writeJsonFile(out / "summary_600mm.json",
                  summaryJson(experiment::summarise(rows, [](const AccuracyRow& r) {
                    const double d = r.T_left_marker_truth.translation().norm();
                    return d >= 500 && d <= 700;
                  })));
    writePlots(out, summary, "seed marker 400-900 mm", "day 1280 lx", "night 80 lx");
    std::cout << "wrote " << (out / "results.csv").string() << ", summary.json, "
              << "summary_600mm.json, detection.png, position_error.png\n";
  };
  runTrialExperiment(cmd, shard, out_dir, e);
}

void runAccuracyOnImageSets(const std::string& images, const std::string& out_dir,
                            const experiment::ImageAccuracyOptions& o, const CLI::App& cmd,
                            const ShardOptions& shard) {
  const auto sets = experiment::readStereoImageSets(images);  // every input read before output
  createOutput(out_dir);
  int frames = 0;
  nlohmann::json set_names = nlohmann::json::array();
  for (const auto& s : sets)
    frames += static_cast<int>(s.frames.size()), set_names.push_back(s.name);
  const nlohmann::json protocol = {
      {"images", images},
      {"sets", set_names},
      {"frames", frames},
      {"methods", o.methods},
      {"rmga", o.budget_ms > 0
                   ? "cold start per frame, budget " + std::to_string(o.budget_ms) + " ms"
                   : "cold start per frame, " + std::to_string(o.generations) + " generations"},
      {"detection", "reported and position error < 20 mm; errors over detections only"},
      {"false_detection", "reported and position error >= 20 mm, over all frames"},
      {"verify", o.verify},
      {"seed", o.seed}};
  std::cout << "experiment accuracy: " << sets.size() << " image set(s), " << frames
            << " frames, methods";
  for (const auto& m : o.methods) std::cout << " " << m;
  std::cout << "\n" << std::flush;
  TrialExperiment e;
  e.name = "accuracy";
  e.trials = frames;  // a trial is a frame, numbered over the sets in order
  e.run = [&](const std::vector<int>& ids, const std::filesystem::path&, const EmitRow& emit) {
    experiment::runAccuracyOnImages(
        sets, o, progressPrinter(), &ids,
        [&](int f, const std::vector<AccuracyRow>& rows) { emit(f, rowsJson(rows)); });
  };
  e.summarise = [&](const std::filesystem::path& out, const std::vector<nlohmann::json>& trials) {
    const std::vector<AccuracyRow> rows = rowsFromJson(trials);
    writeJsonFile(out / "protocol.json", protocol);
    writeTextFile(out / "results.csv", resultsCsv(rows));
    const auto summary = experiment::summarise(rows);
    nlohmann::json sj = summaryJson(summary);
    sj["totals"] = totalsJson(rows);
    writeJsonFile(out / "summary.json", sj);
    writePlots(out, summary, "image sets " + set_names.dump(), "day", "night");
    for (const auto& [method, t] : sj["totals"].items())
      std::cout << method << ": detection_rate " << t["detection_rate"] << ", false_detection_rate "
                << t["false_detection_rate"] << " over " << t["frames"] << " frames\n";
    std::cout << "wrote " << (out / "results.csv").string() << ", summary.json, detection.png, "
              << "position_error.png\n";
  };
  runTrialExperiment(cmd, shard, out_dir, e);
}

const ExperimentRegistration kAccuracy("accuracy", [](CLI::App& experiment) {
  auto* cmd = experiment.add_subcommand(
      "accuracy", "Sweep turbidity, lighting, LEDs and poses for rmga, blobs and AprilTag");
  auto out = std::make_shared<std::string>();
  auto quick = std::make_shared<bool>(false);
  auto poses = std::make_shared<int>(0);
  auto seed = std::make_shared<uint64_t>(1);
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_flag("--quick", *quick, "small sweep (0/20/40/60 FTU, 4 poses), under two minutes");
  cmd->add_option("--poses", *poses, "poses per condition (default 20, quick 4)")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", *seed, "seed of the poses, the noise and the GA");
  auto leds_day = std::make_shared<std::vector<double>>();
  auto leds_night = std::make_shared<std::vector<double>>();
  cmd->add_option("--leds-ma-day", *leds_day,
                  "red green blue LED currents (mA, 0-16) by day (default 16 16 16)")
      ->expected(3)
      ->check(CLI::Range(0.0, 16.0));
  cmd->add_option("--leds-ma-night", *leds_night,
                  "red green blue LED currents (mA, 0-16) by night (default seed 002's 7 11 2)")
      ->expected(3)
      ->check(CLI::Range(0.0, 16.0));
  auto ftu = std::make_shared<std::vector<double>>();
  cmd->add_option("--ftu", *ftu, "turbidities to sweep (FTU; default 0 5 ... 60)")
      ->check(CLI::Range(0.0, 200.0));
  auto images = std::make_shared<std::string>();
  cmd->add_option("--images", *images,
                  "score an image set folder (truth.json, stereo.yaml, marker.json; or a folder of "
                  "such sets) instead of rendering the sweep");
  auto methods = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--methods", *methods, "with --images: methods to run (default rmga blobs)");
  auto budget = std::make_shared<double>(500.0);
  cmd->add_option("--budget-ms", *budget,
                  "with --images: RM-GA wall-time budget per frame (ms; 0 = use --generations)")
      ->check(CLI::Range(0.0, 60000.0));
  auto generations = std::make_shared<int>(0);
  cmd->add_option("--generations", *generations,
                  "with --images: RM-GA generations per frame (deterministic; sets --budget-ms 0)")
      ->check(CLI::Range(1, 1000000));
  auto verify = std::make_shared<std::string>("off");
  cmd->add_option("--verify", *verify, "the RM-GA's verification stage: on or off (default)")
      ->check(CLI::IsMember({"on", "off"}));
  auto shard = std::make_shared<ShardOptions>();
  addShardOptions(cmd, shard.get());
  cmd->callback([=] {
    if (images->empty()) {
      runAccuracy(*out, *quick, *poses, *seed, *verify == "on", *leds_day, *leds_night, *ftu, *cmd,
                  *shard);
      return;
    }
    experiment::ImageAccuracyOptions o;
    if (!methods->empty()) o.methods = *methods;
    o.budget_ms = *generations > 0 ? 0.0 : *budget;
    o.generations = *generations;
    o.seed = *seed;
    o.verify = *verify == "on";
    if (o.budget_ms <= 0 && o.generations <= 0)
      throw InputError("--budget-ms", "", "0 needs --generations N");
    runAccuracyOnImageSets(*images, *out, o, *cmd, *shard);
  });
});

}  // namespace
}  // namespace vdock::app
