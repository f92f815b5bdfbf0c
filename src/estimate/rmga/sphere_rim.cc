#include "estimate/rmga/sphere_rim.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "estimate/rmga/linear_light.h"
#include "estimate/rmga/sphere_contrast.h"

namespace vdock {

bool rimOnImage(const cv::Mat& bgr, const Eigen::Vector2d& uv, const Eigen::Vector2d& dir,
                double rim_r, double* t_edge, const ColorClass* colour) {
  const double step = 0.25, t0 = 0.6 * rim_r, t1 = 1.45 * rim_r;
  const int n = static_cast<int>((t1 - t0) / step) + 1;
  // Profile buffers reused across spokes (this runs ~200 times a frame).
  thread_local std::vector<Eigen::Vector3d> c;
  c.resize(n);
  Eigen::Vector3d in = Eigen::Vector3d::Zero(), out = Eigen::Vector3d::Zero();
  int n_in = 0, n_out = 0;
  // Bilinear samples in linear light ((u, v) clamped into the image), the 2x2 block's
  // values kept while consecutive samples (0.25 px apart) stay in it.
  const auto& lin = srgbToLinearTable();
  int bx = -1, by = -1;
  double block[4][3] = {};
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * step;
    const Eigen::Vector2d p = uv + t * dir;
    // Truncation, not floor: they differ only below 0, which the clamp takes to 0 anyway.
    const int x0 = std::clamp(static_cast<int>(p.x()), 0, bgr.cols - 2);
    const int y0 = std::clamp(static_cast<int>(p.y()), 0, bgr.rows - 2);
    if (x0 != bx || y0 != by) {
      for (int dy = 0; dy < 2; ++dy) {
        const uint8_t* row = bgr.ptr<uint8_t>(y0 + dy) + 3 * x0;
        for (int k = 0; k < 6; ++k) block[2 * dy + k / 3][k % 3] = lin[row[k]];
      }
      bx = x0;
      by = y0;
    }
    const double fx = p.x() - x0, fy = p.y() - y0;
    const double w[4] = {(1.0 - fy) * (1.0 - fx), (1.0 - fy) * fx, fy * (1.0 - fx), fy * fx};
    for (int ch = 0; ch < 3; ++ch) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += w[k] * block[k][ch];
      c[i][ch] = sum;
    }
    if (t >= 0.7 * rim_r && t <= 0.85 * rim_r) in += c[i], ++n_in;
    if (t >= 1.2 * rim_r && t <= 1.35 * rim_r) out += c[i], ++n_out;
  }
  if (n_in == 0 || n_out == 0) return false;
  in /= n_in;
  out /= n_out;
  const Eigen::Vector3d d = in - out;
  // Contrast at least ~3 sRGB levels at mid-grey.
  if (d.norm() < 0.006) return false;
  if (colour && contrastColourMembership(*colour, d) < 0.5) return false;
  thread_local std::vector<double> p;
  p.resize(n);
  for (int i = 0; i < n; ++i) p[i] = (c[i] - out).dot(d) / d.squaredNorm();
  // The edge is where the profile falls fastest: the fall over a window of 2h pixels
  // (+-h); the first peak of it outward from 0.8 radii that reaches half the largest
  // fall in 0.8-1.25 radii (a face of the box just outside the rim can make a second,
  // larger step further out), located by the centroid of the fall above 30 % of the
  // peak within max(1, h) pixels of it. (Not the half level between the two sides:
  // that moves with every change of the background beyond the rim and with the
  // sphere's shading.) The window is the narrowest of 1, 2 and 4 pixels over which the
  // profile falls by at least 0.3 of the contrast: a sharp rim is located on a 1-pixel
  // window, one blurred by forward scatter (at 40 FTU the narrow lobe spreads a rim over
  // 4-5 px, a fall of 0.1 of the contrast per pixel) on a wider one, which averages the
  // noise of its weak gradient; a symmetric blur leaves the steepest point in place.
  for (const double h_px : {0.5, 1.0, 2.0}) {
    const int h = static_cast<int>(std::lround(h_px / step));
    thread_local std::vector<double> g;
    g.assign(n, 0.0);
    double g_max = 0.0;
    for (int i = h; i + h < n; ++i) {
      g[i] = p[i - h] - p[i + h];
      const double t = t0 + i * step;
      if (t >= 0.8 * rim_r && t <= 1.25 * rim_r) g_max = std::max(g_max, g[i]);
    }
    if (g_max < 0.3) continue;  // a fall of at least 0.3 of the contrast over the window
    int best = -1;
    for (int i = h + 1; i + h + 1 < n; ++i) {
      const double t = t0 + i * step;
      if (t < 0.8 * rim_r || t > 1.25 * rim_r) continue;
      if (g[i] >= 0.5 * g_max && g[i] >= g[i - 1] && g[i] >= g[i + 1]) {
        best = i;
        break;
      }
    }
    if (best < 0) return false;
    const int w = static_cast<int>(std::lround(std::max(1.0, h_px) / step));
    double sw = 0, st = 0;
    for (int i = std::max(h, best - w); i <= std::min(n - 1 - h, best + w); ++i) {
      const double gi = g[i] - 0.3 * g[best];
      if (gi <= 0) continue;
      sw += gi;
      st += gi * (t0 + i * step);
    }
    if (sw <= 0) return false;
    // The profile must not rise again outside the edge (clutter, another blob).
    for (int i = best + w; i < n; ++i)
      if (p[i] > 0.8) return false;
    *t_edge = st / sw;
    return true;
  }
  return false;
}

namespace {

constexpr int kRimSpokes = 32;

// Rim points on the spokes from c that stay in the image and clear of `avoid`.
std::vector<std::pair<int, Eigen::Vector2d>> castSpokes(
    const cv::Mat& bgr, const Eigen::Vector2d& c, double radius_px,
    const std::vector<std::pair<Eigen::Vector2d, double>>& avoid) {
  std::vector<std::pair<int, Eigen::Vector2d>> points;
  const auto inside = [&bgr](const Eigen::Vector2d& p) {
    return p.x() >= 1.0 && p.y() >= 1.0 && p.x() <= bgr.cols - 2.0 && p.y() <= bgr.rows - 2.0;
  };
  for (int k = 0; k < kRimSpokes; ++k) {
    const double a = 2.0 * M_PI * k / kRimSpokes;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const Eigen::Vector2d end = c + 1.45 * radius_px * dir;
    if (!inside(c + 0.6 * radius_px * dir) || !inside(end)) continue;
    bool clear = true;
    for (const auto& [o, r] : avoid)
      if ((end - o).norm() < r || (c + radius_px * dir - o).norm() < r) clear = false;
    if (!clear) continue;
    double t = 0.0;
    if (rimOnImage(bgr, c, dir, radius_px, &t)) points.push_back({k, c + t * dir});
  }
  return points;
}

// Least-squares circle (Gauss-Newton on the points' distances) from centre c, radius r.
// Returns the residuals at the result.
std::vector<double> fitCircle(const std::vector<Eigen::Vector2d>& p, Eigen::Vector2d* c, double* r,
                              Eigen::Matrix3d* JtJ) {
  std::vector<double> res(p.size());
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector2d d = p[i] - *c;
      const double n = std::max(d.norm(), 1e-9);
      res[i] = n - *r;
      const Eigen::Vector3d J(-d.x() / n, -d.y() / n, -1.0);
      H += J * J.transpose();
      g += J * res[i];
    }
    *JtJ = H;
    const Eigen::Vector3d step = -H.ldlt().solve(g);
    if (!step.allFinite()) break;
    *c += step.head<2>();
    *r += step[2];
    if (step.norm() < 1e-4) break;
  }
  for (size_t i = 0; i < p.size(); ++i) res[i] = (p[i] - *c).norm() - *r;
  return res;
}

}  // namespace

bool fitRimCircle(const cv::Mat& bgr, const Eigen::Vector2d& uv0, double radius_px,
                  const std::vector<std::pair<Eigen::Vector2d, double>>& avoid, RimCircle* out) {
  if (!(radius_px >= 2.0) || bgr.type() != CV_8UC3) return false;
  Eigen::Vector2d c = uv0;
  RimCircle fit;
  bool ok = false;
  for (int round = 0; round < 4; ++round) {
    // 1. Rim points around the current centre, enough of them and around half the outline.
    const auto points = castSpokes(bgr, c, radius_px, avoid);
    ok = false;
    if (static_cast<int>(points.size()) < kRimSpokes / 4) break;
    // 2. The circle, refitted without the points far from it.
    std::vector<Eigen::Vector2d> p;
    std::vector<int> spoke;
    for (const auto& [k, q] : points) p.push_back(q), spoke.push_back(k);
    Eigen::Vector2d cc = c;
    double r = radius_px;
    Eigen::Matrix3d JtJ;
    std::vector<double> res = fitCircle(p, &cc, &r, &JtJ);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<double> a(res.size());
      for (size_t i = 0; i < res.size(); ++i) a[i] = std::abs(res[i]);
      std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
      const double limit = std::max(0.5, 3.0 * 1.4826 * a[a.size() / 2]);
      std::vector<Eigen::Vector2d> kept;
      std::vector<int> kept_spoke;
      for (size_t i = 0; i < p.size(); ++i)
        if (std::abs(res[i]) <= limit) kept.push_back(p[i]), kept_spoke.push_back(spoke[i]);
      if (kept.size() == p.size()) break;
      p = kept;
      spoke = kept_spoke;
      if (static_cast<int>(p.size()) < kRimSpokes / 4) break;
      res = fitCircle(p, &cc, &r, &JtJ);
    }
    if (static_cast<int>(p.size()) < kRimSpokes / 4) break;
    int widest_gap = 0;
    for (size_t i = 0; i < spoke.size(); ++i) {
      const int next = i + 1 < spoke.size() ? spoke[i + 1] : spoke[0] + kRimSpokes;
      widest_gap = std::max(widest_gap, next - spoke[i]);
    }
    if (widest_gap > kRimSpokes / 2) break;
    if (std::abs(r - radius_px) > 0.35 * radius_px || (cc - uv0).norm() > 0.5 * radius_px) break;
    // 3. The centre's standard error from the residuals' scatter.
    double ss = 0.0;
    for (double e : res) ss += e * e;
    const double s2 = std::max(ss / std::max<double>(1.0, res.size() - 3.0), 0.01);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(
        Eigen::Matrix3d(JtJ.inverse()).topLeftCorner<2, 2>());
    fit.centre = cc;
    fit.radius_px = r;
    fit.rms_px = std::sqrt(ss / res.size());
    fit.sigma_px = std::sqrt(s2 * std::max(eig.eigenvalues().maxCoeff(), 0.0));
    fit.spokes = static_cast<int>(p.size());
    ok = true;
    const double moved = (cc - c).norm();
    c = cc;
    if (moved < 0.1) break;
  }
  if (!ok) return false;
  *out = fit;
  return true;
}

}  // namespace vdock
