// The connector, hand-eye and arm-experiment commands end to end (issue 5): a good run
// prints or writes what it should; bad input (an unreadable depth image, RGB and depth
// of different sizes, a malformed pose list, an unknown detector) ends with one line on
// stderr naming the culprit and a non-zero exit, never a crash.

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/testing.h"
#include "support/cli_run.h"

namespace {

using vdock::testing::CliRun;
using vdock::testing::expectOneLineError;
using vdock::testing::slurp;
using vdock::testing::vdock;

const std::string kSource = VDOCK_SOURCE_DIR;

class CliArm : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = vdock::testing::scratchDir(); }
  // A rendered D435i frame of the connector in dir_/name (colour.png, depth.png, ...).
  std::filesystem::path render(const std::string& name) {
    const CliRun r = vdock("render-connector --out " + (dir_ / name).string() +
                               " --position 10,-5,400 --ypr 10,2,-1 --seed 5",
                           dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir_ / name;
  }
  std::string estimate(const std::filesystem::path& frame, const std::string& depth) {
    return "estimate-connector --rgbd " + (frame / "camera.yaml").string() + " --connector " +
           (frame / "connector.json").string() + " --color " + (frame / "colour.png").string() +
           " --depth " + depth;
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(CliArm, EstimateConnectorFindsTheRenderedConnector) {
  const auto frame = render("frame");
  const CliRun r = vdock(estimate(frame, (frame / "depth.png").string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["detected"].get<bool>());
  const auto truth = nlohmann::json::parse(slurp(frame / "truth.json"));
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(j["position_mm"][i].get<double>(),
                truth["T_camera_connector"]["position_mm"][i].get<double>(), 2.0);
}

TEST_F(CliArm, EstimateConnectorRefusesAnUnreadableDepthImage) {
  const auto frame = render("frame");
  write("depth_garbage.png", "not a png at all");
  const std::string depth = (dir_ / "depth_garbage.png").string();
  expectOneLineError(vdock(estimate(frame, depth), dir_), depth);
  expectOneLineError(vdock(estimate(frame, (dir_ / "no_such.png").string()), dir_), "no_such.png");
  // An 8-bit image where the 16-bit depth should be.
  expectOneLineError(vdock(estimate(frame, (frame / "colour.png").string()), dir_), "depth");
}

TEST_F(CliArm, EstimateConnectorRefusesDepthOfAnotherSizeThanTheColourImage) {
  const auto frame = render("frame");
  const std::string depth = (dir_ / "depth_320x240.png").string();
  ASSERT_TRUE(cv::imwrite(depth, cv::Mat(240, 320, CV_16UC1, cv::Scalar(400))));
  const CliRun r = vdock(estimate(frame, depth), dir_);
  expectOneLineError(r, depth);
  EXPECT_NE(r.err.find("320x240"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("640x480"), std::string::npos) << r.err;
}

TEST_F(CliArm, HandEyeRefusesAMalformedPoseListNamingTheField) {
  write("poses.json", R"({"stations": [
      {"T_base_flange": {"position_mm": [700, 0, 400], "quaternion_wxyz": [1, 0, 0, 0]},
       "T_camera_target": {"position_mm": [0, 0, 400], "quaternion_wxyz": [1, 0, 0, 0]}},
      {"T_base_flange": {"position_mm": [700, 50, 400], "quaternion_wxyz": [1, 0, 0, 0]},
       "T_camera_target": {"position_mm": [0, 0, 400]}}]})");
  const std::string poses = (dir_ / "poses.json").string();
  const CliRun r = vdock("handeye --poses " + poses + " --method park", dir_);
  expectOneLineError(r, poses);
  EXPECT_NE(r.err.find("stations[1].T_camera_target"), std::string::npos) << r.err;
  write("broken.json", R"({"stations": [ {"T_base_flange": )");
  expectOneLineError(vdock("handeye --poses " + (dir_ / "broken.json").string(), dir_),
                     "broken.json");
}

TEST_F(CliArm, HandEyeRecoversTheShippedSyntheticSession) {
  const CliRun r =
      vdock("handeye --poses " + kSource + "/data/handeye/synthetic_session.json", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("T_flange_camera"));
}

TEST_F(CliArm, ArmExperimentQuickWritesAValidSummary) {
  const std::filesystem::path out = dir_ / "arm_position";
  const CliRun r =
      vdock("experiment arm-position --quick --detectors classic --out " + out.string() +
                " --table " + kSource + "/data/seed003/table_A1.csv --arm " + kSource +
                "/data/seed003/arm.json --origin-table " + kSource + "/data/seed003/table_A1.csv",
            dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[2/2"), std::string::npos) << r.out;  // a progress line per trial
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  const auto& c = s["classic"];
  EXPECT_EQ(c["trials"], 2);
  EXPECT_EQ(c["docked"], 2) << s.dump(1);
  EXPECT_LT(c["position_error_mm_mean"].get<double>(), 2.0);
  EXPECT_LT(c["attitude_error_deg_mean"].get<double>(), 0.5);
  EXPECT_GT(c["dock_time_s_mean"].get<double>(), 1.0);
  EXPECT_EQ(s["seed_003"]["yolov8"]["trials"], 2);
  const std::string csv = slurp(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;  // header + 2 rows
  for (const char* f : {"fig8_spatial.png", "fig9_position_error.png"})
    EXPECT_GT(std::filesystem::file_size(out / f), 1000u) << f;
}

TEST_F(CliArm, ArmExperimentRefusesAnUnknownDetectorInOneLine) {
  const CliRun r = vdock(
      "experiment arm-time --quick --detectors classic,nonesuch --out " + (dir_ / "x").string() +
          " --table " + kSource + "/data/seed003/table_A3.csv --arm " + kSource +
          "/data/seed003/arm.json --origin-table " + kSource + "/data/seed003/table_A1.csv",
      dir_);
  expectOneLineError(r, "detector 'nonesuch' is not in this build");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(CliArm, ArmExperimentRunsTheLearnedDetectorOrSaysInOneLineThatItIsNotBuilt) {
  const std::filesystem::path out = dir_ / "learned";
  const CliRun r =
      vdock("experiment arm-time --quick --detectors learned --out " + out.string() + " --table " +
                kSource + "/data/seed003/table_A3.csv --arm " + kSource +
                "/data/seed003/arm.json --origin-table " + kSource + "/data/seed003/table_A1.csv",
            dir_);
  if (r.exit_code == 0) {
    const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(s["learned"]["trials"], 2);
  } else {
    expectOneLineError(r, "detector 'learned' is not in this build");
  }
}

TEST_F(CliArm, ArmExperimentRefusesAMissingTable) {
  expectOneLineError(vdock("experiment arm-pose --out " + (dir_ / "x").string() + " --table " +
                               (dir_ / "none.csv").string(),
                           dir_),
                     "none.csv");
}

}  // namespace
