// `vdock calibrate-stereo` end to end on OpenCV's own stereo sample (Debian's opencv-doc),
// read back by `vdock check-calib`; bad input is one line, a non-zero exit, no output.

#include <filesystem>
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

const std::string kSample = "/usr/share/doc/opencv-doc/examples/data";
// left[0-9]*.jpg: the sample folder also holds left.jpg, another picture.
const std::string kSampleArgs = " --left '" + kSample + "/left[0-9]*.jpg' --right '" + kSample +
                                "/right[0-9]*.jpg' --chessboard 9x6 --square-mm 25";

TEST(CliCalibration, OpenCvSampleCalibratesAndCheckCalibReadsTheResult) {
  ASSERT_TRUE(std::filesystem::exists(kSample + "/left01.jpg"))
      << "install opencv-doc (scripts/setup.sh)";
  const auto dir = vdock::testing::scratchDir();
  const auto out = dir / "stereo.yaml";
  const CliRun r = vdock("calibrate-stereo" + kSampleArgs + " --out " + out.string() +
                             " --report " + (dir / "report").string(),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("calibrated from 12 of 13 pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rejected " + kSample + "/left02.jpg"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "stereo.partial.yaml"));
  const auto report = nlohmann::json::parse(slurp(dir / "report" / "report.json"));
  EXPECT_EQ(report["views_used"].get<int>(), 12);
  EXPECT_LT(report["rms_stereo_px"].get<double>(), 0.5);
  EXPECT_EQ(report["views"][1]["rejected"].get<std::string>().rfind("outlier", 0), 0u);
  for (const char* png : {"per_view_errors.png", "coverage.png"})
    EXPECT_GT(std::filesystem::file_size(dir / "report" / png), 5000u) << png;

  const CliRun c = vdock("check-calib " + out.string(), dir);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  EXPECT_NEAR(j["baseline_mm"].get<double>(), report["baseline_mm"].get<double>(), 1e-6);
  EXPECT_NEAR(j["fx_left"].get<double>(), report["left"]["fx"].get<double>(), 1e-6);
  EXPECT_EQ(j["image_size"], nlohmann::json({640, 480}));
}

TEST(CliCalibration, BadInputIsOneLineAndWritesNothing) {
  const auto dir = vdock::testing::scratchDir();
  const std::string out = " --out " + (dir / "stereo.yaml").string();
  const auto cases = {
      std::pair<std::string, std::string>{
          "calibrate-stereo --left '" + (dir / "none*.jpg").string() + "' --right '" + kSample +
              "/right[0-9]*.jpg' --chessboard 9x6 --square-mm 25" + out,
          "--left"},
      {"calibrate-stereo --left '" + kSample + "/left[0-9]*.jpg' --right '" + kSample +
           "/right0*.jpg' --chessboard 9x6 --square-mm 25" + out,
       "13 files match --left"},
      {"calibrate-stereo" + std::string(" --left '") + kSample + "/left[0-9]*.jpg' --right '" +
           kSample + "/right[0-9]*.jpg' --chessboard 9 --square-mm 25" + out,
       "--chessboard"},
      {"calibrate-stereo" + kSampleArgs.substr(0, kSampleArgs.find(" --square-mm")) +
           " --square-mm 0" + out,
       "--square-mm"},
      {"calibrate-stereo" + kSampleArgs + " --charuco 5x7" + out, "exactly one of"},
      {"calibrate-stereo" + kSampleArgs + " --out " + (dir / "nowhere" / "s.yaml").string(),
       "--out"},
      // Pairs of images that hold no board: fewer than three usable views.
      {"calibrate-stereo --left " + kSample + "/box.png --right " + kSample +
           "/box_in_scene.png --chessboard 9x6 --square-mm 25" + out,
       "0 usable view(s) of 1"},
  };
  for (const auto& [args, mentions] : cases) {
    SCOPED_TRACE(args);
    const CliRun r = vdock(args, dir);
    expectOneLineError(r, mentions);
    EXPECT_FALSE(std::filesystem::exists(dir / "stereo.yaml"));
    EXPECT_FALSE(std::filesystem::exists(dir / "stereo.partial.yaml"));
  }
}

}  // namespace
