// The connector, hand-eye and arm-experiment commands end to end (issue 5): a good run
// prints or writes what it should; bad input (an unreadable depth image, RGB and depth
// of different sizes, a malformed pose list, an unknown detector) ends with one line on
// stderr naming the culprit and a non-zero exit, never a crash.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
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
  // A one-view RGB-D image set (evaluate-connector --images) of a render-connector frame.
  std::filesystem::path renderedSet(const std::string& name) {
    const auto frame = render(name);
    const auto truth = nlohmann::json::parse(slurp(frame / "truth.json"));
    const nlohmann::json set = {{"r0",
                                 {{"color", "colour.png"},
                                  {"depth", "depth.png"},
                                  {"T_camera_connector", truth["T_camera_connector"]},
                                  {"in_seed_range", true},
                                  {"conditions", {{"finish", "vdock"}, {"bore", "dark"}}}}}};
    std::ofstream(frame / "truth.json") << set.dump();
    return frame;
  }
  std::string evaluateImages(const std::filesystem::path& set, const std::filesystem::path& out) {
    return "evaluate-connector --detectors classic --images " + set.string() + " --out " +
           out.string();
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

TEST_F(CliArm, EstimateConnectorReportsStartUpAndPerFrameCostsSeparately) {
  const auto frame = render("frame");
  const CliRun r = vdock(estimate(frame, (frame / "depth.png").string()) + " --repeat 3", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["repeat"].get<int>(), 3);
  // Start-up (libraries, files) before the first frame; the first and the last frame.
  EXPECT_GT(j["startup_cpu_ms"].get<double>(), 0.0);
  EXPECT_GT(j["first_frame_cpu_ms"].get<double>(), 0.0);
  EXPECT_GT(j["cpu_ms"].get<double>(), 0.0);
  EXPECT_GT(j["time_ms"].get<double>(), 0.0);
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

TEST_F(CliArm, EvaluateConnectorImagesFindsAVdockRenderWithinAMillimetre) {
  const auto set = renderedSet("set");
  const CliRun r = vdock(evaluateImages(set, dir_ / "out"), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(nlohmann::json::parse(r.out), s);
  const auto& all = s["detectors"]["classic"]["all"];
  EXPECT_EQ(all["views"], 1);
  EXPECT_EQ(all["within_10mm"], 1) << s.dump(1);
  EXPECT_DOUBLE_EQ(all["recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(all["false_detection_rate"].get<double>(), 0.0);
  EXPECT_LT(all["position_error_mm"]["median"].get<double>(), 1.0);
  EXPECT_LT(all["attitude_error_deg"]["median"].get<double>(), 0.5);
  EXPECT_EQ(s["detectors"]["classic"]["inside_seed_range"]["views"], 1);
  EXPECT_EQ(s["detectors"]["classic"]["outside_seed_range"]["views"], 0);
  const std::string csv = slurp(dir_ / "out" / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;  // header + 1 row
  EXPECT_NE(csv.find("r0,classic,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",vdock,dark,1,"), std::string::npos) << csv;
}

// The committed fixture: three views of the Cycles set (two inside seed 003's range, one
// outside); the summary's counts must match the rows of results.csv.
TEST_F(CliArm, EvaluateConnectorImagesScoresTheCyclesFixtureConsistently) {
  const std::filesystem::path set = kSource + "/tests/fixtures/cycles_rgbd_3views";
  const CliRun r = vdock(evaluateImages(set, dir_ / "out"), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "out" / "summary.json"));
  const auto& c = s["detectors"]["classic"];
  EXPECT_EQ(s["views"], 3);
  EXPECT_EQ(s["inside_seed_range"], 2);
  EXPECT_EQ(c["inside_seed_range"]["views"], 2);
  EXPECT_EQ(c["outside_seed_range"]["views"], 1);
  std::stringstream csv(slurp(dir_ / "out" / "results.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0, detected = 0, within = 0, false_detections = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    ASSERT_GE(f.size(), 13u) << line;
    ++rows;
    detected += f[6] == "1";
    within += f[11] == "1";
    false_detections += f[12] == "1";
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(c["all"]["detected"], detected);
  EXPECT_EQ(c["all"]["within_10mm"], within);
  EXPECT_EQ(c["all"]["false_detections"], false_detections);
  EXPECT_EQ(c["all"]["detected"].get<int>(),
            c["all"]["within_10mm"].get<int>() + c["all"]["false_detections"].get<int>());
  EXPECT_DOUBLE_EQ(c["all"]["recall"].get<double>(), within / 3.0);
}

TEST_F(CliArm, EvaluateConnectorImagesRefusesBadSetsInOneLineWritingNothing) {
  const auto set = renderedSet("set");
  const std::filesystem::path out = dir_ / "out";
  const std::string good = slurp(set / "truth.json");
  const auto withTruth = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(set / "truth.json") << t;
  };
  withTruth("\"depth.png\"", "\"no_such_depth.png\"");
  CliRun r = vdock(evaluateImages(set, out), dir_);
  expectOneLineError(r, "no_such_depth.png");
  EXPECT_NE(r.err.find("r0.depth"), std::string::npos) << r.err;
  withTruth("\"quaternion_wxyz\"", "\"quaternion\"");
  r = vdock(evaluateImages(set, out), dir_);
  expectOneLineError(r, "truth.json");
  EXPECT_NE(r.err.find("r0.T_camera_connector.quaternion_wxyz"), std::string::npos) << r.err;
  withTruth("\"in_seed_range\":true", "\"in_seed_range\":\"yes\"");
  expectOneLineError(vdock(evaluateImages(set, out), dir_), "r0.in_seed_range");
  std::ofstream(set / "truth.json") << good;
  std::ofstream(set / "depth.png") << "not a png";
  expectOneLineError(vdock(evaluateImages(set, out), dir_), "depth.png");
  std::filesystem::remove(set / "camera.yaml");
  expectOneLineError(vdock(evaluateImages(set, out), dir_), "camera.yaml");
  EXPECT_FALSE(std::filesystem::exists(out));
  expectOneLineError(vdock("evaluate-connector --images " + set.string(), dir_), "--out");
}

TEST_F(CliArm, TrainDetectorPacksACyclesSetAndTrainsOnItAndRefusesAForeignConnector) {
  // --pack-cycles: the network's input images and the truth, nothing trained.
  const std::filesystem::path packed = dir_ / "packed";
  CliRun r =
      vdock("train-detector --out " + (dir_ / "unused.pt").string() + " --cycles " + kSource +
                "/tests/fixtures/cycles_rgbd_3views --pack-cycles " + packed.string(),
            dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "unused.pt"));
  const auto truth = nlohmann::json::parse(slurp(packed / "truth.json"));
  ASSERT_EQ(truth.size(), 3u);
  for (const auto& [id, e] : truth.items()) {
    const cv::Mat im =
        cv::imread((packed / e["net_input"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(im.empty()) << id;
    EXPECT_EQ(im.type(), CV_8UC1);
    EXPECT_EQ(im.size(), cv::Size(160, 120));
    EXPECT_TRUE(e.contains("T_camera_connector"));
  }
  // Training on the packed views plus randomised renders.
  const std::filesystem::path model = dir_ / "m.pt";
  r = vdock("train-detector --out " + model.string() +
                " --seed 2 --images 4 --epochs 1 --randomize 1 --jitter --cycles " +
                packed.string() + " --cycles-repeat 2",
            dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind('{'));
  const auto summary = nlohmann::json::parse(last);
  EXPECT_EQ(summary["cycles_views"], 3);
  EXPECT_EQ(summary["randomized"], 4);
  EXPECT_TRUE(std::filesystem::exists(model));
  // A set of another connector is refused in one line naming its connector.json.
  auto connector = nlohmann::json::parse(slurp(packed / "connector.json"));
  connector["outer_diameter"] = connector["outer_diameter"].get<double>() + 4.0;
  std::ofstream(packed / "connector.json") << connector.dump();
  r = vdock("train-detector --out " + (dir_ / "m2.pt").string() +
                " --images 2 --epochs 1 --cycles " + packed.string(),
            dir_);
  expectOneLineError(r, "connector.json");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m2.pt"));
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
  // Against the session's own synthetic truth (camera noise 0.05 deg / 0.3 mm a station):
  // measured 0.67 mm and 0.01 deg off.
  const auto est = nlohmann::json::parse(r.out).at("T_flange_camera");
  const auto truth = nlohmann::json::parse(slurp(kSource + "/data/handeye/synthetic_session.json"))
                         .at("synthetic_truth")
                         .at("T_flange_camera");
  Eigen::Vector3d pe, pt;
  Eigen::Vector4d qe, qt;
  for (int i = 0; i < 3; ++i) pe[i] = est["position_mm"][i], pt[i] = truth["position_mm"][i];
  for (int i = 0; i < 4; ++i)
    qe[i] = est["quaternion_wxyz"][i], qt[i] = truth["quaternion_wxyz"][i];
  EXPECT_LT((pe - pt).norm(), 2.0) << r.out;
  const double angle_deg = 2.0 * std::acos(std::min(1.0, std::abs(qe.dot(qt)))) * 180.0 / M_PI;
  EXPECT_LT(angle_deg, 0.3) << r.out;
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
