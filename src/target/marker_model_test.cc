#include "target/marker_model.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing.h"

namespace vdock {
namespace {

std::filesystem::path writeMarker(const std::string& text) {
  const auto p = testing::scratchDir() / "marker.json";
  std::ofstream(p) << text;
  return p;
}

std::string expectFieldError(const std::string& text) {
  try {
    readMarkerModel(writeMarker(text));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("marker.json"), std::string::npos);
    return e.field();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(MarkerModel, SeedMarkerRoundTripsThroughFile) {
  const auto p = testing::scratchDir() / "m.json";
  writeMarkerModel(p, seedMarker());
  const MarkerModel m = readMarkerModel(p);
  ASSERT_EQ(m.spheres.size(), 3u);
  EXPECT_EQ(m.colors[m.spheres[2].color].name, "blue");
  EXPECT_DOUBLE_EQ(m.spheres[1].center_mm.x(), 50.0);
  ASSERT_TRUE(m.box.has_value());
}

TEST(MarkerModel, ReadsMetresAndCustomColours) {
  const auto m = readMarkerModel(writeMarker(R"({"units": "m",
    "colors": {"orange": {"hue_deg": 30, "half_width_deg": 12}},
    "spheres": [{"color": "orange", "center": [0, 0, 0], "radius": 0.02},
                {"color": "green", "center": [0.1, 0, 0], "radius": 0.02},
                {"color": "green", "center": [0, 0.1, 0], "radius": 0.02},
                {"color": "blue", "center": [0, 0, 0.1], "radius": 0.02}]})"));
  ASSERT_EQ(m.spheres.size(), 4u);
  EXPECT_EQ(m.colors.size(), 3u);
  EXPECT_DOUBLE_EQ(m.spheres[1].center_mm.x(), 100.0);
  EXPECT_DOUBLE_EQ(m.spheres[0].radius_mm, 20.0);
  EXPECT_DOUBLE_EQ(m.colors[0].hue_deg, 30.0);
}

TEST(MarkerModel, RejectsBadFilesNamingTheField) {
  EXPECT_EQ(expectFieldError(R"({"spheres": [{"color": "red", "center": [0,0,0], "radius": 20},
      {"color": "blue", "center": [100,0,0], "radius": 20}]})"),
            "spheres");
  EXPECT_EQ(expectFieldError(R"({"spheres": [{"color": "purple", "center": [0,0,0], "radius": 20},
      {"color": "blue", "center": [100,0,0], "radius": 20},
      {"color": "green", "center": [0,100,0], "radius": 20}]})"),
            "spheres[0].color");
  EXPECT_EQ(expectFieldError(R"({"spheres": [{"color": "red", "center": [0,0,0], "radius": -1},
      {"color": "blue", "center": [100,0,0], "radius": 20},
      {"color": "green", "center": [0,100,0], "radius": 20}]})"),
            "spheres[0].radius");
  EXPECT_EQ(expectFieldError(R"({"units": "inch", "spheres": []})"), "units");
  EXPECT_EQ(expectFieldError(R"({"spheres": [{"color": "red", "center": [0,0,0], "radius": 20},
      {"color": "blue", "center": [100,0,0], "radius": 20},
      {"color": "green", "center": [200,0,0], "radius": 20}]})"),
            "spheres");
  EXPECT_EQ(expectFieldError(R"({"spheres": [{"color": "red", "center": [0,0], "radius": 20},
      {"color": "blue", "center": [100,0,0], "radius": 20},
      {"color": "green", "center": [0,100,0], "radius": 20}]})"),
            "center");
  EXPECT_EQ(expectFieldError(R"({"spheres": 3, "typo": 1})"), "typo");
  EXPECT_EQ(expectFieldError("not json"), "");
}

}  // namespace
}  // namespace vdock
