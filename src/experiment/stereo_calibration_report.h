#pragma once
// The report of `vdock calibrate-stereo --report DIR`: what a user needs to judge a
// stereo calibration (camera/stereo_calibration.h) before trusting it in the water.
//
// Writes into DIR (created if needed; each file atomically):
//   report.json          RMS (px) per camera and stereo, the rig (fx, fy, cx, cy, baseline
//                        mm), per view: files, used or why rejected, corners, sharpness,
//                        per-view RMS (px); coverage per camera; warnings; the board and
//                        the options used
//   per_view_errors.png  per-view RMS (px), left and right bars, rejected views marked,
//                        the stereo RMS as a line (gnuplot pngcairo; .dat and .gp beside it)
//   coverage.png         the kept views' corners on the coverage grid, left | right
// Throws DeviceError when gnuplot is missing (gnuplotAvailable() lets a caller check first).

#include <filesystem>

#include <nlohmann/json.hpp>

#include "camera/stereo_calibration.h"

namespace vdock {

nlohmann::json stereoCalibrationReportJson(const StereoCalibrationResult& result,
                                           const CalibrationBoard& board,
                                           const StereoCalibrationOptions& options);

void writeStereoCalibrationReport(const std::filesystem::path& dir,
                                  const StereoCalibrationResult& result,
                                  const CalibrationBoard& board,
                                  const StereoCalibrationOptions& options);

}  // namespace vdock
