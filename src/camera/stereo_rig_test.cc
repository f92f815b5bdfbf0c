#include "camera/stereo_rig.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing.h"

namespace vdock {
namespace {

StereoRig exampleRig() {
  Eigen::Matrix3d K;
  K << 600, 0, 320, 0, 600, 240, 0, 0, 1;
  Distortion D;
  D.coeffs = {-0.1, 0.02, 0.001, -0.0005, 0.0, 0, 0, 0};
  StereoRig rig;
  rig.left = PinholeCamera(640, 480, K, D);
  rig.right = PinholeCamera(640, 480, K, D);
  rig.T_right_left.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.T_right_left.translation() = Eigen::Vector3d(-120, 0.5, 1.0);
  return rig;
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(StereoRig, WriteThenReadRoundTripsYamlAndJson) {
  const auto dir = testing::scratchDir();
  const StereoRig rig = exampleRig();
  for (const char* name : {"stereo.yaml", "stereo.json"}) {
    writeStereoRig(dir / name, rig);
    const StereoRig back = readStereoRig(dir / name);
    EXPECT_TRUE(back.left.K().isApprox(rig.left.K()));
    EXPECT_NEAR(back.right.distortion().coeffs[3], -0.0005, 1e-15);
    EXPECT_TRUE(back.T_right_left.isApprox(rig.T_right_left, 1e-12));
    EXPECT_EQ(back.left.width(), 640);
  }
}

TEST(StereoRig, ReadsHandWrittenOpenCvYaml) {
  const auto dir = testing::scratchDir();
  writeText(dir / "s.yaml", R"(%YAML:1.0
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -100., 0., 0. ]
)");
  const StereoRig rig = readStereoRig(dir / "s.yaml");
  EXPECT_DOUBLE_EQ(rig.baselineMm(), 100.0);
  EXPECT_DOUBLE_EQ(rig.right.fx(), 600.0);
}

// Each bad file must fail with a message naming the file and the field.
struct BadCalib {
  std::string what;
  std::string replace_from;
  std::string replace_to;
  std::string field;
};

class BadCalibration : public ::testing::TestWithParam<BadCalib> {};

TEST_P(BadCalibration, FailsNamingTheField) {
  const auto dir = testing::scratchDir();
  writeStereoRig(dir / "good.yaml", exampleRig());
  std::ifstream in(dir / "good.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto& p = GetParam();
  const auto pos = text.find(p.replace_from);
  ASSERT_NE(pos, std::string::npos) << p.replace_from;
  text.replace(pos, p.replace_from.size(), p.replace_to);
  writeText(dir / "bad.yaml", text);
  try {
    readStereoRig(dir / "bad.yaml");
    FAIL() << "accepted a calibration with " << p.what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), p.field) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadCalibration,
    ::testing::Values(BadCalib{"no width", "image_width: 640", "width: 640", "image_width"},
                      BadCalib{"negative height", "image_height: 480", "image_height: -4",
                               "image_height"},
                      BadCalib{"nan focal", "data: [ 600.", "data: [ .nan", "K1"},
                      BadCalib{"zero T", "data: [ -120., 5.0000000000000000e-01, 1. ]",
                               "data: [ 0., 0., 0. ]", "T"}),
    [](const auto& info) {
      std::string n = info.param.what;
      for (auto& c : n)
        if (!isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(StereoRig, MissingOrGarbageFileFailsCleanly) {
  const auto dir = testing::scratchDir();
  EXPECT_THROW(readStereoRig(dir / "nope.yaml"), InputError);
  writeText(dir / "garbage.yaml", "{{{{ not yaml ::::");
  EXPECT_THROW(readStereoRig(dir / "garbage.yaml"), InputError);
}

TEST(StereoRig, SingularRotationIsRejected) {
  const auto dir = testing::scratchDir();
  StereoRig rig = exampleRig();
  rig.T_right_left.linear() = Eigen::Matrix3d::Zero();
  writeStereoRig(dir / "r.yaml", rig);
  try {
    readStereoRig(dir / "r.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "R");
  }
}

TEST(Camera, SingleCameraFileRoundTrips) {
  const auto dir = testing::scratchDir();
  const PinholeCamera cam = exampleRig().left;
  writeCamera(dir / "camera.yaml", cam);
  const PinholeCamera back = readCamera(dir / "camera.yaml");
  EXPECT_TRUE(back.K().isApprox(cam.K()));
  EXPECT_EQ(back.height(), 480);
}

}  // namespace
}  // namespace vdock
