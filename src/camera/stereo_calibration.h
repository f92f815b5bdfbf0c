#pragma once
// Stereo calibration from views of a planar board (chessboard or ChArUco) after
// [Zhang2000], as OpenCV's calib3d implements it; ChArUco through OpenCV aruco
// [GarridoJurado2014]. Input: image pairs (8-bit grey or BGR, each side one size) of one
// board given in mm. Output: a StereoRig in vdock's convention (x_right = R x_left + T, T in
// mm, the left camera frame is the rig frame), reprojection errors in px, a verdict per view
// and warnings. Steps: detect, reject missing or blurred views, calibrate each camera and
// drop outlier views, stereo extrinsics (then optional joint refinement), coverage. Failure:
// validate() names the bad option; InputError naming the view for inconsistent sizes, and
// when fewer than min_views views survive. The steps in full: docs/hardware.md,
// "camera/stereo_calibration.h".

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "camera/stereo_rig.h"

namespace vdock {

struct CalibrationBoard {
  enum class Kind { kChessboard, kCharuco };
  Kind kind = Kind::kChessboard;
  // Chessboard: inner corners per row (cols) and per column (rows), e.g. 9x6.
  // ChArUco: squares per row (cols) and per column (rows); inner corners (cols-1)x(rows-1).
  int cols = 9;
  int rows = 6;
  double square_mm = 25.0;   // side of one square (mm), > 0
  double marker_mm = 0.0;    // ChArUco: side of one ArUco marker (mm), 0 < marker < square
  int aruco_dictionary = 0;  // ChArUco: cv::aruco::PREDEFINED_DICTIONARY_NAME (0 = DICT_4X4_50)

  // "" when valid, else "field: what is wrong".
  std::string validate() const;
  // Board corners in the board frame (z = 0), mm; index = chessboard corner order or
  // ChArUco corner id.
  std::vector<cv::Point3f> cornersMm() const;
};

struct StereoCalibrationOptions {
  // Blur: minimum variance of the Laplacian (grey levels^2, 3x3 kernel on 8-bit grey)
  // inside the board's corner hull, either image; a view below it is rejected. 0 turns the
  // test off. A sharp printed board gives thousands (OpenCV's 640x480 sample: 3100-13200).
  double min_sharpness = 100.0;
  // Blur relative to the set: a view below this fraction of the median sharpness of the
  // views whose board was found is rejected (a 9x9 box blur of a sample view keeps the
  // board detectable at 315, ~4 % of the median). In [0, 1); 0 turns it off.
  double min_relative_sharpness = 0.15;
  // Outliers: a view whose per-view RMS (px) in either camera is above both
  // outlier_factor x that camera's median and outlier_floor_px is rejected. factor > 1.
  double outlier_factor = 3.0;
  double outlier_floor_px = 0.5;
  // Fewest views left after the rejections (>= 3: Zhang's method needs three of a plane
  // for the full intrinsics).
  int min_views = 3;
  // Refine intrinsics and extrinsics jointly after the fixed-intrinsics stereo step.
  bool joint_refinement = true;
  // Coverage grid (cells across x down) and the warnings' thresholds.
  int coverage_cols = 8;
  int coverage_rows = 6;
  double warn_rms_px = 1.0;    // stereo RMS above this warns
  double warn_coverage = 0.5;  // fraction of cells touched below this warns, (0, 1]
  // ChArUco: fewest interpolated corners for a board to count as found (>= 6).
  int min_charuco_corners = 8;

  // "" when valid, else "field: what is wrong".
  std::string validate() const;
};

struct CalibrationImagePair {
  cv::Mat left, right;  // 8-bit grey or BGR
  std::string left_name, right_name;
};

struct CalibrationViewResult {
  std::string left_name, right_name;
  bool used = false;
  std::string rejected;  // why it was left out ("" when used)
  int corners_left = 0, corners_right = 0, corners_common = 0;
  double sharpness_left = 0, sharpness_right = 0;  // variance of Laplacian; 0 when not found
  // Per-view RMS reprojection error (px) of the final calibration; NaN when not computed.
  double rms_left_px = 0, rms_right_px = 0;
  // Detected corners (px), kept for the coverage picture.
  std::vector<cv::Point2f> uv_left, uv_right;
};

struct StereoCalibrationResult {
  StereoRig rig;
  double rms_left_px = 0;          // cv::calibrateCamera RMS, left
  double rms_right_px = 0;         // right
  double rms_stereo_fixed_px = 0;  // cv::stereoCalibrate RMS, intrinsics fixed
  double rms_stereo_px = 0;        // RMS of the rig kept (joint when it was better)
  bool joint_refinement_kept = false;
  double coverage_left = 0, coverage_right = 0;  // fraction of grid cells touched, [0, 1]
  std::vector<CalibrationViewResult> views;
  int views_used = 0;
  std::vector<std::string> warnings;
};

StereoCalibrationResult calibrateStereo(const std::vector<CalibrationImagePair>& pairs,
                                        const CalibrationBoard& board,
                                        const StereoCalibrationOptions& options);

// Variance of the Laplacian of an 8-bit grey image inside the convex hull of `uv`.
double boardSharpness(const cv::Mat& grey, const std::vector<cv::Point2f>& uv);

// Fraction of the cols x rows grid cells of a width x height image that hold a point.
double imageCoverage(const std::vector<std::vector<cv::Point2f>>& uv, int width, int height,
                     int cols, int rows);

// Parses "9x6" into cols, rows (both in [2, 100]); false when malformed.
bool parseBoardSize(const std::string& text, int* cols, int* rows);

}  // namespace vdock
