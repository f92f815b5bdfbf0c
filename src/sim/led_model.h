#pragma once
// The marker's light: an LED inside a white diffuser sphere under a coloured balloon
// (seeds 000/002). With the LED off the sphere is a passive coloured ball.
//
//   flux(I) = flux_10mA * (I / 10 mA)^0.9            (LEDs are slightly sub-linear)
//   L_emit_c = eta_diffuser * flux / (4 pi^2 r^2) * led_rgb_c * balloon_c
//   albedo_c = diffuser_albedo * balloon_c^2          (light passes the balloon twice)
// led_rgb is the LED's colour in camera channels scaled to unit luminance, so the
// luminance of the sphere is the photometric Phi / (4 pi^2 r^2) (reference.md, firm)
// times what the diffuser and balloon pass. Fluxes, spectra and transmittances are
// estimates (typical 5 mm LEDs, latex balloons), documented in docs/simulator.md.

#include <string>

#include <Eigen/Core>

namespace vdock::sim {

struct SphereAppearance {
  Eigen::Array3d emitted_rgb = Eigen::Array3d::Zero();  // cd/m^2-equivalent per channel
  Eigen::Array3d albedo_rgb = Eigen::Array3d::Constant(0.8);
};

// LED flux (lm) of the named colour at current_ma (0..16 mA).
double ledFluxLumen(const std::string& color, double current_ma);

// The sphere of colour `color` (red, green, blue, or another: then a white LED and a
// clear balloon), radius radius_mm, with its LED at current_ma.
SphereAppearance sphereAppearance(const std::string& color, double radius_mm, double current_ma);

}  // namespace vdock::sim
