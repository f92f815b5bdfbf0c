#include "io/marker_overlay.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vdock {

namespace {
cv::Scalar colorFor(const ColorClass& c) {
  cv::Mat hsv(1, 1, CV_32FC3, cv::Scalar(static_cast<float>(c.hue_deg), 1.f, 1.f)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3f v = bgr.at<cv::Vec3f>(0, 0);
  return {v[0] * 255, v[1] * 255, v[2] * 255};
}
cv::Point toPoint(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * 4)), static_cast<int>(std::lround(p.y() * 4))};
}
}  // namespace

void drawMarkerOverlay(const PinholeCamera& cam, const Eigen::Isometry3d& T,
                       const MarkerModel& model, bool detected, cv::Mat* bgr) {
  const int thickness = detected ? 2 : 1;
  for (const auto& s : model.spheres) {
    const Eigen::Vector3d c = T * s.center_mm;
    if (c.z() <= s.radius_mm) continue;
    const double r_px =
        cam.fx() * s.radius_mm / std::sqrt(c.squaredNorm() - s.radius_mm * s.radius_mm);
    cv::circle(*bgr, toPoint(cam.project(c)), static_cast<int>(std::lround(r_px * 4)),
               colorFor(model.colors[s.color]), thickness, cv::LINE_AA, 2);
    cv::circle(*bgr, toPoint(cam.project(c)), static_cast<int>(std::lround(r_px * 4)),
               cv::Scalar(255, 255, 255), 1, cv::LINE_AA, 2);
  }
  const Eigen::Vector3d o = T.translation();
  if (o.z() <= 10) return;
  const double L = 50.0;
  const cv::Scalar axes[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = T * (L * Eigen::Vector3d::Unit(k));
    if (e.z() <= 10) continue;
    cv::line(*bgr, toPoint(cam.project(o)), toPoint(cam.project(e)), axes[k], thickness,
             cv::LINE_AA, 2);
  }
}

cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right, const std::string& caption) {
  const int h = std::max(left.rows, right.rows);
  cv::Mat out(h + 24, left.cols + right.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  left.copyTo(out(cv::Rect(0, 24, left.cols, left.rows)));
  right.copyTo(out(cv::Rect(left.cols, 24, right.cols, right.rows)));
  cv::putText(out, caption, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return out;
}

}  // namespace vdock
