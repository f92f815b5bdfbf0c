#pragma once
// Fits the water model's one constant, k_ftu (1/m of mud scattering per FTU), so that
// the seed-faithful fitness (seed_fitness.h, frozen) of the seed marker at 600 mm
// against turbidity follows seed 000 Fig. 9: from its clear-water value down to
// 0.1/1.3 of it (day, 1280 lx) and 0.1/0.6 of it (night, 80 lx) at 50.2 FTU.
//
// The mud's optical depth depends on k_ftu * FTU only, so the fitness is rendered once
// against x = k_ftu * FTU (1/m) and every k_ftu is a rescaling of that curve; the
// fitted curves are then rendered again at the fitted k to check them.

#include <string>
#include <vector>

namespace vdock::sim {

struct FitnessCurvePoint {
  double x;           // FTU, or k_ftu * FTU (1/m) for the scan
  double day, night;  // combined F
  double day_hue, night_hue, day_bd, night_bd;
};

struct WaterCalibrationResult {
  double k_ftu_per_m = 0;
  double cost = 0;
  double day_ratio_at_50 = 0, night_ratio_at_50 = 0;  // F(50.2 FTU) / F(0)
  std::vector<FitnessCurvePoint> scan;                // against k * FTU (1/m)
  std::vector<FitnessCurvePoint> curve;               // against FTU, at the fitted k
};

// The seed-faithful fitness of the seed marker at 600 mm, averaged over `seeds`
// noise draws, for mud scattering k * ftu (day 1280 lx, night 80 lx, LEDs 7/11/2 mA).
FitnessCurvePoint seedFitnessAt(double k_ftu_per_m, double ftu, int seeds);

// Target ratios from seed 000 (Sect. 3.1): day 1.3 -> 0.1, night 0.6 -> 0.1 at 50.2 FTU.
inline constexpr double kSeedDayRatioAt50 = 0.1 / 1.3;
inline constexpr double kSeedNightRatioAt50 = 0.1 / 0.6;
inline constexpr double kSeedMaxFtu = 50.2;

WaterCalibrationResult calibrateWater(int seeds = 4);

}  // namespace vdock::sim
