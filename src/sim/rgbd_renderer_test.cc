#include "sim/rgbd_renderer.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/testing.h"
#include "geometry/se3.h"
#include "sim/rgbd_randomization.h"

namespace vdock {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr uint64_t kDefaultColorHash =
    1589387794256678071ull;  // see DefaultAppearanceRendersTheFixedLookOfBefore
constexpr uint64_t kDefaultDepthHash = 15554054966544604515ull;

ConnectorScene tiltedScene() {
  ConnectorScene scene;
  // 380 mm in front, 30 mm right, 20 mm up, tilted by a few degrees.
  scene.T_camera_connector.linear() = rotationFromYawPitchRoll(10 * kDeg, 4 * kDeg, -3 * kDeg);
  scene.T_camera_connector.translation() = Eigen::Vector3d(30, -20, 380);
  return scene;
}

// Signed distance (px, positive inside) of pixel centres to the projection of a
// circle of radius r on the connector's front face.
cv::Mat projectedCircleDistance(const PinholeCamera& cam, const ConnectorScene& scene, double r) {
  std::vector<cv::Point2f> polygon;
  for (int k = 0; k < 720; ++k) {
    const double a = k * 0.5 * kDeg;
    const Eigen::Vector2d uv = cam.project(scene.T_camera_connector *
                                           Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0));
    polygon.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
  }
  cv::Mat dist(cam.height(), cam.width(), CV_32F);
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u)
      dist.at<float>(v, u) =
          static_cast<float>(cv::pointPolygonTest(polygon, cv::Point2f(u, v), true));
  return dist;
}

TEST(RgbdRenderer, RimSilhouetteMatchesItsAnalyticProjectionToAPixel) {
  const RgbdRenderer renderer(d435iSensor());
  const ConnectorScene scene = tiltedScene();
  const RgbdFrame f = renderer.render(scene, Lighting{}, testing::seedFromTestName());
  const PinholeCamera& cam = renderer.sensor().color;
  const cv::Mat outer = projectedCircleDistance(cam, scene, scene.connector.outerRadiusMm());
  const cv::Mat inner = projectedCircleDistance(cam, scene, scene.connector.boreRadiusMm());
  const Eigen::Isometry3d T_conn_cam = scene.T_camera_connector.inverse();
  int rim_inside = 0, wrong = 0;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const double d_out = outer.at<float>(v, u), d_in = inner.at<float>(v, u);
      const bool rim = f.surface.at<uint8_t>(v, u) == static_cast<uint8_t>(ConnectorSurface::kRim);
      // Where the pixel's ray meets the front face, to leave out the slots (and a
      // pixel around them).
      const Eigen::Vector3d ray = T_conn_cam.linear() * cam.pixelToRay(Eigen::Vector2d(u, v));
      const Eigen::Vector3d o = T_conn_cam.translation();
      const Eigen::Vector3d p = o - o.z() / ray.z() * ray;
      bool near_slot = false;
      for (double a_deg : scene.connector.slot_angles_deg) {
        const double a = a_deg * kDeg;
        const double across = -p.x() * std::sin(a) + p.y() * std::cos(a);
        const double along = p.x() * std::cos(a) + p.y() * std::sin(a);
        near_slot |= along > 0 && std::fabs(across) < 0.5 * scene.connector.slot_width_mm + 1.5;
      }
      if (near_slot) continue;
      const bool inside = d_out > 1.0 && d_in < -1.0;
      const bool outside = d_out < -1.0 || d_in > 1.0;
      if (inside) ++rim_inside;
      if ((inside && !rim) || (outside && rim)) ++wrong;
    }
  EXPECT_GT(rim_inside, 2000);
  EXPECT_EQ(wrong, 0);
}

TEST(RgbdRenderer, TankFaceDepthMatchesRayPlaneIntersectionWithinTheNoiseModel) {
  const RgbdRenderer renderer(d435iSensor());
  const ConnectorScene scene = tiltedScene();
  const RgbdFrame f = renderer.render(scene, Lighting{}, testing::seedFromTestName());
  const PinholeCamera& cam = renderer.sensor().color;
  // The tank face: z = tank_face_offset in the connector frame.
  const Eigen::Vector3d n = scene.T_camera_connector.linear().col(2);
  const double d =
      n.dot(scene.T_camera_connector * Eigen::Vector3d(0, 0, scene.tank_face_offset_mm));
  double sum2 = 0, sigma2 = 0;
  int count = 0, outliers = 0;
  for (int v = 5; v < cam.height() - 5; v += 3)
    for (int u = 5; u < cam.width() - 5; u += 3) {
      if (f.surface.at<uint8_t>(v, u) != static_cast<uint8_t>(ConnectorSurface::kTankFace))
        continue;
      const uint16_t z_mm = f.depth.at<uint16_t>(v, u);
      if (z_mm == 0) continue;
      const Eigen::Vector3d ray = cam.pixelToRay(Eigen::Vector2d(u, v));
      const double z = d / n.dot(ray);
      const double sigma = renderer.sensor().depthNoiseRmsMm(z);
      const double e = z_mm - z;
      if (std::fabs(e) > 5 * sigma + 0.5) ++outliers;
      sum2 += e * e;
      sigma2 += sigma * sigma + 1.0 / 12.0;  // noise plus 1 mm quantisation
      ++count;
    }
  ASSERT_GT(count, 10000);
  // Flying pixels at the connector's silhouette are the only allowed outliers.
  EXPECT_LT(outliers, count / 200);
  const double rms = std::sqrt(sum2 / count), expected = std::sqrt(sigma2 / count);
  EXPECT_NEAR(rms, expected, 0.15 * expected) << "rms " << rms << " expected " << expected;
}

TEST(RgbdRenderer, SameSeedSameImagesOtherSeedOtherNoise) {
  const RgbdRenderer renderer(d435iSensor());
  const ConnectorScene scene = tiltedScene();
  const uint64_t seed = testing::seedFromTestName();
  const RgbdFrame a = renderer.render(scene, Lighting{}, seed);
  const RgbdFrame b = renderer.render(scene, Lighting{}, seed);
  const RgbdFrame c = renderer.render(scene, Lighting{}, seed + 1);
  EXPECT_EQ(cv::norm(a.color, b.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.color, c.color, cv::NORM_L1), 1e5);
  EXPECT_GT(cv::countNonZero(a.depth != c.depth), 1000);
}

TEST(RgbdRenderer, DepthHasNoDataBelowMinimumRangeAndInTheDarkBore) {
  const RgbdRenderer renderer(d435iSensor());
  ConnectorScene scene;
  scene.T_camera_connector.translation() = Eigen::Vector3d(0, 0, 120);
  scene.tank_face_offset_mm = 20;  // tank face at 140 mm: everything too close
  RgbdFrame f = renderer.render(scene, Lighting{}, 1);
  EXPECT_EQ(cv::countNonZero(f.depth), 0);

  scene = tiltedScene();
  f = renderer.render(scene, Lighting{}, 2);
  int bore = 0, bore_holes = 0, rim = 0, rim_holes = 0;
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const auto s = static_cast<ConnectorSurface>(f.surface.at<uint8_t>(v, u));
      const bool hole = f.depth.at<uint16_t>(v, u) == 0;
      if (s == ConnectorSurface::kBoreFloor) bore++, bore_holes += hole;
      if (s == ConnectorSurface::kRim) rim++, rim_holes += hole;
    }
  ASSERT_GT(bore, 500);
  EXPECT_GT(bore_holes, bore / 3);
  EXPECT_LT(rim_holes, rim / 5);
}

// FNV-1a over the bytes of an image.
uint64_t imageHash(const cv::Mat& m) {
  uint64_t h = 1469598103934665603ull;
  for (int r = 0; r < m.rows; ++r) {
    const uint8_t* p = m.ptr<uint8_t>(r);
    for (size_t k = 0; k < m.cols * m.elemSize(); ++k) h = (h ^ p[k]) * 1099511628211ull;
  }
  return h;
}

// The default look is the renderer's fixed look of before the appearance was a field
// (issue 16): the hashes were printed by this test's frame rendered at main 73e0642.
TEST(RgbdRenderer, DefaultAppearanceRendersTheFixedLookOfBefore) {
  const RgbdRenderer renderer(d435iSensor());
  const RgbdFrame f = renderer.render(tiltedScene(), Lighting{}, 7);
  std::printf("color hash %llu depth hash %llu\n",
              static_cast<unsigned long long>(imageHash(f.color)),
              static_cast<unsigned long long>(imageHash(f.depth)));
  EXPECT_EQ(imageHash(f.color), kDefaultColorHash);
  EXPECT_EQ(imageHash(f.depth), kDefaultDepthHash);
}

TEST(RgbdRandomization, SameGeneratorSameLookAndEffectsOtherSeedOtherLook) {
  const RgbdRenderer renderer(d435iSensor());
  const ConnectorScene base = tiltedScene();
  const uint64_t seed = testing::seedFromTestName();
  auto renderWith = [&](uint64_t s) {
    std::mt19937_64 rng(s);
    ConnectorScene scene = base;
    scene.appearance = randomConnectorAppearance(rng, scene.connector);
    const Lighting light = randomLighting(rng, scene.T_camera_connector.translation());
    const RgbdFrame f = renderer.render(scene, light, 5);
    return applyRandomImageEffects(f.color, Eigen::Vector2d(350, 220), 40.0, rng);
  };
  const cv::Mat a = renderWith(seed), b = renderWith(seed), c = renderWith(seed + 1);
  ASSERT_EQ(a.type(), CV_8UC3);
  ASSERT_EQ(a.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / a.total(), 5.0);  // > 5 grey levels a pixel
}

TEST(RgbdRandomization, LooksVaryTheRimAgainstTheTankFace) {
  // Over 60 draws the rim is sometimes brighter and sometimes darker than the tank face
  // round it (no fixed contrast polarity), and the geometry (surface map) never changes.
  // Under the sanitizers (each render ~8x slower) the first 20 draws of the same seeded
  // sequence, with the same share required (a sixth of each kind): a renderer with a fixed
  // polarity gives 0 of one kind and fails in both builds. (Release, this seed: 10 brighter
  // and 8 darker in the first 20 draws, 31 and 23 in 60.)
#if defined(__SANITIZE_ADDRESS__)
  constexpr int kDraws = 20;
#else
  constexpr int kDraws = 60;
#endif
  const RgbdRenderer renderer(d435iSensor());
  const ConnectorScene base = tiltedScene();
  const RgbdFrame ref = renderer.render(base, Lighting{}, 9);
  std::mt19937_64 rng(testing::seedFromTestName());
  int brighter = 0, darker = 0;
  for (int k = 0; k < kDraws; ++k) {
    ConnectorScene scene = base;
    scene.appearance = randomConnectorAppearance(rng, scene.connector);
    const RgbdFrame f =
        renderer.render(scene, randomLighting(rng, Eigen::Vector3d(30, -20, 380)), 9);
    ASSERT_EQ(cv::norm(f.surface, ref.surface, cv::NORM_INF), 0.0);
    cv::Mat grey;
    cv::cvtColor(f.color, grey, cv::COLOR_BGR2GRAY);
    const double rim = cv::mean(grey, f.surface == uint8_t(ConnectorSurface::kRim))[0];
    const double tank = cv::mean(grey, f.surface == uint8_t(ConnectorSurface::kTankFace))[0];
    brighter += rim > tank + 10;
    darker += rim < tank - 10;
  }
  EXPECT_GE(brighter, kDraws / 6);
  EXPECT_GE(darker, kDraws / 6);
}

TEST(RgbdRenderer, DimLightGivesADarkerImageThanBrightLight) {
  const RgbdRenderer renderer(d435iSensor());
  Lighting dim, bright;
  dim.level = 0.2;
  bright.level = 1.6;
  const double m_dim = cv::mean(renderer.render(tiltedScene(), dim, 3).color)[1];
  const double m_bright = cv::mean(renderer.render(tiltedScene(), bright, 3).color)[1];
  EXPECT_LT(m_dim * 3, m_bright);
  if (const char* out = std::getenv("VDOCK_RENDER_OUT")) {
    const RgbdFrame f = renderer.render(tiltedScene(), Lighting{}, 3);
    cv::imwrite(std::string(out) + "/color.png", f.color);
    cv::Mat d8;
    f.depth.convertTo(d8, CV_8U, 255.0 / 600.0);
    cv::imwrite(std::string(out) + "/depth_vis.png", d8);
    cv::imwrite(std::string(out) + "/dim.png", renderer.render(tiltedScene(), dim, 3).color);
  }
}

}  // namespace
}  // namespace vdock
