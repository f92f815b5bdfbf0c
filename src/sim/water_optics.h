#pragma once
// Inherent optical properties of the pool water per colour channel (absorption a, scattering
// b, forward-scatter lobes; 1/mm) from its turbidity (FTU), and the transmission of the
// image along a line of sight: unscattered, narrow- and wide-lobe forward-scattered parts
// and the veil of the ambient light, after [Akkaynak2018] with Jaffe-McGlamery forward
// scatter [Jaffe1990], [McGlamery1980]. Two calibration constants, k_ftu (fade with
// turbidity) and v (the daylight veil's strength), are fitted together to seed 000 Fig. 9
// by `vdock calibrate-water`. The equations, and the variant tried and not kept:
// docs/simulator.md, "sim/water_optics.h".

#include <Eigen/Core>

namespace vdock::sim {

// Calibrated by `vdock calibrate-water` (docs/simulator.md, docs/figures/water_calibration/).
inline constexpr double kFtuScatteringPerMetre = 0.16;
// The ambient veil factor v (dimensionless), calibrated together with k_ftu.
inline constexpr double kAmbientVeilFactor = 0.45;

struct WaterOptics {
  // Per channel R, G, B, in 1/mm.
  Eigen::Array3d absorption_per_mm = Eigen::Array3d::Zero();
  Eigen::Array3d scattering_per_mm = Eigen::Array3d::Zero();
  double narrow_fraction = 0.5;                     // eta_n
  double wide_fraction = 0.35;                      // eta_w
  double narrow_sigma_rad = 0.0;                    // sigma_n
  double wide_sigma_rad = 0.0;                      // sigma_w
  double backscatter_vsf_per_sr = 0.0;              // beta(180 deg) / b, for the lamp's backscatter
  double ambient_veil_factor = kAmbientVeilFactor;  // v, see above

  double lostFraction() const { return 1.0 - narrow_fraction - wide_fraction; }
  Eigen::Array3d attenuation() const { return absorption_per_mm + scattering_per_mm; }
  // beta_D: attenuation of a flat, uniformly lit field (the blurs conserve its energy).
  Eigen::Array3d directAttenuation() const {
    return absorption_per_mm + lostFraction() * scattering_per_mm;
  }
  Eigen::Array3d singleScatterAlbedo() const { return scattering_per_mm / attenuation(); }
  // Diffuse attenuation of downwelling light, Kirk (1984): K_d = sqrt(a^2 + G a b) / mu0.
  Eigen::Array3d diffuseAttenuation() const;
};

// The water model at a turbidity (FTU), with the FTU constant k_ftu_per_m (1/m per FTU)
// and the ambient veil factor.
WaterOptics waterOpticsForTurbidity(double ftu, double k_ftu_per_m = kFtuScatteringPerMetre,
                                    double ambient_veil_factor = kAmbientVeilFactor);

struct PathTransmission {
  Eigen::Array3d unscattered, narrow, wide;  // T0, Tn, Tw
};
PathTransmission pathTransmission(const WaterOptics& w, double range_mm);

}  // namespace vdock::sim
