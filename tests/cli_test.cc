// The vdock tool end to end: a good run prints the pose; every kind of bad input ends
// with one line on stderr naming the culprit and a non-zero exit, never a crash.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/testing.h"
#include "support/cli_run.h"

namespace {

using vdock::testing::CliRun;
using vdock::testing::expectOneLineError;
using vdock::testing::slurp;
using vdock::testing::vdock;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = vdock::testing::scratchDir();
    ASSERT_EQ(std::system((std::string(VDOCK_MAKE_EXAMPLE) + " " + dir_.string()).c_str()), 0);
  }
  std::string pair(const std::string& calib = "stereo.yaml",
                   const std::string& marker = "marker.json", const std::string& left = "L.png") {
    return "estimate --calib " + (dir_ / calib).string() + " --marker " + (dir_ / marker).string() +
           " --left " + (dir_ / left).string() + " --right " + (dir_ / "R.png").string();
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(Cli, EstimateFindsTheExampleMarker) {
  const CliRun r = vdock(pair(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto truth = nlohmann::json::parse(slurp(dir_ / "truth.json"));
  EXPECT_TRUE(j["detected"].get<bool>());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(j["position_mm"][i].get<double>(),
                truth["T_left_marker"]["position_mm"][i].get<double>(), 3.0);
  for (const char* key : {"fitness", "fitness_hue", "fitness_brightness", "quaternion_wxyz",
                          "generations", "time_ms"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST_F(Cli, EstimateReportsAnUncertaintyWhenDetectedAndAReasonWhenNot) {
  const CliRun r = vdock(pair() + " --verify on", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["detected"].get<bool>());
  EXPECT_GT(j["position_sigma_mm"].get<double>(), 0.0);
  EXPECT_LT(j["position_sigma_mm"].get<double>(), 10.0);
  EXPECT_GT(j["rotation_sigma_deg"].get<double>(), 0.0);
  EXPECT_FALSE(j.contains("reason"));
  // The same left image twice: no pose explains both views (no disparity fits).
  const CliRun same =
      vdock("estimate --calib " + (dir_ / "stereo.yaml").string() + " --marker " +
                (dir_ / "marker.json").string() + " --left " + (dir_ / "L.png").string() +
                " --right " + (dir_ / "L.png").string() + " --verify on",
            dir_);
  ASSERT_EQ(same.exit_code, 0) << same.err;
  const auto k = nlohmann::json::parse(same.out);
  EXPECT_FALSE(k["detected"].get<bool>());
  EXPECT_FALSE(k["reason"].get<std::string>().empty());
}

TEST_F(Cli, BlobsMethodAlsoFindsIt) {
  const CliRun r = vdock(pair() + " --method blobs", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["detected"].get<bool>());
}

TEST_F(Cli, MissingImageIsNamed) {
  expectOneLineError(vdock(pair("stereo.yaml", "marker.json", "nope.png"), dir_), "nope.png");
}

TEST_F(Cli, CorruptImageIsNamed) {
  write("bad.png", "garbage");
  expectOneLineError(vdock(pair("stereo.yaml", "marker.json", "bad.png"), dir_), "bad.png");
}

TEST_F(Cli, ImageSizeDifferentFromCalibrationIsRefused) {
  std::string calib = slurp(dir_ / "stereo.yaml");
  calib.replace(calib.find("image_width: 640"), 16, "image_width: 660");
  write("small.yaml", calib);
  expectOneLineError(vdock(pair("small.yaml"), dir_), "L.png");
}

TEST_F(Cli, NonFiniteCalibrationIsRefused) {
  std::string calib = slurp(dir_ / "stereo.yaml");
  calib.replace(calib.find("data: [ 700."), 12, "data: [ .nan");
  write("nan.yaml", calib);
  expectOneLineError(vdock(pair("nan.yaml"), dir_), "K1");
}

TEST_F(Cli, MarkerWithTwoSpheresIsRefused) {
  write("two.json", R"({"spheres": [{"color": "red", "center": [0,0,0], "radius": 20},
                                     {"color": "blue", "center": [100,0,0], "radius": 20}]})");
  expectOneLineError(vdock(pair("stereo.yaml", "two.json"), dir_), "three spheres");
}

TEST_F(Cli, UnknownColourIsRefused) {
  write("odd.json", R"({"spheres": [{"color": "red", "center": [0,0,0], "radius": 20},
                                     {"color": "blue", "center": [100,0,0], "radius": 20},
                                     {"color": "chartreuse", "center": [0,100,0], "radius": 20}]})");
  expectOneLineError(vdock(pair("stereo.yaml", "odd.json"), dir_), "chartreuse");
}

TEST_F(Cli, EmptySearchBoxIsRefused) {
  expectOneLineError(vdock(pair() + " --search-box 0 0 -100 100 300 900", dir_), "search box");
}

TEST_F(Cli, EstimatorConfigWithBadRimConfirmationIsNamed) {
  write("one_sphere.json", R"({"rim_confirm_min_spheres": 1})");
  expectOneLineError(vdock(pair() + " --config " + (dir_ / "one_sphere.json").string(), dir_),
                     "rim_confirm_min_spheres");
  write("negative_rms.json", R"({"rim_confirm_rms_px": -1})");
  expectOneLineError(vdock(pair() + " --config " + (dir_ / "negative_rms.json").string(), dir_),
                     "rim_confirm_rms_px");
  // A field only the estimator's options check (RmgaOptions::validate) is named too.
  write("mutation.json", R"({"mutation_per_bit": 2})");
  expectOneLineError(vdock(pair() + " --config " + (dir_ / "mutation.json").string(), dir_),
                     "rmga.search.ga.mutation_per_bit");
  write("off.json", R"({"rim_confirm_rms_px": 0, "rim_confirm_min_fitness": 0.2})");
  const CliRun r = vdock(pair() + " --config " + (dir_ / "off.json").string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["detected"].get<bool>());
}

TEST_F(Cli, SequenceWithAGapPrintsAMissingLine) {
  std::filesystem::create_directories(dir_ / "seq");
  for (int i : {0, 1, 3}) {
    char l[32], r[32];
    std::snprintf(l, sizeof l, "L_%04d.png", i);
    std::snprintf(r, sizeof r, "R_%04d.png", i);
    std::filesystem::copy_file(dir_ / "L.png", dir_ / "seq" / l);
    std::filesystem::copy_file(dir_ / "R.png", dir_ / "seq" / r);
  }
  const CliRun r =
      vdock("estimate --calib " + (dir_ / "stereo.yaml").string() + " --marker " +
                (dir_ / "marker.json").string() + " --left " + (dir_ / "seq/L_%04d.png").string() +
                " --right " + (dir_ / "seq/R_%04d.png").string(),
            dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<bool> missing, detected;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    missing.push_back(j["missing"].get<bool>());
    detected.push_back(j["detected"].get<bool>());
  }
  EXPECT_EQ(missing, (std::vector<bool>{false, false, true, false}));
  EXPECT_EQ(detected, (std::vector<bool>{true, true, false, true}));
}

}  // namespace

namespace {

TEST_F(Cli, DockRefusesABadScenarioNamingTheField) {
  write("bad.json", R"({"vehicle": {"start": {"position_mm": [0, 0, 1000]}},
                        "marker": {"position_mm": [1200, 0, 1000], "led_current_ma": {"red": 20}}})");
  const CliRun r = vdock(
      "dock --scenario " + (dir_ / "bad.json").string() + " --out " + (dir_ / "dock_bad").string(),
      dir_);
  expectOneLineError(r, "marker.led_current_ma.red");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(Cli, DockWritesLogSummaryAndPlotsAndEndsAtItsTimeout) {
  // Clear water, a 1 s timeout: far too short to dock, so the run must end undocked.
  write("short.json", R"({"timing": {"timeout_s": 1},
                          "vehicle": {"start": {"position_mm": [0, -60, 1000], "yaw_deg": 5}},
                          "marker": {"position_mm": [1150, 15, 980]},
                          "water": {"turbidity_ftu": 0, "illuminance_lux": 1280},
                          "estimator": {"generations_per_frame": 4}})");
  const std::filesystem::path out = dir_ / "dock_short";
  const CliRun r = vdock(
      "dock --scenario " + (dir_ / "short.json").string() + " --out " + out.string() + " --video",
      dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("NOT docked"), std::string::npos) << r.out;
  const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_FALSE(summary["docked"].get<bool>());
  EXPECT_EQ(summary["final_state"], "Aborted");
  EXPECT_NEAR(summary["simulated_s"].get<double>(), 1.0, 0.05);
  EXPECT_GT(summary["detected_fraction"].get<double>(), 0.9);  // clear water: seen throughout
  for (const char* f : {"log.csv", "docking_time_series.png", "docking_trajectory_3d.png"})
    EXPECT_GT(std::filesystem::file_size(out / f), 1000u) << f;
  EXPECT_TRUE(std::filesystem::exists(out / "video.mp4") ||
              std::filesystem::exists(out / "video.avi"));
}

TEST_F(Cli, ExperimentFitnessTurbidityQuickWritesTheSeedBesideOurs) {
  const std::filesystem::path out = dir_ / "ft";
  const CliRun r = vdock("experiment fitness-turbidity --quick --out " + out.string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_DOUBLE_EQ(s["seed000"]["day_F_at_0_ftu"].get<double>(), 1.3);
  EXPECT_EQ(s["rows"].size(), 8u);  // 4 turbidities, day and night
  // Clear water at 600 mm: both scores high, mud at 50.2 FTU: the seed-faithful one low.
  EXPECT_GT(s["ours_seed_faithful"]["day_F_at_0_ftu"].get<double>(), 0.5);
  EXPECT_LT(s["ours_seed_faithful"]["day_F_at_50.2_ftu"].get<double>(), 0.3);
  for (const char* f : {"results.csv", "fitness_turbidity.png", "fitness_turbidity_ratio.png"})
    EXPECT_GT(std::filesystem::file_size(out / f), 500u) << f;
}

TEST_F(Cli, ExperimentDockingSpeedQuickTimesAHoldRun) {
  const std::filesystem::path out = dir_ / "speed";
  const CliRun r = vdock("experiment docking-speed --quick --scenario " VDOCK_SOURCE_DIR
                         "/data/scenarios/pool_clear_1280lx.json --out " +
                             out.string(),
                         dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  ASSERT_EQ(s["groups"].size(), 1u);
  const nlohmann::json& g = s["groups"][0];
  EXPECT_EQ(g["kind"], "hold");
  EXPECT_EQ(g["docked"].get<int>(), 0);  // the approach is out of reach in a hold run
  EXPECT_NEAR(g["simulated_s_median"].get<double>(), 2.0, 0.05);
  EXPECT_GT(g["realtime_ratio_cpu_median"].get<double>(), 0.0);
  EXPECT_GT(g["render_ms_per_frame_median"].get<double>(), 0.0);
  EXPECT_NE(slurp(out / "runs.csv").find("pool_clear_1280lx,hold,0,"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(out / "docking_speed.png"), 1000u);
}

TEST_F(Cli, ExperimentDockingSpeedRefusesAMissingScenario) {
  const CliRun r = vdock("experiment docking-speed --scenario " + (dir_ / "nope.json").string() +
                             " --out " + (dir_ / "sp").string(),
                         dir_);
  expectOneLineError(r, "nope.json");
}

TEST_F(Cli, LedOptimizeNeedsBothWaterAndLight) {
  const CliRun r = vdock("experiment led-optimize --ftu 40 --out " + (dir_ / "lo").string(), dir_);
  expectOneLineError(r, "--lux");
}

// vdock fitness-map on the example pair: the map around the estimator's pose peaks at the
// true position, and every file is there.
TEST_F(Cli, FitnessMapPeaksAtTheTruthAndWritesMapAndFigures) {
  const std::filesystem::path out = dir_ / "fm";
  const std::string args = "fitness-map --calib " + (dir_ / "stereo.yaml").string() + " --marker " +
                           (dir_ / "marker.json").string() + " --left " +
                           (dir_ / "L.png").string() + " --right " + (dir_ / "R.png").string() +
                           " --truth " + (dir_ / "truth.json").string() + " --out " + out.string();
  const CliRun r = vdock(args, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto truth = nlohmann::json::parse(slurp(dir_ / "truth.json"));
  const auto& t = truth["T_left_marker"]["position_mm"];
  // F's top is a few mm wide (whole-pixel samples): on this pair the peak is 1.0 and 2.9
  // mm off the truth (docs/fitness_map.md); 4 mm, a tenth of the map's half range.
  EXPECT_NEAR(j["peak"]["at"]["x_mm"].get<double>(), t[0].get<double>(), 4.0) << r.out;
  EXPECT_NEAR(j["peak"]["at"]["y_mm"].get<double>(), t[1].get<double>(), 4.0) << r.out;
  EXPECT_GT(j["peak"]["fitness"].get<double>(), 0.8);
  EXPECT_EQ(j["grid"]["count"], nlohmann::json({101, 101}));
  EXPECT_EQ(j["centre"]["from"], "estimate");
  EXPECT_TRUE(j["estimate"]["detected"].get<bool>());
  EXPECT_NEAR(j["truth"]["at"]["x_mm"].get<double>(), t[0].get<double>(), 1e-9);
  const std::string csv = slurp(out / "map.csv");
  EXPECT_EQ(csv.rfind("x_mm,y_mm,fitness,fitness_hue,fitness_brightness\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 101 * 101 + 1);
  for (const char* f : {"fitness_map_surface.png", "fitness_map_heat.png"})
    EXPECT_GT(std::filesystem::file_size(out / f), 10000u) << f;
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "fitness_map.json"))["peak"], j["peak"]);
  // Nothing left beside it.
  for (const auto& e : std::filesystem::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".fm.partial"), std::string::npos);
}

TEST_F(Cli, FitnessMapOverAngleAxesAroundAGivenPose) {
  const std::filesystem::path out = dir_ / "fm_angles";
  const CliRun r = vdock("fitness-map --calib " + (dir_ / "stereo.yaml").string() + " --marker " +
                             (dir_ / "marker.json").string() + " --left " +
                             (dir_ / "L.png").string() + " --right " + (dir_ / "R.png").string() +
                             " --around 35,-20,620,7,-4,3 --axes yaw,red-green --range 20 60 "
                             "--step 1 3 --out " +
                             out.string(),
                         dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["centre"]["from"], "--around");
  EXPECT_EQ(j["grid"]["count"], nlohmann::json({41, 41}));
  EXPECT_TRUE(j["peak"]["at"].contains("turn_red_green_deg")) << r.out;
  EXPECT_EQ(slurp(out / "map.csv").rfind("yaw_deg,turn_red_green_deg,", 0), 0u);
}

// Each bad input: one line naming the option, file or field, and no output folder.
TEST_F(Cli, FitnessMapRefusesBadInputsWritingNothing) {
  write("no_pose.json", R"({"frames": [{"index": 0}]})");
  write("a_file", "not a folder");
  const std::string base = "fitness-map --calib " + (dir_ / "stereo.yaml").string() + " --marker " +
                           (dir_ / "marker.json").string() + " --right " +
                           (dir_ / "R.png").string();
  const std::string left = " --left " + (dir_ / "L.png").string();
  const std::string out = " --out " + (dir_ / "fm_bad").string();
  const std::pair<std::string, std::string> cases[] = {
      {base + " --left " + (dir_ / "nope.png").string() + out, "nope.png"},
      {base + left + " --axes x,q" + out, "--axes"},
      {base + left + " --axes x,x" + out, "--axes"},
      {base + left + " --axes red-purple,x" + out, "--axes"},
      {base + left + " --range 50 -5" + out, "--range"},
      {base + left + " --step 1 0" + out, "--step"},
      {base + left + " --step 0.001 1" + out, "--step"},
      {base + left + " --around 1,2,3" + out, "--around"},
      {base + left + " --around 0,0,-600,0,0,0" + out, "--around"},
      {base + left + " --truth " + (dir_ / "no_pose.json").string() + out,
       "frames[0].T_left_marker"},
      {base + left + " --truth " + (dir_ / "missing.json").string() + out, "missing.json"},
      {base + left + " --out " + (dir_ / "a_file").string(), "a_file"},
  };
  for (const auto& [args, mentions] : cases) {
    SCOPED_TRACE(args);
    expectOneLineError(vdock(args, dir_), mentions);
    EXPECT_FALSE(std::filesystem::exists(dir_ / "fm_bad"));
  }
}

TEST_F(Cli, CheckCalibAndCheckMarkerPrintWhatTheFilesSay) {
  const std::string set = VDOCK_SOURCE_DIR "/data/validation/cycles_stereo/";
  const CliRun c = vdock("check-calib " + set + "a/stereo.yaml", dir_);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto calib = nlohmann::json::parse(c.out);
  EXPECT_DOUBLE_EQ(calib["fx_left"].get<double>(), 690.0);  // K1 of the file
  EXPECT_EQ(calib["image_size"], nlohmann::json::array({640, 480}));
  EXPECT_NEAR(calib["baseline_mm"].get<double>(), 120.0, 0.01);  // |T| of the file
  const CliRun m = vdock("check-marker " + set + "b/marker.json", dir_);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto marker = nlohmann::json::parse(m.out);
  ASSERT_EQ(marker["spheres"].size(), 3u);
  EXPECT_EQ(marker["spheres"][0]["color"], "green");  // the file's colour order
  EXPECT_EQ(marker["spheres"][0]["center_mm"], nlohmann::json::array({-40.0, 10.0, -15.0}));
  EXPECT_DOUBLE_EQ(marker["spheres"][0]["radius_mm"].get<double>(), 15.0);
  expectOneLineError(vdock("check-marker " + (dir_ / "none.json").string(), dir_), "none.json");
}

TEST_F(Cli, ExperimentAccuracyScoresAnImageSetFrameByFrame) {
  const std::string set = VDOCK_SOURCE_DIR "/data/validation/cycles_stereo/a";
  const auto truth = nlohmann::json::parse(slurp(set + "/truth.json"));
  const size_t frames = truth["frames"].size();
  const std::filesystem::path out = dir_ / "acc";
  const CliRun r = vdock("experiment accuracy --images " + set +
                             " --generations 100 --methods rmga blobs --out " + out.string(),
                         dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* m : {"rmga", "blobs"}) {
    EXPECT_EQ(s["totals"][m]["frames"].get<size_t>(), frames) << m;
    const double d = s["totals"][m]["detection_rate"], f = s["totals"][m]["false_detection_rate"];
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d + f, 1.0) << m;
  }
  const std::string csv = slurp(out / "results.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), 2 * frames + 1);
}

TEST_F(Cli, RenderWritesASeededSetThatEstimateReadsBack) {
  const std::string scene = VDOCK_SOURCE_DIR "/data/scenes/clear_day.yaml";
  const std::filesystem::path a = dir_ / "render_a", b = dir_ / "render_b";
  ASSERT_EQ(vdock("render --scene " + scene + " --out " + a.string(), dir_).exit_code, 0);
  ASSERT_EQ(vdock("render --scene " + scene + " --out " + b.string(), dir_).exit_code, 0);
  EXPECT_EQ(slurp(a / "L_0001.png"), slurp(b / "L_0001.png"));  // the same seed, the same image
  const auto truth = nlohmann::json::parse(slurp(a / "truth.json"));
  ASSERT_EQ(truth["frames"].size(), 2u);
  const auto& t = truth["frames"][1]["T_left_marker"]["position_mm"];
  const CliRun r =
      vdock("estimate --calib " + (a / "stereo.yaml").string() + " --marker " +
                (a / "marker.json").string() + " --left " + (a / "L_0001.png").string() +
                " --right " + (a / "R_0001.png").string(),
            dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = nlohmann::json::parse(r.out);
  ASSERT_TRUE(e["detected"].get<bool>()) << r.out;
  double d2 = 0;
  for (int i = 0; i < 3; ++i)
    d2 += std::pow(e["position_mm"][i].get<double>() - t[i].get<double>(), 2);
  EXPECT_LT(std::sqrt(d2), 5.0) << r.out;  // measured 0.3 mm
  expectOneLineError(
      vdock("render --scene " + (dir_ / "none.yaml").string() + " --out " + (dir_ / "r").string(),
            dir_),
      "none.yaml");
}

TEST_F(Cli, RenderLikeATwinsEveryFrameOfAnImageSet) {
  // vdock's renderer's twin of the Cycles subset a: the same frames, poses, rig and
  // marker, in the same format, which the accuracy experiment then reads.
  const std::string set = VDOCK_SOURCE_DIR "/data/validation/cycles_stereo/a";
  const std::filesystem::path out = dir_ / "twin";
  const CliRun r = vdock("render --like " + set + " --out " + out.string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto like = nlohmann::json::parse(slurp(set + "/truth.json"));
  const auto twin = nlohmann::json::parse(slurp(out / "truth.json"));
  ASSERT_EQ(twin["frames"].size(), like["frames"].size());
  for (size_t i = 0; i < like["frames"].size(); ++i) {
    const auto &a = like["frames"][i], &b = twin["frames"][i];
    EXPECT_EQ(a["id"], b["id"]);
    EXPECT_EQ(a["ftu"].get<double>(), b["ftu"].get<double>());
    EXPECT_EQ(a["leds"], b["leds"]);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a["T_left_marker"]["position_mm"][k].get<double>(),
                  b["T_left_marker"]["position_mm"][k].get<double>(), 1e-6);
    EXPECT_TRUE(std::filesystem::is_regular_file(out / b["left"].get<std::string>()));
  }
  EXPECT_EQ(slurp(out / "marker.json").empty(), false);
  // The twin is scored like any set.
  const CliRun acc = vdock("experiment accuracy --images " + out.string() +
                               " --generations 300 --methods rmga --out " + (dir_ / "acc").string(),
                           dir_);
  ASSERT_EQ(acc.exit_code, 0) << acc.err;
  const auto s = nlohmann::json::parse(slurp(dir_ / "acc" / "summary.json"));
  EXPECT_EQ(s["totals"]["rmga"]["frames"].get<size_t>(), like["frames"].size());
  EXPECT_GT(s["totals"]["rmga"]["detection_rate"].get<double>(), 0.5);
  // An existing output folder is never overwritten.
  expectOneLineError(vdock("render --like " + set + " --out " + out.string(), dir_), "twin");
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial"));
}

TEST_F(Cli, VerifyTruthLocatesTheSpheresOnTheirRimsBetterThanByContrast) {
  // At the true poses of the Cycles subset a: rim centres lie a median 0.026 radii from
  // where the truth puts them and verify 10 of its 26 frames; contrast centres 0.33 radii
  // and 1 frame (measured on 26 frames).
  const std::string set = VDOCK_SOURCE_DIR "/data/validation/cycles_stereo/a";
  const size_t frames = nlohmann::json::parse(slurp(set + "/truth.json"))["frames"].size();
  nlohmann::json on, off;
  for (const char* rim : {"on", "off"}) {
    const std::filesystem::path out = dir_ / (std::string("vt_") + rim);
    const CliRun r = vdock("experiment verify-truth --images " + set + " --out " + out.string() +
                               " --rim-centres " + rim,
                           dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    (std::string(rim) == "on" ? on : off) = nlohmann::json::parse(slurp(out / "summary.json"));
    const std::string csv = slurp(out / "views.csv");
    EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + 6 * frames);
  }
  EXPECT_EQ(on["frames"].get<size_t>(), frames);
  EXPECT_LT(on["offset_radii_median"].get<double>(), 0.1);
  EXPECT_GT(off["offset_radii_median"].get<double>(), 0.2);
  EXPECT_GT(on["verified_at_truth"].get<int>(), off["verified_at_truth"].get<int>());
  expectOneLineError(vdock("experiment verify-truth --images " + (dir_ / "none").string() +
                               " --out " + (dir_ / "vt").string(),
                           dir_),
                     "none");
}

TEST_F(Cli, CalibrateWaterRefitsTheCompiledTurbidityConstant) {
  // One noise draw and the compiled veil factor: the fit must land on the compiled
  // scattering constant (0.16 /m per FTU; measured 0.1606) and write its figure.
  const std::filesystem::path out = dir_ / "cw";
  const CliRun r =
      vdock("calibrate-water --frames 1 --veil-factors 0.45 --out " + out.string(), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto c = nlohmann::json::parse(slurp(out / "calibration.json"));
  EXPECT_NEAR(c["k_ftu_scattering_per_m"].get<double>(), c["compiled_k_ftu"].get<double>(), 0.01);
  EXPECT_TRUE(std::filesystem::exists(out / "water_calibration.png"));
  EXPECT_GT(std::filesystem::file_size(out / "curve.csv"), 100u);
}

}  // namespace
