// Physics of the renderer on cases with known answers.

#include "sim/stereo_renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/testing.h"
#include "sim/forward_scatter.h"

namespace vdock::sim {
namespace {

// A scene whose marker is far out of view: the camera sees only the pool.
Scene emptyPoolScene(double ftu, double lux) {
  Scene s = parseScene(
      "pool: {size_mm: [12000, 3000, 2000], walls: {albedo_rgb: [0.6, 0.6, 0.6]}}\n"
      "camera: {exposure: fixed, exposure_ms: 5, noise: false}\n"
      "frames:\n  - T_left_marker: {position_mm: [5000, 0, 600]}\n",
      "test.yaml", ".");
  s.water.turbidity_ftu = ftu;
  s.light.ambient_lux = lux;
  return s;
}

// Centre-pixel radiance of the left camera with the rig `distance_mm` from the far (+x) wall.
Eigen::Vector3d centreRadiance(StereoRenderer& r, double distance_mm) {
  const Scene& s = r.scene();
  Eigen::Isometry3d T_world_left = s.frames[0].T_world_left;
  T_world_left.translation().x() = 0.5 * s.pool.size_mm.x() - distance_mm;
  const RenderedPair p = r.render(T_world_left, s.frames[0].T_left_marker());
  const PinholeCamera& cam = s.rig.left;
  const int x = static_cast<int>(std::lround(cam.cx())),
            y = static_cast<int>(std::lround(cam.cy()));
  cv::Scalar m = cv::mean(p.left_radiance(cv::Rect(x - 2, y - 2, 5, 5)));
  return {m[2], m[1], m[0]};  // R, G, B
}

TEST(StereoRendererPhysics, LitPatchFollowsBeerLambertWithRange) {
  StereoRenderer r(emptyPoolScene(20.0, 1280.0));
  r.setSwitches({.backscatter = false, .forward_scatter = true, .keep_radiance = true});
  const Eigen::Array3d beta_d = r.waterOptics().directAttenuation();
  const Eigen::Vector3d near = centreRadiance(r, 1000.0), far = centreRadiance(r, 3000.0);
  for (int c = 0; c < 3; ++c) {
    const double measured = -std::log(far[c] / near[c]) / 2000.0;
    EXPECT_NEAR(measured, beta_d[c], 0.02 * beta_d[c]) << "channel " << c;
  }
}

TEST(StereoRendererPhysics, BackscatterTendsToItsLimitWithRange) {
  Scene s = emptyPoolScene(40.0, 1280.0);
  s.pool.walls.albedo_rgb.setZero();
  s.pool.floor.albedo_rgb.setZero();
  s.pool.floor.grout_rgb.setZero();
  StereoRenderer r(s);
  r.setSwitches({.backscatter = true, .forward_scatter = true, .keep_radiance = true});
  const Eigen::Array3d beta_b = r.waterOptics().attenuation();  // beta_B = c
  const double step = 500.0;
  const Eigen::Vector3d l1 = centreRadiance(r, 500.0), l2 = centreRadiance(r, 500.0 + step),
                        l3 = centreRadiance(r, 500.0 + 2 * step),
                        l_far = centreRadiance(r, 11000.0);
  for (int c = 0; c < 3; ++c) {
    // B(z) = B_inf (1 - exp(-beta_B z)): successive increments shrink by exp(-beta_B step).
    const double q = (l3[c] - l2[c]) / (l2[c] - l1[c]);
    EXPECT_NEAR(q, std::exp(-beta_b[c] * step), 0.01) << "channel " << c;
    const double b_inf = l1[c] + (l2[c] - l1[c]) / (1.0 - q);
    EXPECT_GT(l2[c], l1[c]);
    EXPECT_NEAR(l_far[c], b_inf, 0.01 * b_inf) << "channel " << c;
  }
}

TEST(StereoRendererPhysics, GlowKernelConservesEnergy) {
  cv::Mat narrow(240, 320, CV_32FC3, cv::Scalar::all(0)), wide = narrow.clone();
  cv::circle(narrow, {160, 120}, 10, cv::Scalar(1.0, 2.0, 3.0), -1);
  cv::circle(wide, {150, 110}, 12, cv::Scalar(4.0, 1.0, 0.5), -1);
  cv::Mat out;
  forwardScatter(narrow, wide, 3.6, 30.0, &out);
  const cv::Scalar in = cv::sum(narrow) + cv::sum(wide), got = cv::sum(out);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], in[c], 0.005 * in[c]) << "channel " << c;
  // And it spreads: the peak falls, light appears well outside the discs.
  double peak;
  cv::minMaxLoc(out.reshape(1), nullptr, &peak);
  EXPECT_LT(peak, 4.0);
  EXPECT_GT(out.at<cv::Vec3f>(120, 230)[0], 0.0f);
}

TEST(StereoRendererPhysics, ZeroTurbidityGivesTheClearWaterImage) {
  Scene s = parseScene("camera: {exposure: fixed, exposure_ms: 5, noise: false}\n", "t", ".");
  s.water.turbidity_ftu = 0.0;
  StereoRenderer full(s), clear(s);
  full.setSwitches({.backscatter = true, .forward_scatter = true, .keep_radiance = true});
  clear.setSwitches({.backscatter = false, .forward_scatter = false, .keep_radiance = true});
  const RenderedPair a = full.render(s.frames[0]), b = clear.render(s.frames[0]);
  cv::Mat diff;
  cv::absdiff(a.left_radiance, b.left_radiance, diff);
  double max_diff, max_val;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  cv::minMaxLoc(b.left_radiance.reshape(1), nullptr, &max_val);
  // Pure water still scatters a little (Jerlov I, mostly blue): its veil stays within
  // a few per cent of the brightest radiance.
  EXPECT_LT(max_diff, 0.03 * max_val);
  cv::Mat d8;
  cv::absdiff(a.left, b.left, d8);
  double max_dn;
  cv::minMaxLoc(d8.reshape(1), nullptr, &max_dn);
  EXPECT_LE(max_dn, 8.0);
  // With mud the same switches make a visible difference (the test can fail).
  s.water.turbidity_ftu = 20.0;
  StereoRenderer muddy(s);
  muddy.setSwitches({.backscatter = true, .forward_scatter = true, .keep_radiance = true});
  cv::absdiff(muddy.render(s.frames[0]).left, b.left, d8);
  cv::minMaxLoc(d8.reshape(1), nullptr, &max_dn);
  EXPECT_GT(max_dn, 20.0);
}

TEST(StereoRendererPhysics, SphereSilhouetteMatchesItsAnalyticProjection) {
  // Dark clear water: only the LED spheres emit, so the red channel is the silhouette.
  Scene s = parseScene(
      "light: {ambient_lux: 0, leds_ma: {red: 10, green: 10, blue: 10}}\n"
      "camera: {exposure: fixed, exposure_ms: 5, noise: false}\n"
      "frames:\n  - T_left_marker: {position_mm: [40, 20, 450], ypr_deg: [20, 10, 0]}\n",
      "t", ".");
  StereoRenderer r(s);
  r.setSwitches({.backscatter = false, .forward_scatter = false, .keep_radiance = true});
  const RenderedPair p = r.render(s.frames[0]);
  const Eigen::Isometry3d T_lm = s.frames[0].T_left_marker();
  for (int eye = 0; eye < 2; ++eye) {
    const PinholeCamera& cam = eye == 0 ? s.rig.left : s.rig.right;
    const Eigen::Isometry3d T = eye == 0 ? T_lm : s.rig.T_right_left * T_lm;
    const cv::Mat& rad = eye == 0 ? p.left_radiance : p.right_radiance;
    const MarkerSphere& sphere = s.marker.spheres[0];  // red
    const Eigen::Vector3d c = T * sphere.center_mm;
    const Eigen::Vector3d e1 = c.normalized().unitOrthogonal(), e2 = c.normalized().cross(e1);
    const double k = 1.0 - sphere.radius_mm * sphere.radius_mm / c.squaredNorm();
    std::vector<cv::Point2f> outline;
    for (int i = 0; i < 180; ++i) {
      const double a = 2 * M_PI * i / 180;
      const Eigen::Vector2d uv = cam.project(c * k + sphere.radius_mm * std::sqrt(k) *
                                                         (std::cos(a) * e1 + std::sin(a) * e2));
      outline.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    const cv::Rect box = (cv::boundingRect(outline) + cv::Size(8, 8) - cv::Point(4, 4)) &
                         cv::Rect(0, 0, rad.cols, rad.rows);
    double max_red = 0;
    cv::Mat red;
    cv::extractChannel(rad, red, 2);
    cv::minMaxLoc(red(box), nullptr, &max_red);
    int inside = 0, wrong = 0, wrong_far = 0;
    for (int y = box.y; y < box.y + box.height; ++y)
      for (int x = box.x; x < box.x + box.width; ++x) {
        const double dist = cv::pointPolygonTest(outline, cv::Point2f(x, y), true);
        const bool rendered = red.at<float>(y, x) > 0.5 * max_red;
        inside += dist > 0;
        if (rendered != (dist > 0)) {
          ++wrong;
          if (std::abs(dist) > 1.0) ++wrong_far;
        }
      }
    EXPECT_GT(inside, 1000) << "eye " << eye;
    EXPECT_EQ(wrong_far, 0) << "eye " << eye << " (" << wrong << " boundary pixels differ)";
  }
}

TEST(StereoRendererPhysics, SameSeedGivesIdenticalImages) {
  Scene s = parseScene("water: {turbidity_ftu: 20}\ncamera: {noise: true, seed: 42}\n", "t", ".");
  StereoRenderer a(s), b(s);
  const RenderedPair pa = a.render(s.frames[0], 3), pb = b.render(s.frames[0], 3);
  EXPECT_EQ(cv::norm(pa.left, pb.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(pa.right, pb.right, cv::NORM_INF), 0.0);
  s.camera.seed = 43;
  StereoRenderer c(s);
  EXPECT_GT(cv::norm(pa.left, c.render(s.frames[0], 3).left, cv::NORM_L1), 1000.0);
}

}  // namespace
}  // namespace vdock::sim
