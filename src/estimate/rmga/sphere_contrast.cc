#include "estimate/rmga/sphere_contrast.h"

#include <algorithm>
#include <cmath>

#include "estimate/rmga/linear_light.h"
#include "vision/label_map.h"

namespace vdock {

double contrastColourMembership(const ColorClass& cls, const Eigen::Vector3d& d) {
  const double mx = d.maxCoeff(), mn = d.minCoeff();
  if (mx <= 0.0 || mx - mn < cls.min_saturation * std::max(mx, -mn)) return 0.0;
  const double k = 255.0 / (mx - mn);  // grey removed, full saturation and value
  return ColorClassifier::membership(cls, k * (d[2] - mn), k * (d[1] - mn), k * (d[0] - mn));
}

Eigen::Vector3d classColourDirection(const ColorClass& cls) {
  // HSV to RGB at S = V = 1.
  const double h = std::fmod(std::fmod(cls.hue_deg, 360.0) + 360.0, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h) % 6) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  return Eigen::Vector3d(b, g, r).normalized();
}

namespace {

constexpr int kClipLevel = 250;                 // a channel at or above it is clipped
constexpr double kOuter0 = 2.2, kOuter1 = 2.8;  // background ring of a clipped sphere, radii
constexpr double kHaloSigmas = 5.0;             // significance a halo needs to give a colour

// Mean linear colour of the pixels between radii r0 and r1 of uv on a grid of `step`;
// false when fewer than half of them are in the image.
bool ringMean(const cv::Mat& bgr, const Eigen::Vector2d& uv, double r0, double r1, int step,
              Eigen::Vector3d* mean, int* samples) {
  const auto& lin = srgbToLinearTable();
  const int reach = static_cast<int>(std::ceil(r1));
  const int cx = static_cast<int>(std::lround(uv.x())), cy = static_cast<int>(std::lround(uv.y()));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0, n_all = 0;
  for (int dy = -reach; dy <= reach; dy += step)
    for (int dx = -reach; dx <= reach; dx += step) {
      const int x = cx + dx, y = cy + dy;
      const double ex = x - uv.x(), ey = y - uv.y(), d2 = ex * ex + ey * ey;
      if (d2 < r0 * r0 || d2 > r1 * r1) continue;
      ++n_all;
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const uint8_t* p = bgr.ptr<uint8_t>(y) + 3 * x;
      sum += Eigen::Vector3d(lin[p[0]], lin[p[1]], lin[p[2]]);
      ++n;
    }
  if (n < 4 || 2 * n < n_all) return false;
  *mean = sum / n;
  *samples = n;
  return true;
}

}  // namespace

bool measureSphereContrast(const cv::Mat& bgr, const Eigen::Vector2d& uv, double radius_px,
                           const ColorClass& cls, SphereContrast* out) {
  constexpr double kInside = 0.7, kRing0 = 1.3, kRing1 = 1.8;
  if (!(radius_px > 0.0)) return false;
  const auto& lin = srgbToLinearTable();
  const int step = std::max(1, static_cast<int>(radius_px / 10.0));
  const double r_in = kInside * radius_px, r0 = kRing0 * radius_px, r1 = kRing1 * radius_px;
  if (uv.x() - r_in < 0.0 || uv.y() - r_in < 0.0 || uv.x() + r_in > bgr.cols - 1.0 ||
      uv.y() + r_in > bgr.rows - 1.0)
    return false;
  Eigen::Vector3d sum_in = Eigen::Vector3d::Zero(), sum_ring = Eigen::Vector3d::Zero(),
                  sq_ring = Eigen::Vector3d::Zero();
  int n_in = 0, n_ring = 0, n_ring_all = 0, n_clipped = 0, n_hue_lost = 0;
  const int reach = static_cast<int>(std::ceil(r1));
  const int cx = static_cast<int>(std::lround(uv.x())), cy = static_cast<int>(std::lround(uv.y()));
  const double r_in2 = r_in * r_in, r02 = r0 * r0, r12 = r1 * r1;
  for (int dy = -reach; dy <= reach; dy += step) {
    const double ey = cy + dy - uv.y();
    for (int dx = -reach; dx <= reach; dx += step) {
      const int x = cx + dx, y = cy + dy;
      const double ex = x - uv.x();
      const double d2 = ex * ex + ey * ey;
      const bool inside = d2 <= r_in2, ring = d2 >= r02 && d2 <= r12;
      if (!inside && !ring) continue;
      n_ring_all += ring;
      if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
      const uint8_t* p = bgr.ptr<uint8_t>(y) + 3 * x;
      const Eigen::Vector3d c(lin[p[0]], lin[p[1]], lin[p[2]]);
      if (inside) {
        sum_in += c;
        ++n_in;
        const int clipped_channels =
            (p[0] >= kClipLevel) + (p[1] >= kClipLevel) + (p[2] >= kClipLevel);
        n_clipped += clipped_channels >= 1;
        n_hue_lost += clipped_channels >= 2;
      } else {
        sum_ring += c;
        sq_ring += c.cwiseProduct(c);
        ++n_ring;
      }
    }
  }
  if (n_in < 4 || n_ring < 4 || 2 * n_ring < n_ring_all) return false;
  const Eigen::Vector3d mean_ring = sum_ring / n_ring;
  const Eigen::Vector3d var_ring =
      (sq_ring / n_ring - mean_ring.cwiseProduct(mean_ring)).cwiseMax(0.0);
  const Eigen::Vector3d u = classColourDirection(cls);
  SphereContrast c;
  c.difference_bgr = sum_in / n_in - mean_ring;
  c.signal = c.difference_bgr.dot(u);
  c.noise = std::sqrt(u.cwiseProduct(u).dot(var_ring) * (1.0 / n_in + 1.0 / n_ring));
  const Eigen::Vector3d mean_in = sum_in / n_in;
  const double in_total = mean_in.sum(), ring_total = mean_ring.sum();
  if (in_total > 1e-6 && ring_total > 1e-6) {
    c.chromaticity_bgr = mean_in / in_total - mean_ring / ring_total;
    c.chroma_signal = c.chromaticity_bgr.dot(u);
    c.chroma_noise = c.noise / ring_total;
  }
  // A clipped inside may have lost its hue; its light's colour is then the halo's: the
  // ring over the background beyond it.
  c.clipped = 2 * n_clipped >= n_in;
  c.hue_lost = 2 * n_hue_lost >= n_in;
  Eigen::Vector3d outer;
  int n_outer = 0;
  if (c.clipped &&
      ringMean(bgr, uv, kOuter0 * radius_px, kOuter1 * radius_px, step, &outer, &n_outer)) {
    // Only a halo that stands out of the pixel noise (kHaloSigmas in its brightest
    // channel) carries a colour; clear water scatters too little to make one.
    const Eigen::Vector3d halo = mean_ring - outer;
    Eigen::Index k;
    const double peak = halo.maxCoeff(&k);
    if (peak > kHaloSigmas * std::sqrt(var_ring[k] * (1.0 / n_ring + 1.0 / n_outer))) {
      c.has_halo = true;
      c.halo_bgr = halo;
    }
  }
  c.evidence = c.difference_bgr;
  c.colour = c.hue_lost ? 0.0 : contrastColourMembership(cls, c.difference_bgr);
  if (c.has_halo) {
    const double from_halo = contrastColourMembership(cls, c.halo_bgr);
    if (from_halo > c.colour) c.colour = from_halo, c.evidence = c.halo_bgr;
  }
  c.inside_samples = n_in;
  c.ring_samples = n_ring;
  *out = c;
  return true;
}

bool locateSphereByContrast(const cv::Mat& bgr, const Eigen::Vector2d& uv0, double radius_px,
                            const ColorClass& cls, double reach_px, Eigen::Vector2d* uv,
                            SphereContrast* contrast) {
  const auto signalAt = [&](const Eigen::Vector2d& p, SphereContrast* c) {
    return measureSphereContrast(bgr, p, radius_px, cls, c);
  };
  // A grid of a third of the radius over the reach (its places within 0.24 radii of any
  // centre, inside the measure's plateau: a sharp disc keeps its inside and ring on their
  // sides up to 0.3 radii off, a blurred one falls slowly), then 3 x 3 neighbourhoods at
  // half the step down to 1 px: 50-65 places measured at 9-27 px radius (a grid of a fifth
  // of the radius: 90-110; docs/docking.md "Session 8").
  double step = std::max(1.0, radius_px / 3.0);
  bool any = false;
  Eigen::Vector2d best = uv0;
  SphereContrast best_c;
  const int n = static_cast<int>(std::floor(reach_px / step));
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      if (step * step * (i * i + j * j) > reach_px * reach_px) continue;
      const Eigen::Vector2d p = uv0 + step * Eigen::Vector2d(i, j);
      SphereContrast c;
      if (signalAt(p, &c) && (!any || c.signal > best_c.signal)) best = p, best_c = c, any = true;
    }
  if (!any) return false;
  while (step > 1.0) {
    step = std::max(1.0, 0.5 * step);
    const Eigen::Vector2d centre = best;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        SphereContrast c;
        const Eigen::Vector2d p = centre + step * Eigen::Vector2d(i, j);
        if ((i || j) && signalAt(p, &c) && c.signal > best_c.signal) best = p, best_c = c;
      }
  }
  Eigen::Vector2d refined = best;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[axis] = 1.0;
    SphereContrast lo, hi;
    if (!signalAt(best - e, &lo) || !signalAt(best + e, &hi)) continue;
    const double denom = lo.signal - 2.0 * best_c.signal + hi.signal;
    if (denom < 0.0) refined[axis] += std::clamp(0.5 * (lo.signal - hi.signal) / denom, -0.5, 0.5);
  }
  *uv = refined;
  *contrast = best_c;
  return true;
}

}  // namespace vdock
