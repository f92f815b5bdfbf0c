#include "sim/water_calibration.h"

#include <algorithm>
#include <cmath>

#include "sim/scene.h"
#include "sim/seed_fitness.h"
#include "sim/stereo_renderer.h"

namespace vdock::sim {

SeedFitnessProbe::SeedFitnessProbe()
    : scene_(std::make_unique<Scene>(parseScene("", "calibration", "."))) {
  // The default scene: seed marker 600 mm ahead, LEDs 7/11/2 mA.
  scene_->light.ambient_lux = 1280.0;
  day_ = std::make_unique<StereoRenderer>(*scene_);
  scene_->light.ambient_lux = 80.0;
  night_ = std::make_unique<StereoRenderer>(*scene_);
}

SeedFitnessProbe::~SeedFitnessProbe() = default;

FitnessCurvePoint SeedFitnessProbe::at(double k_ftu_per_m, double veil_factor, double ftu,
                                       int seeds) {
  FitnessCurvePoint p{ftu, 0, 0, 0, 0, 0, 0};
  const FramePoses& frame = scene_->frames[0];
  for (int lighting = 0; lighting < 2; ++lighting) {
    StereoRenderer& r = lighting == 0 ? *day_ : *night_;
    r.setWaterOptics(waterOpticsForTurbidity(ftu, k_ftu_per_m, veil_factor));
    double f = 0, h = 0, b = 0;
    for (int s = 0; s < seeds; ++s) {
      const RenderedPair pair = r.render(frame, static_cast<uint64_t>(s));
      const SeedFitness sf =
          seedFitness(pair.left, pair.right, scene_->rig, scene_->marker, frame.T_left_marker());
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
constexpr double kMeetFtu[] = {35.0, 40.0, 45.0, 50.0};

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

// The calibration cost (see the header) of a curve given as F_day(ftu), F_night(ftu).
template <typename DayF, typename NightF>
double curveCost(DayF day, NightF night, double* meet_rms = nullptr) {
  const double d0 = day(0.0), n0 = night(0.0);
  const double rd = day(kSeedMaxFtu) / d0, rn = night(kSeedMaxFtu) / n0;
  double meet = 0;
  for (double ftu : kMeetFtu) {
    const double g = (day(ftu) - night(ftu)) / std::max(d0, n0);
    meet += g * g / std::size(kMeetFtu);
  }
  if (meet_rms) *meet_rms = std::sqrt(meet);
  return (rd - kSeedDayRatioAt50) * (rd - kSeedDayRatioAt50) +
         (rn - kSeedNightRatioAt50) * (rn - kSeedNightRatioAt50) + meet;
}
}  // namespace

WaterCalibrationResult calibrateWater(int seeds, const std::vector<double>& veil_factors) {
  WaterCalibrationResult res;
  SeedFitnessProbe probe;
  res.cost = 1e9;
  for (double v : veil_factors) {
    VeilScan vs;
    vs.veil_factor = v;
    // Scan mud scattering x = k * FTU from 0 to 9 /m (FTU = x at k = 1).
    for (int i = 0; i <= 30; ++i) vs.scan.push_back(probe.at(1.0, v, 9.0 * i / 30.0, seeds));
    vs.best_cost = 1e9;
    // Dense search over log k (the cost is cheap: interpolation of the scan).
    for (int i = 0; i <= 2000; ++i) {
      const double k = 0.01 * std::pow(0.179 / 0.01, i / 2000.0);
      const double c = curveCost([&](double ftu) { return interp(vs.scan, k * ftu, true); },
                                 [&](double ftu) { return interp(vs.scan, k * ftu, false); });
      if (c < vs.best_cost) vs.best_cost = c, vs.best_k_ftu_per_m = k;
    }
    if (vs.best_cost < res.cost) {
      res.cost = vs.best_cost;
      res.k_ftu_per_m = vs.best_k_ftu_per_m;
      res.veil_factor = v;
    }
    res.scans.push_back(std::move(vs));
  }
  // Re-render at the fitted constants, every 5 FTU and at seed 000's 50.2 FTU.
  std::vector<FitnessCurvePoint> check;
  for (int ftu = 0; ftu <= 60; ftu += 5)
    res.curve.push_back(probe.at(res.k_ftu_per_m, res.veil_factor, ftu, seeds));
  const FitnessCurvePoint at50 = probe.at(res.k_ftu_per_m, res.veil_factor, kSeedMaxFtu, seeds);
  res.day_ratio_at_50 = at50.day / res.curve.front().day;
  res.night_ratio_at_50 = at50.night / res.curve.front().night;
  const auto lookup = [&](double ftu, bool day) {
    if (std::abs(ftu - kSeedMaxFtu) < 1e-9) return day ? at50.day : at50.night;
    const auto& p = res.curve[static_cast<size_t>(std::lround(ftu / 5.0))];
    return day ? p.day : p.night;
  };
  curveCost([&](double f) { return lookup(f, true); }, [&](double f) { return lookup(f, false); },
            &res.meet_rms);
  return res;
}

}  // namespace vdock::sim
