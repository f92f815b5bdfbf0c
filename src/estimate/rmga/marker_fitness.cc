#include "estimate/rmga/marker_fitness.h"

#include <algorithm>
#include <cmath>

namespace vdock {

namespace {

constexpr int kInnerRings[][2] = {{0, 1}, {45, 6}, {80, 10}};  // radius %, points
constexpr double kOuterRadius = 1.35;
constexpr int kOuterPoints = 12;

inline void projectCentre(const double* k, bool distorted, double fx, double fy, double skew,
                          double cx, double cy, double X, double Y, double Z, double* u,
                          double* v) {
  const double iz = 1.0 / Z;
  double x = X * iz, y = Y * iz;
  if (distorted) {
    const double r2 = x * x + y * y;
    const double radial = (1.0 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]))) /
                          (1.0 + r2 * (k[5] + r2 * (k[6] + r2 * k[7])));
    const double xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
    const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
    x = xd;
    y = yd;
  }
  *u = fx * x + skew * y + cx;
  *v = fy * y + cy;
}

// Sum of one channel over a pattern of offsets around (u, v), scaled by (ru, rv), with
// a bounds check per sample (samples outside the image read zero): the slow path for
// spheres at the image border; scoreSphere has the fast path.
inline int sumPattern(const LabelMap& map, int channel, float u, float v, float ru, float rv,
                      const float* ox, const float* oy, int n, int* inside = nullptr) {
  const uint8_t* base = map.data.data() + channel;
  const int w = map.width, h = map.height, stride = map.stride;
  int sum = 0, in = 0;
  for (int i = 0; i < n; ++i) {
    const float fx = u + ru * ox[i], fy = v + rv * oy[i];
    if (fx < 0.f || fy < 0.f || fx >= w || fy >= h) continue;
    sum += base[(static_cast<int>(fy) * w + static_cast<int>(fx)) * stride];
    ++in;
  }
  if (inside) *inside = in;
  return sum;
}

}  // namespace

MarkerFitness::MarkerFitness(const StereoRig& rig, const MarkerModel& model)
    : rig_(rig), model_(model) {
  auto unpack = [](const PinholeCamera& c) {
    ViewCamera v{};
    v.fx = c.fx();
    v.fy = c.fy();
    v.skew = c.K()(0, 1);
    v.cx = c.cx();
    v.cy = c.cy();
    for (int i = 0; i < 8; ++i) v.k[i] = c.distortion().coeffs[i];
    v.distorted = !c.distortion().isZero();
    v.width = c.width();
    v.height = c.height();
    return v;
  };
  cam_left_ = unpack(rig.left);
  cam_right_ = unpack(rig.right);
  R_right_left_ = rig.T_right_left.linear();
  t_right_left_ = rig.T_right_left.translation();
  // Offsets carry +0.5 so that truncation to int rounds to the nearest pixel.
  for (const auto& ring : kInnerRings) {
    for (int i = 0; i < ring[1]; ++i) {
      const double a = 2.0 * M_PI * (i + 0.5 * (ring[1] > 6)) / ring[1];
      inner_x_.push_back(static_cast<float>(ring[0] / 100.0 * std::cos(a)));
      inner_y_.push_back(static_cast<float>(ring[0] / 100.0 * std::sin(a)));
    }
  }
  for (int i = 0; i < kOuterPoints; ++i) {
    const double a = 2.0 * M_PI * (i + 0.25) / kOuterPoints;
    outer_x_.push_back(static_cast<float>(kOuterRadius * std::cos(a)));
    outer_y_.push_back(static_cast<float>(kOuterRadius * std::sin(a)));
  }
  buildOffsets(&cam_left_);
  buildOffsets(&cam_right_);
}

void MarkerFitness::buildOffsets(ViewCamera* c) const {
  const int n = static_cast<int>(inner_x_.size() + outer_x_.size());
  const int steps = kMaxPatternRadiusPx * kRadiusStepsPerPixel + 1;
  c->offsets.resize(static_cast<size_t>(steps) * n);
  const double aspect = c->fy / c->fx;
  for (int step = 0; step < steps; ++step) {
    const double r = static_cast<double>(step) / kRadiusStepsPerPixel;
    for (int i = 0; i < n; ++i) {
      const bool inner = i < static_cast<int>(inner_x_.size());
      const int k = inner ? i : i - static_cast<int>(inner_x_.size());
      const double ox = inner ? inner_x_[k] : outer_x_[k];
      const double oy = inner ? inner_y_[k] : outer_y_[k];
      const int dx = static_cast<int>(std::lround(r * ox));
      const int dy = static_cast<int>(std::lround(r * aspect * oy));
      c->offsets[static_cast<size_t>(step) * n + i] = dy * c->width + dx;
    }
  }
}

void MarkerFitness::setFrame(const LabelMap* left, const LabelMap* right) {
  left_ = left;
  right_ = right;
}

void MarkerFitness::scoreSphere(const ViewCamera& c, const LabelMap& map, const Eigen::Vector3d& p,
                                int channel, double radius, double* hue, double* bright,
                                double* visible) const {
  *hue = *bright = *visible = 0.0;
  const double d2 = p.squaredNorm();
  const double r2 = radius * radius;
  if (p.z() <= radius * 1.05 || d2 <= r2 * 1.1) return;
  double u, v;
  projectCentre(c.k, c.distorted, c.fx, c.fy, c.skew, c.cx, c.cy, p.x(), p.y(), p.z(), &u, &v);
  const double rho = radius / std::sqrt(d2 - r2);
  const float ru = static_cast<float>(c.fx * rho), rv = static_cast<float>(c.fy * rho);
  // A sphere far outside the image cannot score; skip its samples.
  if (u + 1.4 * ru < 0 || v + 1.4 * rv < 0 || u - 1.4 * ru > c.width || v - 1.4 * rv > c.height)
    return;
  const int n_in = static_cast<int>(inner_x_.size()), n_out = static_cast<int>(outer_x_.size());
  const int bc = map.brightness_channel;
  double in_h, out_h, in_b, out_b;
  const double rpx = c.fx * rho;
  const double reach = kOuterRadius * std::max(rpx, c.fy * rho) + 1.0;
  if (rpx < kMaxPatternRadiusPx && u - reach >= 0 && v - reach >= 0 && u + reach <= c.width - 1 &&
      v + reach <= c.height - 1) {
    // Fast path: the whole pattern is in the image; one add and two loads a sample.
    const int step = static_cast<int>(rpx * kRadiusStepsPerPixel + 0.5);
    const int32_t* off = &c.offsets[static_cast<size_t>(step) * (n_in + n_out)];
    const int centre = static_cast<int>(v + 0.5) * map.width + static_cast<int>(u + 0.5);
    const uint8_t* d = map.data.data();
    const int stride = map.stride;
    int ih = 0, ib = 0, oh = 0, ob = 0;
    for (int i = 0; i < n_in; ++i) {
      const uint8_t* px = d + static_cast<size_t>(centre + off[i]) * stride;
      ih += px[channel];
      ib += px[bc];
    }
    for (int i = n_in; i < n_in + n_out; ++i) {
      const uint8_t* px = d + static_cast<size_t>(centre + off[i]) * stride;
      oh += px[channel];
      ob += px[bc];
    }
    in_h = ih;
    in_b = ib;
    out_h = oh;
    out_b = ob;
    *visible = 1.0;
  } else {
    const float uf = static_cast<float>(u) + 0.5f, vf = static_cast<float>(v) + 0.5f;
    int inside = 0;
    in_h =
        sumPattern(map, channel, uf, vf, ru, rv, inner_x_.data(), inner_y_.data(), n_in, &inside);
    *visible = static_cast<double>(inside) / n_in;
    out_h = sumPattern(map, channel, uf, vf, ru, rv, outer_x_.data(), outer_y_.data(), n_out);
    in_b = sumPattern(map, bc, uf, vf, ru, rv, inner_x_.data(), inner_y_.data(), n_in);
    out_b = sumPattern(map, bc, uf, vf, ru, rv, outer_x_.data(), outer_y_.data(), n_out);
  }
  const double k_in = 1.0 / (255.0 * n_in), k_out = 1.0 / (255.0 * n_out);
  *hue = std::max(0.0, in_h * k_in - out_h * k_out);
  *bright = std::max(0.0, in_b * k_in - out_b * k_out);
}

FitnessValue MarkerFitness::evaluate(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const {
  double sum_h = 0.0, sum_b = 0.0;
  for (const auto& s : model_.spheres) {
    const Eigen::Vector3d pl = R * s.center_mm + t;
    const Eigen::Vector3d pr = R_right_left_ * pl + t_right_left_;
    double h, b, v;
    scoreSphere(cam_left_, *left_, pl, s.color, s.radius_mm, &h, &b, &v);
    sum_h += h;
    sum_b += b;
    scoreSphere(cam_right_, *right_, pr, s.color, s.radius_mm, &h, &b, &v);
    sum_h += h;
    sum_b += b;
  }
  const double n = 2.0 * static_cast<double>(model_.spheres.size());
  FitnessValue f;
  f.hue = sum_h / n;
  f.brightness = sum_b / n;
  f.total = combineFitness(f.hue, f.brightness);
  return f;
}

void MarkerFitness::sphereScores(const Eigen::Isometry3d& T, std::vector<double>* hue,
                                 std::vector<double>* brightness,
                                 std::vector<double>* visible) const {
  const size_t n = model_.spheres.size();
  hue->assign(2 * n, 0.0);
  brightness->assign(2 * n, 0.0);
  if (visible) visible->assign(2 * n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const auto& s = model_.spheres[i];
    const Eigen::Vector3d pl = T * s.center_mm;
    const Eigen::Vector3d pr = R_right_left_ * pl + t_right_left_;
    double vl, vr;
    scoreSphere(cam_left_, *left_, pl, s.color, s.radius_mm, &(*hue)[i], &(*brightness)[i], &vl);
    scoreSphere(cam_right_, *right_, pr, s.color, s.radius_mm, &(*hue)[n + i],
                &(*brightness)[n + i], &vr);
    if (visible) {
      (*visible)[i] = vl;
      (*visible)[n + i] = vr;
    }
  }
}

}  // namespace vdock
