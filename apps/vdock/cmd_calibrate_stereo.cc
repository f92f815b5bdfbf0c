// `vdock calibrate-stereo`: a stereo calibration from pairs of board images
// (camera/stereo_calibration.h), written as the stereo YAML that `vdock estimate` reads
// (x_right = R x_left + T, T in mm), with an optional report folder
// (experiment/stereo_calibration_report.h).
//
//   vdock calibrate-stereo --left 'left*.jpg' --right 'right*.jpg' --chessboard 9x6
//       --square-mm 25 --out stereo.yaml [--report DIR]
//   vdock calibrate-stereo ... --charuco 5x7 --square-mm 30 --marker-mm 22 [--dictionary 4x4_50]
//   vdock calibrate-stereo --sbs 'sbs*.jpg' ...   (side-by-side frames: left half | right half)
//
// The globs are expanded by vdock (quote them), sorted, and paired in order. Bad input
// (no match, different counts, a bad board) is one line on stderr, a non-zero exit and no
// output file; the YAML is written to OUT.partial.EXT and renamed when complete.

#include <glob.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <opencv2/aruco/dictionary.hpp>

#include "apps/vdock/command.h"
#include "camera/stereo_calibration.h"
#include "camera/stereo_rig.h"
#include "core/error.h"
#include "experiment/gnuplot_plot.h"
#include "experiment/stereo_calibration_report.h"
#include "io/image_source.h"

namespace vdock::app {
namespace {

struct CalibrateStereoArgs {
  std::string left, right, sbs, chessboard, charuco, dictionary = "4x4_50", out, report;
  double square_mm = 0, marker_mm = 0;
  std::string joint = "on";
  StereoCalibrationOptions options;
};

std::vector<std::string> expandGlob(const std::string& pattern, const std::string& option) {
  glob_t g{};
  const int rc = glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> files;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (files.empty()) throw InputError(option, "", "no file matches '" + pattern + "'");
  return files;  // glob(3) sorts unless GLOB_NOSORT
}

int dictionaryId(const std::string& name) {
  static const std::map<std::string, int> ids = {
      {"4x4_50", cv::aruco::DICT_4X4_50},          {"4x4_100", cv::aruco::DICT_4X4_100},
      {"4x4_250", cv::aruco::DICT_4X4_250},        {"4x4_1000", cv::aruco::DICT_4X4_1000},
      {"5x5_50", cv::aruco::DICT_5X5_50},          {"5x5_100", cv::aruco::DICT_5X5_100},
      {"5x5_250", cv::aruco::DICT_5X5_250},        {"5x5_1000", cv::aruco::DICT_5X5_1000},
      {"6x6_50", cv::aruco::DICT_6X6_50},          {"6x6_100", cv::aruco::DICT_6X6_100},
      {"6x6_250", cv::aruco::DICT_6X6_250},        {"6x6_1000", cv::aruco::DICT_6X6_1000},
      {"7x7_50", cv::aruco::DICT_7X7_50},          {"7x7_100", cv::aruco::DICT_7X7_100},
      {"7x7_250", cv::aruco::DICT_7X7_250},        {"7x7_1000", cv::aruco::DICT_7X7_1000},
      {"original", cv::aruco::DICT_ARUCO_ORIGINAL}};
  const auto it = ids.find(name);
  if (it == ids.end())
    throw InputError("--dictionary", "",
                     "unknown ArUco dictionary '" + name +
                         "' (expected e.g. 4x4_50, 5x5_100, "
                         "6x6_250, 7x7_1000 or original)");
  return it->second;
}

CalibrationBoard boardFromArgs(const CalibrateStereoArgs& a) {
  if (a.chessboard.empty() == a.charuco.empty())
    throw InputError("--chessboard", "", "give exactly one of --chessboard CxR or --charuco CxR");
  CalibrationBoard b;
  const bool charuco = !a.charuco.empty();
  const std::string option = charuco ? "--charuco" : "--chessboard";
  b.kind = charuco ? CalibrationBoard::Kind::kCharuco : CalibrationBoard::Kind::kChessboard;
  if (!parseBoardSize(charuco ? a.charuco : a.chessboard, &b.cols, &b.rows))
    throw InputError(option, "",
                     std::string("expected COLSxROWS (") + (charuco ? "squares" : "inner corners") +
                         ", 2-100 each, e.g. " + (charuco ? "5x7" : "9x6") + "), got '" +
                         (charuco ? a.charuco : a.chessboard) + "'");
  b.square_mm = a.square_mm;
  if (charuco) {
    b.marker_mm = a.marker_mm;
    b.aruco_dictionary = dictionaryId(a.dictionary);
  }
  const std::string problem = b.validate();
  if (!problem.empty()) {
    const std::string field = problem.substr(0, problem.find(':'));
    const std::string opt = field == "square_mm"   ? "--square-mm"
                            : field == "marker_mm" ? "--marker-mm"
                            : field == "board"     ? option
                                                   : "--dictionary";
    throw InputError(opt, "", problem.substr(problem.find(':') + 2));
  }
  return b;
}

std::filesystem::path partialPath(const std::filesystem::path& out) {
  return out.parent_path() / (out.stem().string() + ".partial" + out.extension().string());
}

void runCalibrateStereo(const CalibrateStereoArgs& a) {
  const CalibrationBoard board = boardFromArgs(a);
  StereoCalibrationOptions options = a.options;
  if (a.joint != "on" && a.joint != "off")
    throw InputError("--joint-refinement", "", "expected on or off, got '" + a.joint + "'");
  options.joint_refinement = a.joint == "on";
  throwIfInvalid(options.validate(), "calibrate-stereo");
  const std::filesystem::path out(a.out);
  const std::string ext = out.extension().string();
  if (ext != ".yaml" && ext != ".yml" && ext != ".json")
    throw InputError("--out", "", "expected a .yaml, .yml or .json file name, got '" + a.out + "'");
  if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path()))
    throw InputError("--out", "", "folder '" + out.parent_path().string() + "' does not exist");
  if (!a.report.empty() && !gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)");

  std::vector<CalibrationImagePair> pairs;
  if (!a.sbs.empty()) {
    if (!a.left.empty() || !a.right.empty())
      throw InputError("--sbs", "", "give --sbs alone, without --left and --right");
    for (const std::string& file : expandGlob(a.sbs, "--sbs")) {
      const cv::Mat whole = readImageBgr(file);
      if (whole.cols % 2 != 0)
        throw InputError(
            file, "",
            "a side-by-side image needs an even width, got " + std::to_string(whole.cols));
      const int half = whole.cols / 2;
      pairs.push_back({whole(cv::Rect(0, 0, half, whole.rows)).clone(),
                       whole(cv::Rect(half, 0, half, whole.rows)).clone(), file + " (left half)",
                       file + " (right half)"});
    }
  } else {
    if (a.left.empty() || a.right.empty())
      throw InputError(a.left.empty() ? "--left" : "--right", "",
                       "missing: give --left and --right globs, or --sbs for side-by-side images");
    const std::vector<std::string> left = expandGlob(a.left, "--left");
    const std::vector<std::string> right = expandGlob(a.right, "--right");
    if (left.size() != right.size())
      throw InputError("--right", "",
                       std::to_string(left.size()) + " files match --left '" + a.left + "' but " +
                           std::to_string(right.size()) + " match --right '" + a.right +
                           "' (pairs are made in sorted order)");
    for (size_t i = 0; i < left.size(); ++i)
      pairs.push_back({readImageBgr(left[i]), readImageBgr(right[i]), left[i], right[i]});
  }

  const StereoCalibrationResult r = calibrateStereo(pairs, board, options);

  const auto partial = partialPath(out);
  writeStereoRig(partial, r.rig);
  std::filesystem::rename(partial, out);
  if (!a.report.empty()) writeStereoCalibrationReport(a.report, r, board, options);

  std::printf(
      "calibrated from %d of %zu pairs: RMS left %.3f px, right %.3f px, stereo %.3f px%s\n",
      r.views_used, r.views.size(), r.rms_left_px, r.rms_right_px, r.rms_stereo_px,
      r.joint_refinement_kept ? " (joint refinement)" : " (intrinsics fixed)");
  std::printf(
      "left fx %.2f fy %.2f px, right fx %.2f fy %.2f px, baseline %.2f mm; coverage %.0f "
      "%% / %.0f %% of a %dx%d grid\n",
      r.rig.left.fx(), r.rig.left.fy(), r.rig.right.fx(), r.rig.right.fy(), r.rig.baselineMm(),
      100 * r.coverage_left, 100 * r.coverage_right, options.coverage_cols, options.coverage_rows);
  for (const auto& v : r.views)
    if (!v.used)
      std::printf("rejected %s + %s: %s\n", v.left_name.c_str(), v.right_name.c_str(),
                  v.rejected.c_str());
  for (const auto& w : r.warnings) std::fprintf(stderr, "WARNING: %s\n", w.c_str());
  std::printf(
      "wrote %s%s\n", out.string().c_str(),
      a.report.empty()
          ? ""
          : (" and " + a.report + "/{report.json, per_view_errors.png, coverage.png}").c_str());
}

const CommandRegistration kCalibrateStereo("calibrate-stereo", [](CLI::App& root) {
  auto a = std::make_shared<CalibrateStereoArgs>();
  auto* cmd = root.add_subcommand(
      "calibrate-stereo",
      "Stereo calibration from pairs of chessboard or ChArUco images -> stereo YAML (T in mm)");
  cmd->add_option("--left", a->left, "left images: a glob, quoted ('left*.jpg'); sorted");
  cmd->add_option("--right", a->right, "right images: a glob; paired with --left in sorted order");
  cmd->add_option("--sbs", a->sbs,
                  "side-by-side images (a glob) instead of --left/--right: left half | right half");
  cmd->add_option("--chessboard", a->chessboard, "chessboard inner corners COLSxROWS, e.g. 9x6");
  cmd->add_option("--charuco", a->charuco, "ChArUco board squares COLSxROWS, e.g. 5x7");
  cmd->add_option("--square-mm", a->square_mm, "side of one board square (mm)")->required();
  cmd->add_option("--marker-mm", a->marker_mm, "ChArUco: side of one ArUco marker (mm)");
  cmd->add_option("--dictionary", a->dictionary,
                  "ChArUco: ArUco dictionary (4x4_50, 5x5_100, 6x6_250, ...; default 4x4_50)");
  cmd->add_option("--out", a->out, "stereo calibration to write (.yaml or .json)")->required();
  cmd->add_option("--report", a->report,
                  "folder for report.json, per_view_errors.png and coverage.png");
  cmd->add_option("--joint-refinement", a->joint,
                  "refine intrinsics and extrinsics together after the fixed-intrinsics step, "
                  "kept when it lowers the RMS: on|off (default on)");
  cmd->add_option("--min-sharpness", a->options.min_sharpness,
                  "reject views whose board's variance of Laplacian is below this (default 100)");
  cmd->add_option("--min-relative-sharpness", a->options.min_relative_sharpness,
                  "... or below this fraction of the views' median (default 0.15)");
  cmd->add_option("--outlier-factor", a->options.outlier_factor,
                  "reject views whose per-view RMS exceeds this x the median (and "
                  "--outlier-floor-px); default 3")
      ->capture_default_str();
  cmd->add_option("--outlier-floor-px", a->options.outlier_floor_px,
                  "per-view RMS below this is never an outlier (px; default 0.5)");
  cmd->add_option("--warn-rms-px", a->options.warn_rms_px,
                  "warn when the stereo RMS exceeds this (px; default 1)");
  cmd->add_option("--warn-coverage", a->options.warn_coverage,
                  "warn when a camera's corners touch less than this fraction of an 8x6 grid "
                  "(default 0.5)");
  cmd->callback([a] { runCalibrateStereo(*a); });
});

}  // namespace
}  // namespace vdock::app
