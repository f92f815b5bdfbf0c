#include "sim/water_optics.h"

#include <cmath>

namespace vdock::sim {

namespace {
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

// Pure water absorption, 1/m, R (~620 nm), G (~550 nm), B (~450 nm): firm
// (reference.md; Pope & Fry). Pure water scattering: Jerlov type I, firm.
const Eigen::Array3d kWaterAbsorptionPerM(0.28, 0.06, 0.01);
const Eigen::Array3d kWaterScatteringPerM(0.0008, 0.0017, 0.0042);
// Spectral shape of mud scattering (nearly grey, slightly bluer): estimate.
const Eigen::Array3d kMudScatteringShape(0.95, 1.0, 1.05);
// Mud absorbs a fraction of what it scatters (single-scatter albedo ~0.87), more in
// the blue (brown mud): estimate.
constexpr double kMudAbsorptionRatio = 0.15;
const Eigen::Array3d kMudAbsorptionShape(0.7, 1.0, 1.5);
// Angular split of particle scattering (Petzold-like, strongly forward): estimates.
constexpr double kNarrowFraction = 0.40, kNarrowSigmaDeg = 0.3;
constexpr double kWideFraction = 0.45, kWideSigmaDeg = 2.5;
// beta(180 deg) / b: Petzold's backscatter fraction b_b/b ~ 0.013-0.02 spread over the
// back hemisphere gives ~0.003-0.005 /sr at 180 deg: estimate.
constexpr double kBackscatterVsfPerSr = 0.004;
}  // namespace

Eigen::Array3d WaterOptics::diffuseAttenuation() const {
  constexpr double kG = 0.26, kMu0 = 0.85;  // Kirk (1984): firm-ish
  const Eigen::Array3d a = absorption_per_mm, b = scattering_per_mm;
  return (a * a + kG * a * b).sqrt() / kMu0;
}

WaterOptics waterOpticsForTurbidity(double ftu, double k_ftu_per_m, double ambient_veil_factor) {
  WaterOptics w;
  const Eigen::Array3d b_mud = k_ftu_per_m * ftu * kMudScatteringShape;
  const Eigen::Array3d a_mud = kMudAbsorptionRatio * k_ftu_per_m * ftu * kMudAbsorptionShape;
  w.absorption_per_mm = (kWaterAbsorptionPerM + a_mud) * 1e-3;
  w.scattering_per_mm = (kWaterScatteringPerM + b_mud) * 1e-3;
  w.narrow_fraction = kNarrowFraction;
  w.wide_fraction = kWideFraction;
  w.narrow_sigma_rad = kNarrowSigmaDeg * kRadPerDeg;
  w.wide_sigma_rad = kWideSigmaDeg * kRadPerDeg;
  w.backscatter_vsf_per_sr = kBackscatterVsfPerSr;
  w.ambient_veil_factor = ambient_veil_factor;
  return w;
}

PathTransmission pathTransmission(const WaterOptics& w, double z) {
  const Eigen::Array3d a = w.absorption_per_mm, b = w.scattering_per_mm;
  const Eigen::Array3d t0 = (-(a + b) * z).exp();
  const Eigen::Array3d tn_all = (-(a + (1.0 - w.narrow_fraction) * b) * z).exp();
  const Eigen::Array3d td = (-(a + w.lostFraction() * b) * z).exp();
  return {t0, tn_all - t0, td - tn_all};
}

}  // namespace vdock::sim
