// calibrateStereo on real images no one here made (OpenCV's own stereo sample, Debian's
// opencv-doc), checked against OpenCV's calib3d called directly; the view rejections;
// a ChArUco rig of known geometry.

#include "camera/stereo_calibration.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace vdock {
namespace {

// OpenCV's stereo sample: 9x6 inner corners; there is no pair 10. We take the squares as
// 25 mm (the sample states no size; any choice scales T and nothing else).
const char* kSampleDir = "/usr/share/doc/opencv-doc/examples/data";
constexpr double kSampleSquareMm = 25.0;

std::vector<CalibrationImagePair> samplePairs() {
  std::vector<CalibrationImagePair> pairs;
  for (int i = 1; i <= 14; ++i) {
    char l[256], r[256];
    std::snprintf(l, sizeof l, "%s/left%02d.jpg", kSampleDir, i);
    std::snprintf(r, sizeof r, "%s/right%02d.jpg", kSampleDir, i);
    if (!std::filesystem::exists(l)) continue;
    pairs.push_back(
        {cv::imread(l, cv::IMREAD_GRAYSCALE), cv::imread(r, cv::IMREAD_GRAYSCALE), l, r});
  }
  return pairs;
}

CalibrationBoard sampleBoard() {
  CalibrationBoard b;
  b.cols = 9;
  b.rows = 6;
  b.square_mm = kSampleSquareMm;
  return b;
}

// OpenCV alone: every pair whose board is found in both images, per-camera
// calibrateCamera, then stereoCalibrate with CALIB_FIX_INTRINSIC.
struct DirectResult {
  double rms_left, rms_right, rms_stereo;
  cv::Mat K1, K2, T;
  int pairs_used = 0;
};

DirectResult opencvDirect(const std::vector<CalibrationImagePair>& pairs,
                          const std::vector<int>& skip = {}) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> il, ir;
  std::vector<cv::Point3f> board;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) board.emplace_back(c * kSampleSquareMm, r * kSampleSquareMm, 0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (std::find(skip.begin(), skip.end(), static_cast<int>(i)) != skip.end()) continue;
    const CalibrationImagePair& p = pairs[i];
    std::vector<cv::Point2f> cl, cr;
    const int flags =
        cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
    if (!cv::findChessboardCorners(p.left, {9, 6}, cl, flags) ||
        !cv::findChessboardCorners(p.right, {9, 6}, cr, flags))
      continue;
    const cv::TermCriteria tc(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
    cv::cornerSubPix(p.left, cl, {11, 11}, {-1, -1}, tc);
    cv::cornerSubPix(p.right, cr, {11, 11}, {-1, -1}, tc);
    object.push_back(board);
    il.push_back(cl);
    ir.push_back(cr);
  }
  DirectResult d;
  d.pairs_used = static_cast<int>(object.size());
  cv::Mat D1, D2, R, E, F;
  std::vector<cv::Mat> rv, tv;
  const cv::Size size = pairs[0].left.size();
  d.rms_left = cv::calibrateCamera(object, il, size, d.K1, D1, rv, tv);
  d.rms_right = cv::calibrateCamera(object, ir, size, d.K2, D2, rv, tv);
  d.rms_stereo = cv::stereoCalibrate(object, il, ir, d.K1, D1, d.K2, D2, size, R, d.T, E, F,
                                     cv::CALIB_FIX_INTRINSIC);
  return d;
}

void expectSameAsDirect(const StereoCalibrationResult& r, const DirectResult& d) {
  std::printf(
      "vdock:  %d views, RMS left %.4f right %.4f stereo %.4f px, fx %.2f/%.2f fy %.2f/%.2f, "
      "baseline %.3f mm, coverage %.2f/%.2f\n",
      r.views_used, r.rms_left_px, r.rms_right_px, r.rms_stereo_px, r.rig.left.fx(),
      r.rig.right.fx(), r.rig.left.fy(), r.rig.right.fy(), r.rig.baselineMm(), r.coverage_left,
      r.coverage_right);
  std::printf(
      "OpenCV: %d views, RMS left %.4f right %.4f stereo %.4f px, fx %.2f/%.2f fy %.2f/%.2f, "
      "baseline %.3f mm\n",
      d.pairs_used, d.rms_left, d.rms_right, d.rms_stereo, d.K1.at<double>(0, 0),
      d.K2.at<double>(0, 0), d.K1.at<double>(1, 1), d.K2.at<double>(1, 1), cv::norm(d.T));
  ASSERT_EQ(r.views_used, d.pairs_used);
  EXPECT_NEAR(r.rms_left_px, d.rms_left, 1e-6);
  EXPECT_NEAR(r.rms_right_px, d.rms_right, 1e-6);
  EXPECT_NEAR(r.rms_stereo_px, d.rms_stereo, 1e-6);
  EXPECT_NEAR(r.rig.left.fx(), d.K1.at<double>(0, 0), 1e-6);
  EXPECT_NEAR(r.rig.left.fy(), d.K1.at<double>(1, 1), 1e-6);
  EXPECT_NEAR(r.rig.right.fx(), d.K2.at<double>(0, 0), 1e-6);
  EXPECT_NEAR(r.rig.right.fy(), d.K2.at<double>(1, 1), 1e-6);
  EXPECT_NEAR(r.rig.baselineMm(), cv::norm(d.T), 1e-6);
}

// With the outlier test off, vdock uses every pair OpenCV uses (all 13 are found in both
// images and none is blurred) and gives OpenCV's numbers.
TEST(StereoCalibration, OpenCvSampleMatchesOpenCvCalledDirectly) {
  const auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u) << "OpenCV's stereo sample is missing: install opencv-doc "
                                  "(scripts/setup.sh); looked in "
                               << kSampleDir;
  StereoCalibrationOptions opt;
  opt.joint_refinement = false;  // as OpenCV direct: per camera, then fixed intrinsics
  opt.outlier_factor = 1e9;
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), opt);
  for (const auto& v : r.views) EXPECT_TRUE(v.used) << v.left_name << ": " << v.rejected;
  expectSameAsDirect(r, opencvDirect(pairs));
  // Independent sanity: a horizontal rig.
  EXPECT_GT(std::abs(r.rig.T_right_left.translation().x()), 0.9 * r.rig.baselineMm());
}

// With the defaults, pair 02 is an outlier (its left per-view RMS is ~4x the median);
// the rest equals OpenCV on the same 12 pairs, and every kept view fits.
TEST(StereoCalibration, OpenCvSampleLosesPair02AsAnOutlierAndStillMatchesOpenCv) {
  const auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u);
  StereoCalibrationOptions opt;
  opt.joint_refinement = false;
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), opt);
  std::vector<int> rejected;
  for (size_t i = 0; i < r.views.size(); ++i)
    if (!r.views[i].used) {
      rejected.push_back(static_cast<int>(i));
      std::printf("rejected %s: %s\n", r.views[i].left_name.c_str(), r.views[i].rejected.c_str());
    }
  ASSERT_EQ(rejected, std::vector<int>{1});
  EXPECT_EQ(r.views[1].rejected.rfind("outlier", 0), 0u);
  expectSameAsDirect(r, opencvDirect(pairs, rejected));
  EXPECT_LT(r.rms_stereo_px, 0.5);
  EXPECT_GT(r.coverage_left, 0.5);
  EXPECT_GT(r.coverage_right, 0.5);
  EXPECT_TRUE(r.warnings.empty());
  for (const auto& v : r.views)
    if (v.used) {
      EXPECT_LT(std::max(v.rms_left_px, v.rms_right_px), 3 * r.rms_stereo_px);
    }
}

TEST(StereoCalibration, JointRefinementNeverRaisesTheStereoRms) {
  const auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u);
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), {});
  std::printf("joint: kept %d, stereo RMS %.4f px (fixed intrinsics %.4f), baseline %.3f mm\n",
              r.joint_refinement_kept, r.rms_stereo_px, r.rms_stereo_fixed_px, r.rig.baselineMm());
  EXPECT_LE(r.rms_stereo_px, r.rms_stereo_fixed_px);
  EXPECT_LT(r.rms_stereo_px, 1.0);
}

TEST(StereoCalibration, RejectsABlurredViewAndAMissingBoardWithTheirReasons) {
  auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u);
  // Pair 0: the board smeared (a 9-px box blur keeps it detectable but soft).
  cv::blur(pairs[0].left, pairs[0].left, {9, 9});
  // Pair 1: no board in the right image.
  pairs[1].right = cv::Mat(pairs[1].right.size(), CV_8U, cv::Scalar(128));
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), {});
  std::printf("blurred view: sharpness %.1f (left) vs %.1f (right); %s\n",
              r.views[0].sharpness_left, r.views[0].sharpness_right, r.views[0].rejected.c_str());
  EXPECT_FALSE(r.views[0].used);
  EXPECT_EQ(r.views[0].rejected.rfind("blur", 0), 0u) << r.views[0].rejected;
  EXPECT_FALSE(r.views[1].used);
  EXPECT_EQ(r.views[1].rejected, "board not found in the right image");
  EXPECT_GT(r.views[2].sharpness_left, 1000.0);
}

TEST(StereoCalibration, RejectsAViewInconsistentWithTheOthersAsAnOutlier) {
  auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u);
  // One left image stretched 25 % sideways: no pose of the same camera explains it.
  cv::Mat stretched;
  cv::resize(pairs[4].left, stretched, {}, 1.25, 1.0, cv::INTER_LINEAR);
  pairs[4].left = stretched(cv::Rect((stretched.cols - 640) / 2, 0, 640, 480)).clone();
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), {});
  for (const auto& v : r.views)
    if (!v.used) std::printf("rejected %s: %s\n", v.left_name.c_str(), v.rejected.c_str());
  EXPECT_FALSE(r.views[4].used);
  EXPECT_EQ(r.views[4].rejected.rfind("outlier", 0), 0u) << r.views[4].rejected;
  EXPECT_LT(r.rms_stereo_px, 1.0);
}

// The warnings' mechanism, with the thresholds moved past the sample's figures (RMS
// 0.30 px, coverage 71 % / 67 %): one warning for the RMS and one per camera.
TEST(StereoCalibration, WarnsWhenTheRmsOrTheCoverageIsPoor) {
  const auto pairs = samplePairs();
  ASSERT_EQ(pairs.size(), 13u);
  StereoCalibrationOptions opt;
  opt.warn_rms_px = 0.25;
  opt.warn_coverage = 0.7;
  const StereoCalibrationResult r = calibrateStereo(pairs, sampleBoard(), opt);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0].rfind("stereo reprojection RMS 0.29", 0), 0u) << r.warnings[0];
  EXPECT_EQ(r.warnings[1].rfind("the right camera's corners touch 66.7 %", 0), 0u) << r.warnings[1];
  opt.warn_coverage = 0.75;
  EXPECT_EQ(calibrateStereo(pairs, sampleBoard(), opt).warnings.size(), 3u);
}

TEST(StereoCalibration, TooFewViewsFailWithAReason) {
  auto pairs = samplePairs();
  pairs.resize(2);
  try {
    calibrateStereo(pairs, sampleBoard(), {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 usable view(s) of 2"), std::string::npos) << e.what();
  }
  CalibrationBoard bad = sampleBoard();
  bad.square_mm = 0;
  EXPECT_THROW(calibrateStereo(samplePairs(), bad, {}), InputError);
}

TEST(StereoCalibration, CoverageCountsTheGridCellsTouched) {
  EXPECT_DOUBLE_EQ(imageCoverage({{{10, 10}, {15, 12}}}, 100, 100, 10, 10), 0.01);
  EXPECT_DOUBLE_EQ(imageCoverage({{{10, 10}}, {{95, 95}, {-1, 5}}}, 100, 100, 2, 2), 0.5);
  int c = 0, r = 0;
  EXPECT_TRUE(parseBoardSize("9x6", &c, &r));
  EXPECT_EQ(c, 9);
  EXPECT_EQ(r, 6);
  for (const char* bad : {"9", "x6", "9x", "9x6x", "-9x6", "1x6", "9 x 6", "9x1000"})
    EXPECT_FALSE(parseBoardSize(bad, &c, &r)) << bad;
}

// A ChArUco board (5x7 squares, 30 mm, markers 22 mm, DICT_4X4_50) seen by a known rig:
// fx = fy = 600 px, 640x480, no distortion, the right camera 120 mm to the right. Each view
// is the board picture warped by the plane's homography K [r1 r2 t] into both cameras.
TEST(StereoCalibration, CharucoBoardOfAKnownRigGivesItsFocalLengthAndBaseline) {
  CalibrationBoard board;
  board.kind = CalibrationBoard::Kind::kCharuco;
  board.cols = 5;
  board.rows = 7;
  board.square_mm = 30;
  board.marker_mm = 22;
  board.aruco_dictionary = cv::aruco::DICT_4X4_50;
  ASSERT_EQ(board.validate(), "");
  const auto charuco =
      cv::aruco::CharucoBoard::create(5, 7, 30, 22, cv::aruco::getPredefinedDictionary(0));
  const double px_per_mm = 8;  // the board picture: 150 x 210 mm at 8 px/mm
  cv::Mat picture;
  charuco->draw({int(150 * px_per_mm), int(210 * px_per_mm)}, picture, 0, 1);
  const cv::Matx33d K(600, 0, 320, 0, 600, 240, 0, 0, 1);
  const cv::Matx33d S(1 / px_per_mm, 0, 0, 0, 1 / px_per_mm, 0, 0, 0, 1);  // picture px -> mm
  std::vector<CalibrationImagePair> pairs;
  const double baseline = 120;
  for (int i = 0; i < 9; ++i) {
    const cv::Vec3d rvec(0.35 * std::sin(i * 1.3), 0.4 * std::cos(i * 0.9), 0.2 * std::sin(i));
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    const cv::Vec3d t(-75 + 60 * std::sin(i * 2.1), -105 + 40 * std::cos(i * 1.7),
                      550 + 60 * std::sin(i * 0.7));
    CalibrationImagePair p;
    for (int cam = 0; cam < 2; ++cam) {
      const cv::Vec3d tc = t - cv::Vec3d(cam * baseline, 0, 0);
      const cv::Matx33d Rt(R(0, 0), R(0, 1), tc[0], R(1, 0), R(1, 1), tc[1], R(2, 0), R(2, 1),
                           tc[2]);
      const cv::Matx33d H = K * Rt * S;
      cv::Mat img;
      cv::warpPerspective(picture, img, cv::Mat(H), {640, 480}, cv::INTER_AREA, cv::BORDER_CONSTANT,
                          cv::Scalar(255));
      (cam == 0 ? p.left : p.right) = img;
    }
    // (Appending: GCC 12 gives a false -Wrestrict on "literal" + std::to_string().)
    std::string view = "charuco view ";
    view += std::to_string(i);
    p.left_name = view + " (left)";
    p.right_name = view + " (right)";
    pairs.push_back(p);
  }
  const StereoCalibrationResult r = calibrateStereo(pairs, board, {});
  for (const auto& v : r.views)
    if (!v.used) std::printf("rejected %s: %s\n", v.left_name.c_str(), v.rejected.c_str());
  std::printf("charuco: %d views, RMS %.3f px, fx %.2f fy %.2f, baseline %.2f mm\n", r.views_used,
              r.rms_stereo_px, r.rig.left.fx(), r.rig.left.fy(), r.rig.baselineMm());
  EXPECT_GE(r.views_used, 7);
  EXPECT_LT(r.rms_stereo_px, 0.5);
  EXPECT_NEAR(r.rig.left.fx(), 600, 6);
  EXPECT_NEAR(r.rig.right.fy(), 600, 6);
  EXPECT_NEAR(r.rig.baselineMm(), baseline, 1.5);
  EXPECT_NEAR(r.rig.T_right_left.translation().x(), -baseline, 1.5);
}

}  // namespace
}  // namespace vdock
