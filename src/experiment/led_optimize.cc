#include "experiment/led_optimize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "core/error.h"
#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/led_current.h"
#include "experiment/shard.h"

namespace vdock {

namespace {
constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d poseAt(double lateral_mm, double vertical_mm, double distance_mm,
                         double yaw_deg) {
  Eigen::Isometry3d T = RecognitionCondition::defaultMarkerPose(distance_mm);
  T.translation().x() += lateral_mm;
  T.translation().y() += vertical_mm;
  T.linear() = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

nlohmann::json summaryNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json scoreJson(const LedScore& s) {
  return {{"current_ma",
           {{"red", s.current_ma[0]}, {"green", s.current_ma[1]}, {"blue", s.current_ma[2]}}},
          {"score", s.score},
          {"detection_rate", s.detection_rate},
          {"rmga_fitness", s.fitness},
          {"seed_faithful_fitness", s.seed_fitness},
          {"position_error_mm_median", summaryNumber(s.position_error_mm)}};
}

std::string waterName(const LedWater& w) {
  char b[64];
  std::snprintf(b, sizeof b, "%g FTU, %g lx", w.ftu, w.lux);
  return b;
}
}  // namespace

std::vector<Eigen::Isometry3d> ledSearchPoses() {
  return {poseAt(0, 0, 600, 0), poseAt(0, 0, 450, 0), poseAt(0, 0, 900, 0), poseAt(80, 0, 600, 20)};
}

std::vector<Eigen::Isometry3d> ledEvaluationPoses(int count, uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> d(450, 900), lat(-80, 80), vert(-40, 40), yaw(-20, 20);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) {
    const double distance = d(rng), l = lat(rng), v = vert(rng), y = yaw(rng);
    poses.push_back(poseAt(l, v, distance, y));
  }
  return poses;
}

LedScore scoreLedCurrents(MarkerRecognitionProbe& probe, const LedWater& water,
                          const std::array<double, 3>& ma,
                          const std::vector<Eigen::Isometry3d>& poses,
                          const RecognitionOptions& options) {
  LedScore s;
  s.current_ma = ma;
  std::vector<double> errors;
  for (size_t i = 0; i < poses.size(); ++i) {
    RecognitionCondition c;
    c.ftu = water.ftu;
    c.lux = water.lux;
    c.led_current_ma = ledCurrents(ma);
    c.T_left_marker = poses[i];
    RecognitionOptions o = options;
    o.seed = options.seed * 131 + i;
    const RecognitionResult r = probe.measure(c, o);
    s.score += r.detection_rate * r.fitness / poses.size();
    s.detection_rate += r.detection_rate / poses.size();
    s.fitness += r.fitness / poses.size();
    s.seed_fitness += r.seed_fitness / poses.size();
    if (std::isfinite(r.position_error_mm)) errors.push_back(r.position_error_mm);
  }
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    s.position_error_mm = errors[errors.size() / 2];
  }
  return s;
}

std::vector<LedOptimizeWaterResult> runLedOptimize(
    const LedOptimizeOptions& o, const std::function<void(const std::string&)>& progress,
    const std::vector<int>* waters,
    const std::function<void(int, const LedOptimizeWaterResult&)>& water) {
  MarkerRecognitionProbe probe;
  std::vector<Eigen::Isometry3d> search_poses = ledSearchPoses();
  search_poses.resize(std::min<size_t>(search_poses.size(), std::max(1, o.search_poses)));
  const std::vector<Eigen::Isometry3d> eval_poses = ledEvaluationPoses(o.evaluation_poses, o.seed);
  RecognitionOptions search = o.search;
  search.seed = o.seed;
  RecognitionOptions evaluation = o.evaluation;
  evaluation.seed = o.seed + 1000003;  // noise the search never saw
  char line[256];
  std::vector<LedOptimizeWaterResult> results;
  for (size_t wi = 0; wi < o.waters.size(); ++wi) {
    if (waters && !std::binary_search(waters->begin(), waters->end(), static_cast<int>(wi)))
      continue;
    const LedWater& w = o.waters[wi];
    LedOptimizeWaterResult res;
    res.water = w;
    std::array<double, 3> best = o.start_ma;
    LedScore best_score = scoreLedCurrents(probe, w, best, search_poses, search);
    res.searched.push_back(best_score);
    for (int round = 0; round < o.rounds; ++round) {
      bool changed = false;
      for (int led = 0; led < 3; ++led)
        for (double ma = 0; ma <= o.max_current_ma + 1e-9; ma += o.step_ma) {
          if (std::abs(ma - best[led]) < 1e-9) continue;
          std::array<double, 3> trial = best;
          trial[led] = ma;
          const LedScore s = scoreLedCurrents(probe, w, trial, search_poses, search);
          res.searched.push_back(s);
          if (s.score > best_score.score + 1e-6) {
            best_score = s;
            best = trial;
            changed = true;
          }
        }
      if (progress) {
        std::snprintf(line, sizeof line,
                      "%s: round %d best %g/%g/%g mA score %.3f (detected %.0f %%, F %.3f), %zu "
                      "triples scored",
                      waterName(w).c_str(), round + 1, best[0], best[1], best[2], best_score.score,
                      100 * best_score.detection_rate, best_score.fitness, res.searched.size());
        progress(line);
      }
      if (!changed) break;
    }
    res.chosen_ma = best;
    res.chosen_eval = scoreLedCurrents(probe, w, best, eval_poses, evaluation);
    res.seed_choice_eval = scoreLedCurrents(probe, w, o.seed_choice_ma, eval_poses, evaluation);
    res.start_eval = scoreLedCurrents(probe, w, o.start_ma, eval_poses, evaluation);
    if (progress) {
      std::snprintf(line, sizeof line,
                    "%s: evaluation  chosen %g/%g/%g: detected %.0f %% F %.3f | seed 7/11/2: "
                    "detected %.0f %% F %.3f | initial 6/6/1: detected %.0f %% F %.3f",
                    waterName(w).c_str(), best[0], best[1], best[2],
                    100 * res.chosen_eval.detection_rate, res.chosen_eval.fitness,
                    100 * res.seed_choice_eval.detection_rate, res.seed_choice_eval.fitness,
                    100 * res.start_eval.detection_rate, res.start_eval.fitness);
      progress(line);
    }
    if (water) water(static_cast<int>(wi), res);
    results.push_back(std::move(res));
  }
  return results;
}

namespace {
nlohmann::json ledTripleRow(const std::array<double, 3>& a) {
  return {experiment::rowNumber(a[0]), experiment::rowNumber(a[1]), experiment::rowNumber(a[2])};
}
std::array<double, 3> ledTripleFromRow(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3)
    throw InputError("led-optimize row", "current_ma", "3 numbers");
  return {experiment::rowDouble(j[0]), experiment::rowDouble(j[1]), experiment::rowDouble(j[2])};
}
nlohmann::json ledScoreRow(const LedScore& s) {
  using experiment::rowNumber;
  return {{"current_ma", ledTripleRow(s.current_ma)},
          {"score", rowNumber(s.score)},
          {"detection_rate", rowNumber(s.detection_rate)},
          {"fitness", rowNumber(s.fitness)},
          {"seed_fitness", rowNumber(s.seed_fitness)},
          {"position_error_mm", rowNumber(s.position_error_mm)}};
}
LedScore ledScoreFromRow(const nlohmann::json& j) {
  using experiment::rowDouble;
  LedScore s;
  s.current_ma = ledTripleFromRow(j.at("current_ma"));
  s.score = rowDouble(j.at("score"));
  s.detection_rate = rowDouble(j.at("detection_rate"));
  s.fitness = rowDouble(j.at("fitness"));
  s.seed_fitness = rowDouble(j.at("seed_fitness"));
  s.position_error_mm = rowDouble(j.at("position_error_mm"));
  return s;
}
}  // namespace

nlohmann::json ledOptimizeWaterJson(const LedOptimizeWaterResult& r) {
  nlohmann::json searched = nlohmann::json::array();
  for (const auto& s : r.searched) searched.push_back(ledScoreRow(s));
  return {{"ftu", experiment::rowNumber(r.water.ftu)},
          {"lux", experiment::rowNumber(r.water.lux)},
          {"searched", searched},
          {"chosen_ma", ledTripleRow(r.chosen_ma)},
          {"chosen_eval", ledScoreRow(r.chosen_eval)},
          {"seed_choice_eval", ledScoreRow(r.seed_choice_eval)},
          {"start_eval", ledScoreRow(r.start_eval)}};
}

LedOptimizeWaterResult ledOptimizeWaterFromJson(const nlohmann::json& j) {
  LedOptimizeWaterResult r;
  try {
    r.water.ftu = experiment::rowDouble(j.at("ftu"));
    r.water.lux = experiment::rowDouble(j.at("lux"));
    for (const auto& s : j.at("searched")) r.searched.push_back(ledScoreFromRow(s));
    r.chosen_ma = ledTripleFromRow(j.at("chosen_ma"));
    r.chosen_eval = ledScoreFromRow(j.at("chosen_eval"));
    r.seed_choice_eval = ledScoreFromRow(j.at("seed_choice_eval"));
    r.start_eval = ledScoreFromRow(j.at("start_eval"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("led-optimize row", "", e.what());
  }
  return r;
}

nlohmann::json writeLedOptimize(const std::filesystem::path& out, const LedOptimizeOptions& o,
                                const std::vector<LedOptimizeWaterResult>& results) {
  std::filesystem::create_directories(out);
  std::ostringstream search, eval;
  search << "ftu,lux,red_ma,green_ma,blue_ma,score,detection_rate,rmga_fitness,"
            "seed_faithful_fitness\n";
  eval << "ftu,lux,currents,red_ma,green_ma,blue_ma,score,detection_rate,rmga_fitness,"
          "seed_faithful_fitness,position_error_mm_median\n";
  std::vector<std::vector<double>> bars;
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    for (const auto& s : r.searched)
      search << r.water.ftu << "," << r.water.lux << "," << s.current_ma[0] << ","
             << s.current_ma[1] << "," << s.current_ma[2] << "," << s.score << ","
             << s.detection_rate << "," << s.fitness << "," << s.seed_fitness << "\n";
    const std::pair<const char*, const LedScore*> evals[3] = {
        {"chosen", &r.chosen_eval},
        {"seed002_7_11_2", &r.seed_choice_eval},
        {"seed002_initial_6_6_1", &r.start_eval}};
    for (const auto& [name, s] : evals)
      eval << r.water.ftu << "," << r.water.lux << "," << name << "," << s->current_ma[0] << ","
           << s->current_ma[1] << "," << s->current_ma[2] << "," << s->score << ","
           << s->detection_rate << "," << s->fitness << "," << s->seed_fitness << ","
           << (std::isfinite(s->position_error_mm) ? std::to_string(s->position_error_mm) : "")
           << "\n";
    bars.push_back({static_cast<double>(i), r.chosen_eval.detection_rate,
                    r.seed_choice_eval.detection_rate, r.start_eval.detection_rate,
                    r.chosen_eval.fitness, r.seed_choice_eval.fitness, r.start_eval.fitness});
    rows.push_back({{"ftu", r.water.ftu},
                    {"lux", r.water.lux},
                    {"chosen_ma", {r.chosen_ma[0], r.chosen_ma[1], r.chosen_ma[2]}},
                    {"triples_scored", r.searched.size()},
                    {"evaluation",
                     {{"chosen", scoreJson(r.chosen_eval)},
                      {"seed002_7_11_2", scoreJson(r.seed_choice_eval)},
                      {"seed002_initial_6_6_1", scoreJson(r.start_eval)}}}});
  }
  writeTextFile(out / "search.csv", search.str());
  writeTextFile(out / "evaluation.csv", eval.str());
  writeGnuplotTable(out / "led_optimize.dat",
                    {"i", "det_chosen", "det_seed", "det_init", "F_chosen", "F_seed", "F_init"},
                    bars);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,500 font 'Sans,10'\nset output 'led_optimize.png'\n"
     << "set grid ytics\nset style fill solid 0.7\nset yrange [0:1.1]\nset bmargin 4\n"
     << "set xrange [-0.6:" << results.size() - 0.4 << "]\nset xtics (";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    gp << (i ? ", " : "") << "\"" << waterName(r.water) << "\\nchosen " << r.chosen_ma[0] << "/"
       << r.chosen_ma[1] << "/" << r.chosen_ma[2] << " mA\" " << i;
  }
  gp << ")\nset key top right box opaque font 'Sans,9'\n"
     << "set multiplot layout 1,2 title 'LED currents chosen automatically vs seed 002 ("
     << o.evaluation_poses << " held-out poses, " << o.evaluation.frames << " frames each)'\n"
     << "set title 'RM-GA detection (within 20 mm of truth)'\nset ylabel 'detection rate'\n"
     << "plot 'led_optimize.dat' u ($1-0.27):2:(0.25) w boxes lc rgb '#2060c0' t 'chosen',\\\n"
     << " '' u 1:3:(0.25) w boxes lc rgb '#909090' t 'seed 002: 7/11/2 mA',\\\n"
     << " '' u ($1+0.27):4:(0.25) w boxes lc rgb '#d0a060' t 'seed 002 initial: 6/6/1 mA'\n"
     << "set title 'RM-GA fitness (mean over frames)'\nset ylabel 'fitness F'\n"
     << "plot 'led_optimize.dat' u ($1-0.27):5:(0.25) w boxes lc rgb '#2060c0' t 'chosen',\\\n"
     << " '' u 1:6:(0.25) w boxes lc rgb '#909090' t 'seed 002: 7/11/2 mA',\\\n"
     << " '' u ($1+0.27):7:(0.25) w boxes lc rgb '#d0a060' t 'seed 002 initial: 6/6/1 mA'\n"
     << "unset multiplot\n";
  writeTextFile(out / "led_optimize.gp", gp.str());
  runGnuplotScript(out / "led_optimize.gp");
  nlohmann::json j;
  j["experiment"] = "led-optimize";
  j["objective"] = "mean over search poses of detection_rate x RM-GA fitness";
  j["search"] = {{"poses", o.search_poses},
                 {"frames", o.search.frames},
                 {"warmup_frames", o.search.warmup_frames},
                 {"rounds", o.rounds},
                 {"step_ma", o.step_ma}};
  j["evaluation_poses"] = o.evaluation_poses;
  j["evaluation_frames"] = o.evaluation.frames;
  j["seed002_choice_ma"] = {{"red", 7},
                            {"green", 11},
                            {"blue", 2},
                            {"conditions", "8.9 FTU, 0 lx, 600 mm (seed 002 Table III)"}};
  j["waters"] = rows;
  writeJsonFile(out / "summary.json", j);
  return j;
}

}  // namespace vdock
