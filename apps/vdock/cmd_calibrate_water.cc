// `vdock calibrate-water --out DIR`: fits the simulator's FTU constant to seed 000
// Fig. 9 with the frozen seed-faithful fitness (src/sim/water_calibration.h) and
// writes scan.csv, curve.csv, calibration.json, water_calibration.gp and
// water_calibration.png (gnuplot, pngcairo). The fitted constant goes into
// kFtuScatteringPerMetre (src/sim/water_optics.h) by hand, with the figure in docs/.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"
#include "core/json_file.h"
#include "sim/water_calibration.h"
#include "sim/water_optics.h"

namespace vdock::app {
namespace {

void runCalibrateWater(const std::string& out_dir, int seeds) {
  const std::filesystem::path out(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(out_dir, "", "cannot create output folder: " + ec.message());
  std::cout << "calibrate-water: scanning mud scattering 0..9 /m (46 x 2 lightings x " << seeds
            << " frames)...\n"
            << std::flush;
  const sim::WaterCalibrationResult r = sim::calibrateWater(seeds);
  std::ostringstream scan, curve;
  scan << "# mud_scattering_per_m F_day F_night F_hue_day F_hue_night F_Bd_day F_Bd_night\n";
  for (const auto& p : r.scan)
    scan << p.x << " " << p.day << " " << p.night << " " << p.day_hue << " " << p.night_hue << " "
         << p.day_bd << " " << p.night_bd << "\n";
  curve << "# ftu F_day F_night F_day/F_day(0) F_night/F_night(0) F_hue_day F_hue_night F_Bd_day "
           "F_Bd_night\n";
  for (const auto& p : r.curve)
    curve << p.x << " " << p.day << " " << p.night << " " << p.day / r.curve.front().day << " "
          << p.night / r.curve.front().night << " " << p.day_hue << " " << p.night_hue << " "
          << p.day_bd << " " << p.night_bd << "\n";
  writeTextFile(out / "scan.csv", scan.str());
  writeTextFile(out / "curve.csv", curve.str());
  writeJsonFile(out / "calibration.json", {{"k_ftu_scattering_per_m", r.k_ftu_per_m},
                                           {"cost", r.cost},
                                           {"day_ratio_at_50_2_ftu", r.day_ratio_at_50},
                                           {"night_ratio_at_50_2_ftu", r.night_ratio_at_50},
                                           {"seed_day_ratio", sim::kSeedDayRatioAt50},
                                           {"seed_night_ratio", sim::kSeedNightRatioAt50},
                                           {"compiled_constant", sim::kFtuScatteringPerMetre},
                                           {"frames_per_point", seeds}});
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,420 font 'Sans,10'\n"
     << "set output '" << (out / "water_calibration.png").string() << "'\n"
     << "set multiplot layout 1,2 title 'Seed-faithful fitness at 600 mm, fitted k_{ftu} = "
     << r.k_ftu_per_m << " /m per FTU'\n"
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
     << "\ne\nunset multiplot\n";
  writeTextFile(out / "water_calibration.gp", gp.str());
  const std::string cmd = "gnuplot '" + (out / "water_calibration.gp").string() + "'";
  if (std::system(cmd.c_str()) != 0) std::cerr << "calibrate-water: gnuplot failed\n";
  std::cout << "k_ftu = " << r.k_ftu_per_m
            << " /m per FTU (compiled: " << sim::kFtuScatteringPerMetre << "); F(50.2)/F(0): day "
            << r.day_ratio_at_50 << " (seed " << sim::kSeedDayRatioAt50 << "), night "
            << r.night_ratio_at_50 << " (seed " << sim::kSeedNightRatioAt50 << ")\n";
}

const CommandRegistration kCalibrateWater("calibrate-water", [](CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "calibrate-water", "Fit the simulator's FTU constant to seed 000 Fig. 9 and plot it");
  auto out = std::make_shared<std::string>();
  auto seeds = std::make_shared<int>(4);
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--frames", *seeds, "noise draws per point")->check(CLI::Range(1, 64));
  cmd->callback([out, seeds] { runCalibrateWater(*out, *seeds); });
});

}  // namespace
}  // namespace vdock::app
