#include "sim/water_calibration.h"

#include <algorithm>
#include <cmath>

#include "sim/scene.h"
#include "sim/seed_fitness.h"
#include "sim/stereo_renderer.h"

namespace vdock::sim {

FitnessCurvePoint seedFitnessAt(double k_ftu_per_m, double ftu, int seeds) {
  Scene scene = parseScene("", "calibration", ".");  // seed marker 600 mm ahead, LEDs 7/11/2 mA
  scene.water.turbidity_ftu = ftu;
  FitnessCurvePoint p{ftu, 0, 0, 0, 0, 0, 0};
  for (int lighting = 0; lighting < 2; ++lighting) {
    scene.light.ambient_lux = lighting == 0 ? 1280.0 : 80.0;
    StereoRenderer r(scene);
    r.setWaterOptics(waterOpticsForTurbidity(ftu, k_ftu_per_m));
    double f = 0, h = 0, b = 0;
    for (int s = 0; s < seeds; ++s) {
      const RenderedPair pair = r.render(scene.frames[0], static_cast<uint64_t>(s));
      const SeedFitness sf = seedFitness(pair.left, pair.right, scene.rig, scene.marker,
                                         scene.frames[0].T_left_marker());
      f += sf.combined / seeds;
      h += sf.hue / seeds;
      b += sf.brightness / seeds;
    }
    (lighting == 0 ? p.day : p.night) = f;
    (lighting == 0 ? p.day_hue : p.night_hue) = h;
    (lighting == 0 ? p.day_bd : p.night_bd) = b;
  }
  return p;
}

namespace {
// Linear interpolation of the scan (day or night) at x.
double interp(const std::vector<FitnessCurvePoint>& scan, double x, bool day) {
  if (x <= scan.front().x) return day ? scan.front().day : scan.front().night;
  for (size_t i = 1; i < scan.size(); ++i)
    if (x <= scan[i].x) {
      const double t = (x - scan[i - 1].x) / (scan[i].x - scan[i - 1].x);
      const double a = day ? scan[i - 1].day : scan[i - 1].night;
      const double b = day ? scan[i].day : scan[i].night;
      return a + t * (b - a);
    }
  return day ? scan.back().day : scan.back().night;
}
}  // namespace

WaterCalibrationResult calibrateWater(int seeds) {
  WaterCalibrationResult res;
  // Scan mud scattering x = k * FTU from 0 to 9 /m (FTU = x at k = 1).
  for (int i = 0; i <= 45; ++i) {
    const double x = 9.0 * i / 45.0;
    res.scan.push_back(seedFitnessAt(1.0, x, seeds));
  }
  const double day0 = res.scan.front().day, night0 = res.scan.front().night;
  const auto cost = [&](double k) {
    const double rd = interp(res.scan, k * kSeedMaxFtu, true) / day0;
    const double rn = interp(res.scan, k * kSeedMaxFtu, false) / night0;
    return (rd - kSeedDayRatioAt50) * (rd - kSeedDayRatioAt50) +
           (rn - kSeedNightRatioAt50) * (rn - kSeedNightRatioAt50);
  };
  // Dense search over log k (the cost is cheap: interpolation of the scan).
  double best_k = 0.001, best_cost = 1e9;
  for (int i = 0; i <= 2000; ++i) {
    const double k = 0.001 * std::pow(0.179 / 0.001, i / 2000.0);
    const double c = cost(k);
    if (c < best_cost) best_cost = c, best_k = k;
  }
  res.k_ftu_per_m = best_k;
  res.cost = best_cost;
  for (int ftu = 0; ftu <= 60; ftu += 5) res.curve.push_back(seedFitnessAt(best_k, ftu, seeds));
  const FitnessCurvePoint at50 = seedFitnessAt(best_k, kSeedMaxFtu, seeds);
  res.day_ratio_at_50 = at50.day / res.curve.front().day;
  res.night_ratio_at_50 = at50.night / res.curve.front().night;
  return res;
}

}  // namespace vdock::sim
