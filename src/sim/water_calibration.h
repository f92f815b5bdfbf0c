#pragma once
// Fits the water model's two constants, k_ftu (1/m of mud scattering per FTU) and the
// ambient veil factor v (water_optics.h), so that the seed-faithful fitness
// (seed_fitness.h, frozen) of the seed marker at 600 mm against turbidity follows seed
// 000 Fig. 9: from its clear-water value down to 0.1/1.3 of it (day, 1280 lx) and
// 0.1/0.6 of it (night, 80 lx) at 50.2 FTU, day and night meeting above 30 FTU.
//
// Cost (all terms dimensionless, equal weights):
//   (F_day(50.2)/F_day(0) - 0.1/1.3)^2 + (F_night(50.2)/F_night(0) - 0.1/0.6)^2
//   + mean over 35, 40, 45, 50 FTU of ((F_day - F_night) / max(F_day(0), F_night(0)))^2.
//
// The mud's optical depth depends on k_ftu * FTU only, so for each v on a grid the
// fitness is rendered once against x = k_ftu * FTU (1/m) and every k_ftu is a
// rescaling of that curve; the best (k, v) curve is then rendered again to check it.

#include <memory>
#include <vector>

namespace vdock::sim {

class StereoRenderer;
struct Scene;

struct FitnessCurvePoint {
  double x;           // FTU, or k_ftu * FTU (1/m) for the scan
  double day, night;  // combined F
  double day_hue, night_hue, day_bd, night_bd;
};

// The seed-faithful fitness of the seed marker at 600 mm (day 1280 lx, night 80 lx,
// LEDs 7/11/2 mA), averaged over `seeds` noise draws. Holds its two renderers, so
// repeated calls are cheap.
class SeedFitnessProbe {
 public:
  SeedFitnessProbe();
  ~SeedFitnessProbe();
  FitnessCurvePoint at(double k_ftu_per_m, double veil_factor, double ftu, int seeds);

 private:
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<StereoRenderer> day_, night_;
};

struct VeilScan {
  double veil_factor = 0;
  double best_k_ftu_per_m = 0, best_cost = 0;  // best k for this v
  std::vector<FitnessCurvePoint> scan;         // against k * FTU (1/m)
};

struct WaterCalibrationResult {
  double k_ftu_per_m = 0;
  double veil_factor = 0;
  double cost = 0;
  double day_ratio_at_50 = 0, night_ratio_at_50 = 0;  // F(50.2 FTU) / F(0), re-rendered
  double meet_rms = 0;  // RMS of (F_day - F_night) / max F(0) over 35..50 FTU, re-rendered
  std::vector<VeilScan> scans;
  std::vector<FitnessCurvePoint> curve;  // against FTU, at the fitted (k, v)
};

// Target ratios from seed 000 (Sect. 3.1): day 1.3 -> 0.1, night 0.6 -> 0.1 at 50.2 FTU.
inline constexpr double kSeedDayRatioAt50 = 0.1 / 1.3;
inline constexpr double kSeedNightRatioAt50 = 0.1 / 0.6;
inline constexpr double kSeedMaxFtu = 50.2;

// `veil_factors`: the grid of v to scan (each a full scan over turbidity).
WaterCalibrationResult calibrateWater(int seeds, const std::vector<double>& veil_factors);

}  // namespace vdock::sim
