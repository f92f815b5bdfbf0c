#include "target/connector_model.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/json_file.h"
#include "core/testing.h"

namespace vdock {
namespace {

std::string writeAndReadError(const nlohmann::json& j) {
  const auto path = testing::scratchDir() / "connector.json";
  writeJsonFile(path, j);
  try {
    readConnectorModel(path);
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

nlohmann::json seedJson() {
  return {{"units", "mm"},
          {"outer_diameter", 60},
          {"height", 90},
          {"bore_diameter", 40},
          {"slot_width", 5},
          {"slot_depth", 10},
          {"slot_angles_deg", {0, 120, 240}}};
}

TEST(ConnectorModel, ReadsTheSeedFileAndRoundTrips) {
  const auto dir = testing::scratchDir();
  writeJsonFile(dir / "c.json", seedJson());
  const ConnectorModel m = readConnectorModel(dir / "c.json");
  EXPECT_DOUBLE_EQ(m.outerRadiusMm(), 30.0);
  EXPECT_DOUBLE_EQ(m.boreRadiusMm(), 20.0);
  EXPECT_DOUBLE_EQ(m.slot_depth_mm, 10.0);
  ASSERT_EQ(m.slot_angles_deg.size(), 3u);
  EXPECT_DOUBLE_EQ(m.slot_angles_deg[2], 240.0);
  writeConnectorModel(dir / "d.json", m);
  const ConnectorModel n = readConnectorModel(dir / "d.json");
  EXPECT_EQ(n.slot_angles_deg, m.slot_angles_deg);
  EXPECT_DOUBLE_EQ(n.height_mm, 90.0);
}

TEST(ConnectorModel, MetresAreScaledToMillimetres) {
  auto j = seedJson();
  j["units"] = "m";
  j["outer_diameter"] = 0.06;
  j["height"] = 0.09;
  j["bore_diameter"] = 0.04;
  j["slot_width"] = 0.005;
  j["slot_depth"] = 0.01;
  const auto path = testing::scratchDir() / "c.json";
  writeJsonFile(path, j);
  EXPECT_NEAR(readConnectorModel(path).outer_diameter_mm, 60.0, 1e-9);
}

TEST(ConnectorModel, BadFieldsAreNamed) {
  auto j = seedJson();
  j.erase("height");
  EXPECT_EQ(writeAndReadError(j), "height");
  j = seedJson();
  j["bore_diameter"] = 70;
  EXPECT_EQ(writeAndReadError(j), "bore_diameter");
  j = seedJson();
  j["slot_width"] = -1;
  EXPECT_EQ(writeAndReadError(j), "slot_width");
  j = seedJson();
  j["slot_depth"] = 100;
  EXPECT_EQ(writeAndReadError(j), "slot_depth");
  j = seedJson();
  j["slot_angles_deg"] = {0, 3, 240};
  EXPECT_EQ(writeAndReadError(j), "slot_angles_deg");
  j = seedJson();
  j["slot_angles_deg"] = {0, "x"};
  EXPECT_EQ(writeAndReadError(j), "slot_angles_deg[1]");
  j = seedJson();
  j["units"] = "inch";
  EXPECT_EQ(writeAndReadError(j), "units");
  j = seedJson();
  j["colour"] = "red";
  EXPECT_EQ(writeAndReadError(j), "colour");
}

TEST(ConnectorModel, SlotSymmetryIsFoundFromTheAngles) {
  ConnectorModel m = seedConnector();
  EXPECT_NEAR(m.slotSymmetryDeg(), 120.0, 1e-9);
  m.slot_angles_deg = {0, 90, 180, 270};
  EXPECT_NEAR(m.slotSymmetryDeg(), 90.0, 1e-9);
  m.slot_angles_deg = {0, 100, 240};
  EXPECT_NEAR(m.slotSymmetryDeg(), 360.0, 1e-9);
  m.slot_angles_deg = {0, 180};
  EXPECT_NEAR(m.slotSymmetryDeg(), 180.0, 1e-9);
}

}  // namespace
}  // namespace vdock
