#include "sim/scene.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace vdock::sim {
namespace {

std::string fieldOfError(const std::string& yaml) {
  try {
    parseScene(yaml, "test.yaml", ".");
  } catch (const InputError& e) {
    return e.field();
  }
  return "<no error>";
}

TEST(SceneFile, EmptySceneGivesSeedMarker600mmInFront) {
  const Scene s = parseScene("", "test.yaml", ".");
  ASSERT_EQ(s.frames.size(), 1u);
  const Eigen::Isometry3d T = s.frames[0].T_left_marker();
  EXPECT_NEAR(T.translation().z(), 600.0, 1e-9);
  EXPECT_NEAR(T.translation().x(), 60.0, 1e-9);
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_EQ(s.marker.spheres.size(), 3u);
}

TEST(SceneFile, ReadsConditionsAndFrames) {
  const Scene s = parseScene(
      "water: {turbidity_ftu: 20}\n"
      "light: {ambient_lux: 80, leds_ma: {red: 7, green: 11, blue: 2}}\n"
      "camera: {exposure: fixed, exposure_ms: 8, noise: false, seed: 7}\n"
      "frames:\n"
      "  - T_left_marker: {position_mm: [0, 0, 500], ypr_deg: [10, 0, 0]}\n"
      "  - T_left_marker: {position_mm: [20, 0, 700]}\n",
      "test.yaml", ".");
  EXPECT_EQ(s.water.turbidity_ftu, 20.0);
  EXPECT_EQ(s.light.ambient_lux, 80.0);
  EXPECT_FALSE(s.camera.auto_exposure);
  EXPECT_FALSE(s.camera.noise);
  EXPECT_EQ(s.camera.seed, 7u);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_NEAR(s.frames[1].T_left_marker().translation().z(), 700.0, 1e-9);
}

TEST(SceneFile, TrajectoryInterpolatesFrames) {
  const Scene s = parseScene(
      "trajectory: {count: 5, start: {T_left_marker: {position_mm: [0, 0, 400]}},"
      " end: {T_left_marker: {position_mm: [0, 0, 800]}}}\n",
      "test.yaml", ".");
  ASSERT_EQ(s.frames.size(), 5u);
  EXPECT_NEAR(s.frames[2].T_left_marker().translation().z(), 600.0, 1e-9);
}

TEST(SceneFile, BadFieldsFailNamingTheField) {
  EXPECT_EQ(fieldOfError("water: {turbidity_ftu: -1}\n"), "water.turbidity_ftu");
  EXPECT_EQ(fieldOfError("water: {turbidty_ftu: 3}\n"), "water.turbidty_ftu");
  EXPECT_EQ(fieldOfError("wather: {}\n"), "wather");
  EXPECT_EQ(fieldOfError("light: {leds_ma: {red: 20}}\n"), "light.leds_ma.red");
  EXPECT_EQ(fieldOfError("frames:\n  - T_left_marker: {position_mm: [0, .nan, 600]}\n"),
            "frames[0].T_left_marker.position_mm[1]");
  EXPECT_EQ(fieldOfError("frames:\n  - T_left_marker: {position_mm: [0, 0, -600]}\n"),
            "frames[0].T_left_marker");
  EXPECT_EQ(fieldOfError("camera: {exposure: sometimes}\n"), "camera.exposure");
  EXPECT_EQ(fieldOfError("pool: {floor: {albedo_rgb: [0.5, 2, 0.5]}}\n"),
            "pool.floor.albedo_rgb[1]");
}

TEST(SceneFile, MissingFileFailsNamingIt) {
  try {
    readScene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/scene.yaml");
  }
}

}  // namespace
}  // namespace vdock::sim
