#include "experiment/fitness_turbidity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"

namespace vdock {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

const FitnessTurbidityRow* find(const std::vector<FitnessTurbidityRow>& rows, double ftu,
                                const std::string& lighting) {
  for (const auto& r : rows)
    if (std::abs(r.ftu - ftu) < 1e-9 && r.lighting == lighting) return &r;
  return nullptr;
}

}  // namespace

int fitnessTurbidityConditionCount(const FitnessTurbidityOptions& o) {
  return static_cast<int>(o.ftu.size()) * 2;
}

std::vector<FitnessTurbidityRow> runFitnessTurbidity(
    const FitnessTurbidityOptions& o,
    const std::function<void(const FitnessTurbidityRow&, int, int)>& progress,
    const std::vector<int>* conditions) {
  MarkerRecognitionProbe probe;
  std::vector<FitnessTurbidityRow> rows;
  const int total =
      conditions ? static_cast<int>(conditions->size()) : fitnessTurbidityConditionCount(o);
  int index = -1;
  for (double ftu : o.ftu)
    for (int night = 0; night < 2; ++night) {
      ++index;
      if (conditions && !std::binary_search(conditions->begin(), conditions->end(), index))
        continue;
      RecognitionCondition c;
      c.ftu = ftu;
      c.lux = night ? o.night_lux : o.day_lux;
      c.led_current_ma = o.led_current_ma;
      c.T_left_marker = RecognitionCondition::defaultMarkerPose(o.distance_mm);
      FitnessTurbidityRow row;
      row.ftu = ftu;
      row.lighting = night ? "night" : "day";
      row.lux = c.lux;
      row.result = probe.measure(c, o.recognition);
      rows.push_back(row);
      if (progress) progress(row, static_cast<int>(rows.size()), total);
    }
  return rows;
}

nlohmann::json writeFitnessTurbidity(const std::filesystem::path& out,
                                     const FitnessTurbidityOptions& o,
                                     const std::vector<FitnessTurbidityRow>& rows) {
  std::filesystem::create_directories(out);
  std::ostringstream csv;
  csv << "ftu,lighting,lux,frames,seed_fitness,seed_fitness_hue,seed_fitness_bd,rmga_fitness,"
         "rmga_fitness_hue,rmga_fitness_bd,rmga_detection_rate,rmga_position_error_mm_median\n";
  for (const auto& r : rows) {
    const RecognitionResult& x = r.result;
    csv << r.ftu << "," << r.lighting << "," << r.lux << "," << x.frames << "," << x.seed_fitness
        << "," << x.seed_fitness_hue << "," << x.seed_fitness_bd << "," << x.fitness << ","
        << x.fitness_hue << "," << x.fitness_bd << "," << x.detection_rate << ","
        << (std::isfinite(x.position_error_mm) ? std::to_string(x.position_error_mm) : "") << "\n";
  }
  writeTextFile(out / "results.csv", csv.str());

  // Figures: one table, columns per lighting.
  const FitnessTurbidityRow* day0 = find(rows, o.ftu.front(), "day");
  const FitnessTurbidityRow* night0 = find(rows, o.ftu.front(), "night");
  std::vector<std::vector<double>> table;
  for (double ftu : o.ftu) {
    const FitnessTurbidityRow* d = find(rows, ftu, "day");
    const FitnessTurbidityRow* n = find(rows, ftu, "night");
    if (!d || !n) continue;
    table.push_back({ftu, d->result.seed_fitness, n->result.seed_fitness, d->result.fitness,
                     n->result.fitness, d->result.seed_fitness / day0->result.seed_fitness,
                     n->result.seed_fitness / night0->result.seed_fitness,
                     d->result.fitness / day0->result.fitness,
                     n->result.fitness / night0->result.fitness, d->result.detection_rate,
                     n->result.detection_rate});
  }
  writeGnuplotTable(
      out / "fitness_turbidity.dat",
      {"ftu", "seed_day", "seed_night", "rmga_day", "rmga_night", "seed_day_ratio",
       "seed_night_ratio", "rmga_day_ratio", "rmga_night_ratio", "rmga_day_det", "rmga_night_det"},
      table);
  writeGnuplotTable(out / "seed000_fig9.dat", {"ftu", "day", "night", "day_ratio", "night_ratio"},
                    {{0, kSeed000DayF0, kSeed000NightF0, 1, 1},
                     {kSeed000MaxFtu, kSeed000F50, kSeed000F50, kSeed000F50 / kSeed000DayF0,
                      kSeed000F50 / kSeed000NightF0}});
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,600 font 'Sans,11'\n"
     << "set grid\nset key top right box opaque\n"
     << "set xlabel 'turbidity [FTU]'\n"
     << "set output 'fitness_turbidity.png'\n"
     << "set title 'Fitness of the still marker at " << o.distance_mm
     << " mm against turbidity (day " << o.day_lux << " lx, night " << o.night_lux << " lx)'\n"
     << "set ylabel 'fitness F'\nset yrange [0:1.4]\n"
     << "plot 'fitness_turbidity.dat' u 1:2 w lp lw 2 pt 7 lc rgb '#d08000' t 'seed-faithful F, "
        "day',\\\n"
     << " '' u 1:3 w lp lw 2 pt 7 lc rgb '#2040a0' t 'seed-faithful F, night',\\\n"
     << " '' u 1:4 w lp lw 2 pt 5 dt 2 lc rgb '#d08000' t 'vdock RM-GA F, day',\\\n"
     << " '' u 1:5 w lp lw 2 pt 5 dt 2 lc rgb '#2040a0' t 'vdock RM-GA F, night',\\\n"
     << " 'seed000_fig9.dat' u 1:2 w p pt 9 ps 2.5 lc rgb '#d08000' t 'seed 000 Fig. 9, day',\\\n"
     << " '' u 1:3 w p pt 11 ps 2.5 lc rgb '#2040a0' t 'seed 000 Fig. 9, night'\n"
     << "set output 'fitness_turbidity_ratio.png'\n"
     << "set title 'Fitness relative to clear water, against turbidity (seed 000 Fig. 9 end "
        "points)'\n"
     << "set ylabel 'F / F(0 FTU)'\nset yrange [0:1.3]\n"
     << "plot 'fitness_turbidity.dat' u 1:6 w lp lw 2 pt 7 lc rgb '#d08000' t 'seed-faithful, "
        "day',\\\n"
     << " '' u 1:7 w lp lw 2 pt 7 lc rgb '#2040a0' t 'seed-faithful, night',\\\n"
     << " '' u 1:8 w lp lw 2 pt 5 dt 2 lc rgb '#d08000' t 'vdock RM-GA, day',\\\n"
     << " '' u 1:9 w lp lw 2 pt 5 dt 2 lc rgb '#2040a0' t 'vdock RM-GA, night',\\\n"
     << " 'seed000_fig9.dat' u 1:4 w lp pt 9 ps 2.5 lc rgb '#d08000' dt 3 t 'seed 000, day "
        "(1.3 -> 0.1)',\\\n"
     << " '' u 1:5 w lp pt 11 ps 2.5 lc rgb '#2040a0' dt 3 t 'seed 000, night (0.6 -> 0.1)'\n";
  writeTextFile(out / "fitness_turbidity.gp", gp.str());
  runGnuplotScript(out / "fitness_turbidity.gp");

  // Summary: the seed's figures beside ours.
  nlohmann::json j;
  j["experiment"] = "fitness-turbidity";
  j["distance_mm"] = o.distance_mm;
  j["day_lux"] = o.day_lux;
  j["night_lux"] = o.night_lux;
  j["frames_per_condition"] = o.recognition.frames;
  j["generations_per_frame"] = o.recognition.generations;
  nlohmann::json leds = nlohmann::json::object();
  for (const auto& [c, ma] : o.led_current_ma) leds[c] = ma;
  j["led_current_ma"] = leds;
  j["seed000"] = {{"day_F_at_0_ftu", kSeed000DayF0},
                  {"night_F_at_0_ftu", kSeed000NightF0},
                  {"F_at_50.2_ftu", kSeed000F50},
                  {"day_ratio_at_50.2", kSeed000F50 / kSeed000DayF0},
                  {"night_ratio_at_50.2", kSeed000F50 / kSeed000NightF0},
                  {"day_night_meet_above_ftu", kSeed000MeetFtu},
                  {"source", "seed 000 §3.1 text (Fig. 9 end points)"}};
  const auto side = [&](bool seed_faithful) {
    nlohmann::json s;
    const auto F = [&](const FitnessTurbidityRow* r) {
      return seed_faithful ? r->result.seed_fitness : r->result.fitness;
    };
    const FitnessTurbidityRow* d50 = find(rows, kSeed000MaxFtu, "day");
    const FitnessTurbidityRow* n50 = find(rows, kSeed000MaxFtu, "night");
    if (day0 && night0) {
      s["day_F_at_0_ftu"] = F(day0);
      s["night_F_at_0_ftu"] = F(night0);
    }
    if (d50 && n50 && day0 && night0) {
      s["day_F_at_50.2_ftu"] = F(d50);
      s["night_F_at_50.2_ftu"] = F(n50);
      s["day_ratio_at_50.2"] = number(F(d50) / F(day0));
      s["night_ratio_at_50.2"] = number(F(n50) / F(night0));
    }
    // Largest |F_day - F_night| / max F(0) above 30 FTU.
    double gap = 0;
    for (const auto& r : rows)
      if (r.lighting == "day" && r.ftu > kSeed000MeetFtu)
        if (const FitnessTurbidityRow* n = find(rows, r.ftu, "night"))
          gap = std::max(gap, std::abs(F(&r) - F(n)) / std::max(F(day0), F(night0)));
    s["max_day_night_gap_above_30_ftu_relative"] = gap;
    return s;
  };
  j["ours_seed_faithful"] = side(true);
  j["ours_rmga"] = side(false);
  nlohmann::json det = nlohmann::json::array();
  for (const auto& r : rows)
    det.push_back({{"ftu", r.ftu},
                   {"lighting", r.lighting},
                   {"seed_fitness", r.result.seed_fitness},
                   {"rmga_fitness", r.result.fitness},
                   {"rmga_detection_rate", r.result.detection_rate}});
  j["rows"] = det;
  writeJsonFile(out / "summary.json", j);
  return j;
}

}  // namespace vdock
