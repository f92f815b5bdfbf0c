// `vdock calibrate-water --out DIR`: fits the simulator's two water constants (FTU
// scattering k_ftu and ambient veil factor v) to seed 000 Fig. 9 with the frozen
// seed-faithful fitness (src/sim/water_calibration.h) and writes scan.csv, cost.csv,
// curve.csv, calibration.json, water_calibration.gp and water_calibration.png (gnuplot,
// pngcairo). The fitted constants go into kFtuScatteringPerMetre and kAmbientVeilFactor
// (src/sim/water_optics.h) by hand, with the figure in docs/.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"
#include "core/json_file.h"
#include "sim/water_calibration.h"
#include "sim/water_optics.h"

namespace vdock::app {
namespace {

void runCalibrateWater(const std::string& out_dir, int seeds, const std::vector<double>& veils) {
  const std::filesystem::path out(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(out_dir, "", "cannot create output folder: " + ec.message());
  std::cout << "calibrate-water: scanning mud scattering 0..9 /m (31 points x 2 lightings x "
            << seeds << " frames) for " << veils.size() << " veil factors...\n"
            << std::flush;
  const sim::WaterCalibrationResult r = sim::calibrateWater(seeds, veils);
  std::ostringstream scan, curve, costs;
  scan << "# veil_factor mud_scattering_per_m F_day F_night F_hue_day F_hue_night F_Bd_day "
          "F_Bd_night (one block per veil factor)\n";
  costs << "# veil_factor best_k_ftu_per_m cost\n";
  for (const auto& vs : r.scans) {
    for (const auto& p : vs.scan)
      scan << vs.veil_factor << " " << p.x << " " << p.day << " " << p.night << " " << p.day_hue
           << " " << p.night_hue << " " << p.day_bd << " " << p.night_bd << "\n";
    scan << "\n\n";
    costs << vs.veil_factor << " " << vs.best_k_ftu_per_m << " " << vs.best_cost << "\n";
  }
  curve << "# ftu F_day F_night F_day/F_day(0) F_night/F_night(0) F_hue_day F_hue_night F_Bd_day "
           "F_Bd_night\n";
  for (const auto& p : r.curve)
    curve << p.x << " " << p.day << " " << p.night << " " << p.day / r.curve.front().day << " "
          << p.night / r.curve.front().night << " " << p.day_hue << " " << p.night_hue << " "
          << p.day_bd << " " << p.night_bd << "\n";
  writeTextFile(out / "scan.csv", scan.str());
  writeTextFile(out / "curve.csv", curve.str());
  writeTextFile(out / "cost.csv", costs.str());
  writeJsonFile(out / "calibration.json", {{"k_ftu_scattering_per_m", r.k_ftu_per_m},
                                           {"ambient_veil_factor", r.veil_factor},
                                           {"veil_factors_scanned", veils},
                                           {"cost", r.cost},
                                           {"day_ratio_at_50_2_ftu", r.day_ratio_at_50},
                                           {"night_ratio_at_50_2_ftu", r.night_ratio_at_50},
                                           {"day_night_gap_rms_35_50_ftu", r.meet_rms},
                                           {"seed_day_ratio", sim::kSeedDayRatioAt50},
                                           {"seed_night_ratio", sim::kSeedNightRatioAt50},
                                           {"compiled_k_ftu", sim::kFtuScatteringPerMetre},
                                           {"compiled_veil_factor", sim::kAmbientVeilFactor},
                                           {"frames_per_point", seeds}});
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1400,420 font 'Sans,10'\n"
     << "set output '" << (out / "water_calibration.png").string() << "'\n"
     << "set multiplot layout 1,3 title 'Seed-faithful fitness at 600 mm, fitted k_{ftu} = "
     << r.k_ftu_per_m << " /m per FTU, veil factor v = " << r.veil_factor << "'\n"
     << "set xlabel 'turbidity (FTU)'\nset grid\nset key top right\n"
     << "set ylabel 'fitness F (seed 002 Eq. 1)'\nset yrange [0:1.05]\n"
     << "plot '" << (out / "curve.csv").string()
     << "' u 1:2 w lp pt 7 lc rgb '#d08000' t 'sim day 1280 lx', '' u 1:3 w lp pt 5 lc rgb "
        "'#2040a0' t 'sim night 80 lx'\n"
     << "set ylabel 'F / F(0 FTU)'\nset yrange [0:1.4]\nset key top right font ',9'\n"
     << "plot '" << (out / "curve.csv").string()
     << "' u 1:4 w lp pt 7 lc rgb '#d08000' t 'sim day', '' u 1:5 w lp pt 5 lc rgb '#2040a0' t "
        "'sim night', '-' w p pt 9 ps 2 lc rgb '#d08000' t 'seed 000 day (1.3 -> 0.1)', '-' w p "
        "pt 11 ps 2 lc rgb '#2040a0' t 'seed 000 night (0.6 -> 0.1)'\n"
     << "0 1\n50.2 " << sim::kSeedDayRatioAt50 << "\ne\n0 1\n50.2 " << sim::kSeedNightRatioAt50
     << "\ne\n"
     << "set xlabel 'ambient veil factor v'\nset ylabel 'calibration cost (best k_{ftu})'\n"
     << "set logscale xy\nset autoscale y\nunset key\n"
     << "plot '" << (out / "cost.csv").string() << "' u 1:3 w lp pt 7 lc rgb '#404040'\n"
     << "unset multiplot\n";
  writeTextFile(out / "water_calibration.gp", gp.str());
  const std::string cmd = "gnuplot '" + (out / "water_calibration.gp").string() + "'";
  if (std::system(cmd.c_str()) != 0) std::cerr << "calibrate-water: gnuplot failed\n";
  std::cout << "k_ftu = " << r.k_ftu_per_m << " /m per FTU, veil factor = " << r.veil_factor
            << " (compiled: " << sim::kFtuScatteringPerMetre << ", " << sim::kAmbientVeilFactor
            << "); F(50.2)/F(0): day " << r.day_ratio_at_50 << " (seed " << sim::kSeedDayRatioAt50
            << "), night " << r.night_ratio_at_50 << " (seed " << sim::kSeedNightRatioAt50
            << "); day-night gap RMS 35..50 FTU " << r.meet_rms << "\n";
}

const CommandRegistration kCalibrateWater("calibrate-water", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "calibrate-water", "Fit the simulator's water constants to seed 000 Fig. 9 and plot it");
  auto out = std::make_shared<std::string>();
  auto seeds = std::make_shared<int>(3);
  auto veils = std::make_shared<std::vector<double>>(
      std::vector<double>{0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.45, 0.6});
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--frames", *seeds, "noise draws per point")->check(CLI::Range(1, 64));
  cmd->add_option("--veil-factors", *veils, "grid of ambient veil factors to scan")
      ->check(CLI::PositiveNumber);
  cmd->callback([out, seeds, veils] { runCalibrateWater(*out, *seeds, *veils); });
});

}  // namespace
}  // namespace vdock::app
