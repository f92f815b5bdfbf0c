#include "support/synthetic_stereo.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace vdock::testing {

namespace {

cv::Vec3d hueToBgr(double hue_deg, double value) {
  cv::Mat hsv(1, 1, CV_32FC3, cv::Scalar(static_cast<float>(hue_deg), 1.0f, 1.0f)), rgb;
  cv::cvtColor(hsv, rgb, cv::COLOR_HSV2BGR);
  const cv::Vec3f c = rgb.at<cv::Vec3f>(0, 0);
  return {c[0] * value, c[1] * value, c[2] * value};
}

}  // namespace

StereoRig exampleRig() {
  Eigen::Matrix3d K;
  K << 700, 0, 322, 0, 700, 238, 0, 0, 1;
  Distortion D;
  D.coeffs = {-0.05, 0.01, 0.0005, -0.0003, 0, 0, 0, 0};
  StereoRig rig;
  rig.left = PinholeCamera(640, 480, K, D);
  Eigen::Matrix3d K2 = K;
  K2(0, 2) = 318;
  rig.right = PinholeCamera(640, 480, K2, D);
  rig.T_right_left.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  rig.T_right_left.translation() = Eigen::Vector3d(-120, 0.3, 0.5);
  return rig;
}

void paintMarker(const PinholeCamera& cam, const Eigen::Isometry3d& T, const MarkerModel& model,
                 double sphere_value, cv::Mat* bgr) {
  // Far spheres first, so nearer ones cover them.
  std::vector<int> order(model.spheres.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return (T * model.spheres[a].center_mm).norm() > (T * model.spheres[b].center_mm).norm();
  });
  constexpr int kSub = 4;
  for (int idx : order) {
    const auto& s = model.spheres[idx];
    const Eigen::Vector3d c = T * s.center_mm;
    if (c.z() <= s.radius_mm) continue;
    const double r = s.radius_mm;
    const Eigen::Vector2d uv = cam.project(c);
    const double rad_px = 1.3 * cam.fx() * r / std::sqrt(c.squaredNorm() - r * r) + 3;
    const int x0 = std::max(0, static_cast<int>(uv.x() - rad_px));
    const int x1 = std::min(bgr->cols - 1, static_cast<int>(uv.x() + rad_px));
    const int y0 = std::max(0, static_cast<int>(uv.y() - rad_px));
    const int y1 = std::min(bgr->rows - 1, static_cast<int>(uv.y() + rad_px));
    const cv::Vec3d color = hueToBgr(model.colors[s.color].hue_deg, 1.0);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        cv::Vec3d acc(0, 0, 0);
        int hits = 0;
        for (int sy = 0; sy < kSub; ++sy)
          for (int sx = 0; sx < kSub; ++sx) {
            const Eigen::Vector2d p(x - 0.5 + (sx + 0.5) / kSub, y - 0.5 + (sy + 0.5) / kSub);
            const Eigen::Vector3d d = cam.pixelToRay(p).normalized();
            const double b = d.dot(c);
            const double disc = b * b - (c.squaredNorm() - r * r);
            if (disc < 0) continue;
            const Eigen::Vector3d hit = d * (b - std::sqrt(disc));
            const Eigen::Vector3d n = (hit - c) / r;
            const double shade = 0.55 + 0.45 * std::max(0.0, -n.dot(d));
            acc += color * (sphere_value * shade);
            ++hits;
          }
        if (hits == 0) continue;
        const double a = static_cast<double>(hits) / (kSub * kSub);
        cv::Vec3b& px = bgr->at<cv::Vec3b>(y, x);
        for (int k = 0; k < 3; ++k)
          px[k] = cv::saturate_cast<uint8_t>((1 - a) * px[k] + acc[k] / (kSub * kSub));
      }
  }
}

std::pair<cv::Mat, cv::Mat> synthesizeStereoPair(const StereoRig& rig, const MarkerModel& model,
                                                 const Eigen::Isometry3d& T_left_marker,
                                                 const SyntheticOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  // One clutter layout in the world, seen by both cameras at the same place (a planar
  // backdrop 2 m away), so that it looks like a real scene and not like noise.
  struct Rect {
    double x, y, w, h;
    cv::Scalar color;
  };
  std::vector<Rect> rects;
  for (int i = 0; i < o.clutter; ++i) {
    const double grey = 40 + 160 * u(rng);
    // Near-neutral clutter seen through the same water as the backdrop, so it carries
    // the backdrop's colour cast (as everything under water does); same-hue clutter is
    // the `distractor` option's job.
    const cv::Scalar& bg = o.background_bgr;
    const double mean_bg = (bg[0] + bg[1] + bg[2]) / 3.0;
    const cv::Scalar tint(grey * (0.94 + 0.12 * u(rng)) * bg[0] / mean_bg,
                          grey * (0.94 + 0.12 * u(rng)) * bg[1] / mean_bg,
                          grey * (0.94 + 0.12 * u(rng)) * bg[2] / mean_bg);
    rects.push_back({-1200 + 2400 * u(rng), -900 + 1800 * u(rng), 100 + 400 * u(rng),
                     100 + 400 * u(rng), tint});
  }
  if (o.distractor) rects.push_back({300, 250, 300, 40, cv::Scalar(30, 30, 210)});

  auto render = [&](const PinholeCamera& cam, const Eigen::Isometry3d& T_cam_left,
                    uint64_t noise_seed) {
    cv::Mat img(cam.height(), cam.width(), CV_8UC3, o.background_bgr);
    for (int y = 0; y < img.rows; ++y)  // vertical light gradient
      for (int x = 0; x < img.cols; ++x) {
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        const double g = 1.15 - 0.3 * y / img.rows;
        for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uint8_t>(p[k] * g);
      }
    for (const auto& r : rects) {
      std::vector<cv::Point> poly;
      for (const auto& c : {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                            Eigen::Vector2d(0, 1)}) {
        const Eigen::Vector3d p_left(r.x + c.x() * r.w, r.y + c.y() * r.h, 2000);
        const Eigen::Vector2d uv = cam.project(T_cam_left * p_left);
        poly.emplace_back(static_cast<int>(std::lround(uv.x())),
                          static_cast<int>(std::lround(uv.y())));
      }
      cv::fillConvexPoly(img, poly, r.color, cv::LINE_AA);
    }
    paintMarker(cam, T_cam_left * T_left_marker, model, o.sphere_value, &img);
    if (o.glow_px > 0) {
      cv::Mat glow;
      cv::GaussianBlur(img, glow, cv::Size(), o.glow_px);
      cv::addWeighted(img, 0.75, glow, 0.35, 0, img);
    }
    if (o.noise_sigma > 0) {
      cv::Mat noise(img.size(), CV_16SC3);
      cv::RNG cvrng(noise_seed);
      cvrng.fill(noise, cv::RNG::NORMAL, 0, o.noise_sigma);
      cv::Mat img16;
      img.convertTo(img16, CV_16SC3);
      img16 += noise;
      img16.convertTo(img, CV_8UC3);
    }
    return img;
  };
  cv::Mat left = render(rig.left, Eigen::Isometry3d::Identity(), o.seed * 2 + 1);
  cv::Mat right = render(rig.right, rig.T_right_left, o.seed * 2 + 2);
  return {left, right};
}

}  // namespace vdock::testing
