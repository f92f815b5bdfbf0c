#include "sim/led_model.h"

#include <cmath>
#include <numbers>

namespace vdock::sim {

namespace {
constexpr double kDiffuserAlbedo = 0.9;      // white plastic ball: estimate
constexpr double kDiffuserEfficiency = 0.8;  // share of the LED flux leaving the ball: estimate

struct LedColour {
  double flux_10ma_lm;     // estimate: typical 5 mm LEDs
  Eigen::Array3d rgb;      // colour in camera channels (R, G, B), before scaling: estimate
  Eigen::Array3d balloon;  // balloon transmittance: estimate
};

LedColour colour(const std::string& name) {
  if (name == "red") return {0.5, {1.0, 0.06, 0.03}, {0.85, 0.12, 0.12}};
  if (name == "green") return {1.2, {0.10, 1.0, 0.30}, {0.15, 0.80, 0.30}};
  if (name == "blue") return {0.30, {0.02, 0.15, 1.0}, {0.12, 0.25, 0.85}};
  return {1.0, {1.0, 1.0, 1.0}, {0.9, 0.9, 0.9}};
}

Eigen::Array3d unitLuminance(const Eigen::Array3d& rgb) {
  const double y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
  return rgb / y;
}
}  // namespace

double ledFluxLumen(const std::string& color, double current_ma) {
  if (current_ma <= 0.0) return 0.0;
  return colour(color).flux_10ma_lm * std::pow(current_ma / 10.0, 0.9);
}

SphereAppearance sphereAppearance(const std::string& color, double radius_mm, double current_ma) {
  const LedColour c = colour(color);
  SphereAppearance s;
  const double r_m = radius_mm * 1e-3;
  const double luminance = kDiffuserEfficiency * ledFluxLumen(color, current_ma) /
                           (4.0 * std::numbers::pi * std::numbers::pi * r_m * r_m);
  s.emitted_rgb = luminance * unitLuminance(c.rgb) * c.balloon;
  s.albedo_rgb = kDiffuserAlbedo * c.balloon * c.balloon;
  return s;
}

}  // namespace vdock::sim
