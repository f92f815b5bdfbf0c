#include "sim/seed_fitness.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vdock::sim {

namespace {
constexpr double kMinSaturation = 0.3, kMinValue = 0.15, kBrightLuma = 0.55;

struct HueWindow {
  double center_deg, half_width_deg;
};

HueWindow windowFor(const std::string& name) {
  if (name == "red") return {0.0, 30.0};
  if (name == "green") return {120.0, 40.0};
  if (name == "blue") return {230.0, 35.0};
  return {0.0, -1.0};  // never matches
}

struct PixelClass {
  bool hue_match;
  bool bright;
};

PixelClass classify(const cv::Mat& img, const Eigen::Vector2d& uv, const HueWindow& w) {
  const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
  if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) return {false, false};
  const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
  const double b = p[0] / 255.0, g = p[1] / 255.0, r = p[2] / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double luma = 0.299 * r + 0.587 * g + 0.114 * b;
  const bool bright = luma >= kBrightLuma;
  if (mx < kMinValue || mx <= 0 || (mx - mn) / mx < kMinSaturation) return {false, bright};
  double h;
  const double d = mx - mn;
  if (mx == r)
    h = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
  else if (mx == g)
    h = 60.0 * ((b - r) / d + 2.0);
  else
    h = 60.0 * ((r - g) / d + 4.0);
  double dh = std::abs(h - w.center_deg);
  dh = std::min(dh, 360.0 - dh);
  return {dh <= w.half_width_deg, bright};
}
}  // namespace

SeedFitness seedFitness(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const StereoRig& rig,
                        const MarkerModel& marker, const Eigen::Isometry3d& T_left_marker) {
  const cv::Mat* imgs[2] = {&left_bgr, &right_bgr};
  const PinholeCamera* cams[2] = {&rig.left, &rig.right};
  const Eigen::Isometry3d T_cam_marker[2] = {T_left_marker, rig.T_right_left * T_left_marker};
  double hue_sum = 0, bright_sum = 0;
  int terms = 0;
  for (int e = 0; e < 2; ++e) {
    for (const auto& s : marker.spheres) {
      const Eigen::Vector3d c = T_cam_marker[e] * s.center_mm;
      const HueWindow w = windowFor(marker.colors[s.color].name);
      ++terms;
      if (c.z() <= s.radius_mm) continue;
      // Projected disk: centre and radius from the projected silhouette circle.
      const Eigen::Vector2d uv = cams[e]->project(c);
      const Eigen::Vector3d e1 = c.normalized().unitOrthogonal();
      const double k = 1.0 - s.radius_mm * s.radius_mm / c.squaredNorm();
      const Eigen::Vector3d edge = c * k + s.radius_mm * std::sqrt(k) * e1;
      const double r_px = (cams[e]->project(edge) - uv).norm();
      int in_hue = 0, in_bright = 0, n_in = 0, out_hue = 0, out_bright = 0, n_out = 0;
      const auto sampleRing = [&](double rho, int count, bool inner) {
        for (int i = 0; i < count; ++i) {
          const double a = 2 * std::numbers::pi * i / count;
          const PixelClass pc =
              classify(*imgs[e], uv + rho * r_px * Eigen::Vector2d(std::cos(a), std::sin(a)), w);
          if (inner) {
            ++n_in;
            in_hue += pc.hue_match;
            in_bright += pc.bright;
          } else {
            ++n_out;
            out_hue += pc.hue_match;
            out_bright += pc.bright;
          }
        }
      };
      sampleRing(0.0, 1, true);
      sampleRing(0.3, 6, true);
      sampleRing(0.6, 12, true);
      sampleRing(0.85, 18, true);
      sampleRing(1.25, 18, false);
      sampleRing(1.5, 18, false);
      hue_sum += std::clamp(double(in_hue) / n_in - double(out_hue) / n_out, 0.0, 1.0);
      bright_sum += std::clamp(double(in_bright) / n_in - double(out_bright) / n_out, 0.0, 1.0);
    }
  }
  SeedFitness f;
  f.hue = terms ? hue_sum / terms : 0;
  f.brightness = terms ? bright_sum / terms : 0;
  f.combined = f.hue + f.brightness - f.hue * f.brightness;
  return f;
}

}  // namespace vdock::sim
