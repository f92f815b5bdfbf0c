// The fast renderer against the reference renderer it replaced (the straightforward
// per-pixel renderer of main at commit b9dcc0f, before the speed work of session 3):
// statistics of the default scene (seed marker at 600 mm, LEDs on, auto exposure) at
// 0, 20 and 40 FTU, by day (1280 lx) and by night (0 lx). The reference figures below
// were measured with that renderer (same scene, same statistics); a change to the
// physics moves them and must be re-measured on purpose.
//
//   mean_dn     mean 8-bit value per channel (B, G, R) of the noise-free left image
//   noisy_dn    the same with sensor noise on (seed 7, frame 0)
//   centroid    per sphere (red, green, blue), the centroid in the left image of its
//               colour channel's radiance above the level on the border of a window
//               of three projected radii around the projected centre

#include <array>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "sim/stereo_renderer.h"

namespace vdock::sim {
namespace {

struct Condition {
  double ftu, lux;
};
constexpr std::array<Condition, 6> kConditions = {
    {{0, 1280}, {20, 1280}, {40, 1280}, {0, 0}, {20, 0}, {40, 0}}};

struct PairStatistics {
  std::array<double, 3> mean_dn, noisy_dn, std_dn;
  std::array<std::array<double, 2>, 3> centroid;  // per sphere, x y px
};

std::array<double, 2> sphereCentroid(const Scene& s, const cv::Mat& radiance, int sphere) {
  const MarkerSphere& ms = s.marker.spheres[sphere];
  const Eigen::Vector3d c = s.frames[0].T_left_marker() * ms.center_mm;
  const Eigen::Vector2d uv = s.rig.left.project(c);
  const double r_px = s.rig.left.fx() * ms.radius_mm / c.norm();
  const int half = static_cast<int>(std::ceil(3.0 * r_px));
  const cv::Rect win(static_cast<int>(std::lround(uv.x())) - half,
                     static_cast<int>(std::lround(uv.y())) - half, 2 * half + 1, 2 * half + 1);
  EXPECT_EQ(win & cv::Rect(0, 0, radiance.cols, radiance.rows), win);
  // Channel of the sphere's colour (BGR order): red 2, green 1, blue 0.
  const std::string& name = s.marker.colors[ms.color].name;
  const int ch = name == "red" ? 2 : name == "green" ? 1 : 0;
  double border = 0;
  int n_border = 0;
  for (int y = win.y; y < win.y + win.height; ++y)
    for (int x = win.x; x < win.x + win.width; ++x)
      if (y == win.y || x == win.x || y == win.y + win.height - 1 || x == win.x + win.width - 1) {
        border += radiance.at<cv::Vec3f>(y, x)[ch];
        ++n_border;
      }
  border /= n_border;
  double sw = 0, sx = 0, sy = 0;
  for (int y = win.y; y < win.y + win.height; ++y)
    for (int x = win.x; x < win.x + win.width; ++x) {
      const double w = std::max(0.0, radiance.at<cv::Vec3f>(y, x)[ch] - border);
      sw += w, sx += w * x, sy += w * y;
    }
  return {sx / sw, sy / sw};
}

PairStatistics measure(StereoRenderer& r, const Condition& k) {
  Water water = r.scene().water;
  water.turbidity_ftu = k.ftu;
  r.setWater(water);
  Light light = r.scene().light;
  light.ambient_lux = k.lux;
  r.setLight(light);
  CameraSettings cam = r.scene().camera;
  cam.noise = false;
  r.setCameraSettings(cam);
  r.setSwitches({.backscatter = true, .forward_scatter = true, .keep_radiance = true});
  const RenderedPair clean = r.render(r.scene().frames[0], 0);
  cam.noise = true;
  r.setCameraSettings(cam);
  r.setSwitches({});
  const RenderedPair noisy = r.render(r.scene().frames[0], 0);
  PairStatistics st;
  cv::Scalar m = cv::mean(clean.left), mn, sd;
  cv::meanStdDev(noisy.left, mn, sd);
  for (int c = 0; c < 3; ++c) {
    st.mean_dn[c] = m[c];
    st.noisy_dn[c] = mn[c];
    st.std_dn[c] = sd[c];
  }
  for (int i = 0; i < 3; ++i) st.centroid[i] = sphereCentroid(r.scene(), clean.left_radiance, i);
  return st;
}

// Measured with the reference renderer (b9dcc0f), in the order of kConditions.
constexpr double kReference[6][3 + 3 + 3 + 6] = {
#include "sim/stereo_renderer_reference.inc"
};

TEST(StereoRendererReference, MatchesTheReferenceRendererAtEveryTurbidityDayAndNight) {
  Scene s = parseScene("camera: {seed: 7}\n", "reference.yaml", ".");
  StereoRenderer r(s);
  const bool print = std::getenv("VDOCK_PRINT_RENDER_REFERENCE") != nullptr;
  for (size_t i = 0; i < kConditions.size(); ++i) {
    const PairStatistics st = measure(r, kConditions[i]);
    if (print) {
      std::printf("    {");
      for (double v : st.mean_dn) std::printf("%.4f, ", v);
      for (double v : st.noisy_dn) std::printf("%.4f, ", v);
      for (double v : st.std_dn) std::printf("%.4f, ", v);
      for (const auto& c : st.centroid) std::printf("%.4f, %.4f, ", c[0], c[1]);
      std::printf("},\n");
      continue;
    }
    const double* ref = kReference[i];
    const std::string where = "at " + std::to_string(kConditions[i].ftu) + " FTU, " +
                              std::to_string(kConditions[i].lux) + " lx";
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(st.mean_dn[c], ref[c], 0.3) << where << ", channel " << c;
      EXPECT_NEAR(st.noisy_dn[c], ref[3 + c], 0.3) << where << ", channel " << c;
      // Noise (and the scene's texture) keeps its spread within 2 %.
      EXPECT_NEAR(st.std_dn[c], ref[6 + c], 0.02 * ref[6 + c]) << where << ", channel " << c;
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(st.centroid[k][0], ref[9 + 2 * k], 0.1) << where << ", sphere " << k;
      EXPECT_NEAR(st.centroid[k][1], ref[10 + 2 * k], 0.1) << where << ", sphere " << k;
    }
  }
}

}  // namespace
}  // namespace vdock::sim
