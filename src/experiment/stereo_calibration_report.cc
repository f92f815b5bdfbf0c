#include "experiment/stereo_calibration_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"

namespace vdock {

namespace {

nlohmann::json reportNumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

nlohmann::json calibratedCameraJson(const PinholeCamera& c) {
  nlohmann::json d = nlohmann::json::array();
  for (double k : c.distortion().coeffs) d.push_back(k);
  return {{"image_size", {c.width(), c.height()}},
          {"fx", c.fx()},
          {"fy", c.fy()},
          {"cx", c.cx()},
          {"cy", c.cy()},
          {"distortion_k1_k2_p1_p2_k3_k4_k5_k6", d}};
}

// The kept views' corners over the coverage grid; cells touched are tinted.
cv::Mat calibrationCoveragePicture(const StereoCalibrationResult& r,
                                   const StereoCalibrationOptions& o, bool left) {
  const PinholeCamera& cam = left ? r.rig.left : r.rig.right;
  cv::Mat img(cam.height(), cam.width(), CV_8UC3, cv::Scalar(40, 40, 40));
  const int cols = o.coverage_cols, rows = o.coverage_rows;
  std::vector<char> hit(static_cast<size_t>(cols) * rows, 0);
  for (const auto& v : r.views) {
    if (!v.used) continue;
    for (const auto& p : left ? v.uv_left : v.uv_right) {
      const int cx = static_cast<int>(p.x * cols / cam.width());
      const int cy = static_cast<int>(p.y * rows / cam.height());
      if (cx >= 0 && cx < cols && cy >= 0 && cy < rows) hit[cy * cols + cx] = 1;
    }
  }
  for (int cy = 0; cy < rows; ++cy)
    for (int cx = 0; cx < cols; ++cx) {
      const cv::Rect cell(cx * cam.width() / cols, cy * cam.height() / rows, cam.width() / cols,
                          cam.height() / rows);
      if (hit[cy * cols + cx]) cv::rectangle(img, cell, cv::Scalar(60, 90, 60), cv::FILLED);
      cv::rectangle(img, cell, cv::Scalar(110, 110, 110), 1);
    }
  for (const auto& v : r.views) {
    if (!v.used) continue;
    for (const auto& p : left ? v.uv_left : v.uv_right)
      cv::circle(img, p, 2, cv::Scalar(0, 220, 255), cv::FILLED, cv::LINE_AA);
  }
  std::ostringstream caption;
  caption.precision(0);
  caption << std::fixed << (left ? "left" : "right") << ": "
          << 100 * (left ? r.coverage_left : r.coverage_right) << " % of cells";
  cv::putText(img, caption.str(), {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  return img;
}

void writePerViewErrorPlot(const std::filesystem::path& dir, const StereoCalibrationResult& r) {
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < r.views.size(); ++i) {
    const auto& v = r.views[i];
    rows.push_back({static_cast<double>(i + 1), v.used ? v.rms_left_px : NAN,
                    v.used ? v.rms_right_px : NAN, v.used ? 0.0 : 1.0});
  }
  writeGnuplotTable(dir / "per_view_errors.dat",
                    {"view", "rms_left_px", "rms_right_px", "rejected"}, rows);
  double top = r.rms_stereo_px * 2;
  for (const auto& v : r.views)
    if (v.used) top = std::max({top, v.rms_left_px * 1.15, v.rms_right_px * 1.15});
  std::ostringstream gp;
  gp << "# Written by vdock (stereo_calibration_report.cc); run with: gnuplot per_view_errors.gp\n"
     << "set datafile missing NaN\n"
     << "set terminal pngcairo size 900,450 font 'Sans,10'\n"
     << "set output 'per_view_errors.png'\n"
     << "set title "
     << gnuplotQuoted("Per-view reprojection RMS (" + std::to_string(r.views_used) + " of " +
                      std::to_string(r.views.size()) + " views kept; x = rejected)")
     << "\n"
     << "set xlabel 'view (pair number in sorted order)'\nset ylabel 'RMS (px)'\n"
     << "set yrange [0:" << top << "]\nset xrange [0.3:" << r.views.size() + 0.7 << "]\n"
     << "set xtics 1\nset grid ytics\nset key top left\nset boxwidth 0.35\n"
     << "set style fill solid 0.8\n"
     << "plot 'per_view_errors.dat' using ($1-0.18):2 with boxes lc rgb '#1f77b4' title 'left', "
        "\\\n"
     << "     '' using ($1+0.18):3 with boxes lc rgb '#ff7f0e' title 'right', \\\n"
     << "     '' using 1:($4 > 0 ? " << top * 0.05 << " : NaN) with points pt 2 ps 2 lc rgb "
     << "'#d62728' title 'rejected', \\\n"
     << "     " << r.rms_stereo_px << " with lines dt 2 lc rgb 'black' title "
     << gnuplotQuoted("stereo RMS " + std::to_string(r.rms_stereo_px).substr(0, 5) + " px") << "\n";
  const auto script = dir / "per_view_errors.gp";
  writeTextFile(script, gp.str());
  runGnuplotScript(script);
}

}  // namespace

nlohmann::json stereoCalibrationReportJson(const StereoCalibrationResult& r,
                                           const CalibrationBoard& board,
                                           const StereoCalibrationOptions& o) {
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : r.views) {
    nlohmann::json j = {{"left", v.left_name},
                        {"right", v.right_name},
                        {"used", v.used},
                        {"corners_left", v.corners_left},
                        {"corners_right", v.corners_right},
                        {"sharpness_left", v.sharpness_left},
                        {"sharpness_right", v.sharpness_right},
                        {"rms_left_px", reportNumberOrNull(v.rms_left_px)},
                        {"rms_right_px", reportNumberOrNull(v.rms_right_px)}};
    if (v.used) j["corners_common"] = v.corners_common;
    if (!v.used) j["rejected"] = v.rejected;
    views.push_back(j);
  }
  const Eigen::Vector3d t = r.rig.T_right_left.translation();
  const bool charuco = board.kind == CalibrationBoard::Kind::kCharuco;
  nlohmann::json board_json = {{"kind", charuco ? "charuco" : "chessboard"},
                               {charuco ? "squares" : "inner_corners", {board.cols, board.rows}},
                               {"square_mm", board.square_mm}};
  if (charuco) {
    board_json["marker_mm"] = board.marker_mm;
    board_json["aruco_dictionary"] = board.aruco_dictionary;
  }
  return {{"rms_left_px", r.rms_left_px},
          {"rms_right_px", r.rms_right_px},
          {"rms_stereo_fixed_intrinsics_px", r.rms_stereo_fixed_px},
          {"rms_stereo_px", r.rms_stereo_px},
          {"joint_refinement_kept", r.joint_refinement_kept},
          {"views_total", r.views.size()},
          {"views_used", r.views_used},
          {"coverage_left", r.coverage_left},
          {"coverage_right", r.coverage_right},
          {"coverage_grid", {o.coverage_cols, o.coverage_rows}},
          {"left", calibratedCameraJson(r.rig.left)},
          {"right", calibratedCameraJson(r.rig.right)},
          {"baseline_mm", r.rig.baselineMm()},
          {"T_mm", {t.x(), t.y(), t.z()}},
          {"warnings", r.warnings},
          {"board", board_json},
          {"options",
           {{"min_sharpness", o.min_sharpness},
            {"min_relative_sharpness", o.min_relative_sharpness},
            {"outlier_factor", o.outlier_factor},
            {"outlier_floor_px", o.outlier_floor_px},
            {"joint_refinement", o.joint_refinement},
            {"warn_rms_px", o.warn_rms_px},
            {"warn_coverage", o.warn_coverage}}},
          {"views", views}};
}

void writeStereoCalibrationReport(const std::filesystem::path& dir,
                                  const StereoCalibrationResult& r, const CalibrationBoard& board,
                                  const StereoCalibrationOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), "", "cannot create report folder: " + ec.message());
  writeJsonFile(dir / "report.json", stereoCalibrationReportJson(r, board, o));
  writePerViewErrorPlot(dir, r);
  cv::Mat l = calibrationCoveragePicture(r, o, true), rr = calibrationCoveragePicture(r, o, false),
          both;
  const int h = std::max(l.rows, rr.rows);
  cv::copyMakeBorder(l, l, 0, h - l.rows, 0, 0, cv::BORDER_CONSTANT);
  cv::copyMakeBorder(rr, rr, 0, h - rr.rows, 0, 0, cv::BORDER_CONSTANT);
  cv::hconcat(l, rr, both);
  const auto partial = dir / "coverage.partial.png";
  if (!cv::imwrite(partial.string(), both))
    throw InputError((dir / "coverage.png").string(), "", "cannot write image");
  std::filesystem::rename(partial, dir / "coverage.png");
}

}  // namespace vdock
