#include "vision/connector_detector.h"
#include "vision/connector_detector_depth.h"

#include "vision/slot_pattern.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

namespace vdock {
namespace {

// An ellipse as cv::RotatedRect describes it, with the distances a fit needs.
struct Ellipse {
  Eigen::Vector2d c;
  double a = 0, b = 0;  // half axes along the rotated x and y
  double cs = 1, sn = 0;

  static Ellipse from(const cv::RotatedRect& r) {
    Ellipse e;
    e.c = {r.center.x, r.center.y};
    e.a = 0.5 * r.size.width;
    e.b = 0.5 * r.size.height;
    const double t = r.angle * std::numbers::pi / 180.0;
    e.cs = std::cos(t);
    e.sn = std::sin(t);
    return e;
  }
  Eigen::Vector2d local(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - c;
    return {cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y()};
  }
  // Sampson (first-order geometric) distance and the unit outward normal.
  double distance(const Eigen::Vector2d& p, Eigen::Vector2d* normal = nullptr) const {
    const Eigen::Vector2d q = local(p);
    const double f = q.x() * q.x() / (a * a) + q.y() * q.y() / (b * b) - 1.0;
    const double gx = 2 * q.x() / (a * a), gy = 2 * q.y() / (b * b);
    const double g = std::sqrt(gx * gx + gy * gy);
    if (normal && g > 0) *normal = Eigen::Vector2d(cs * gx - sn * gy, sn * gx + cs * gy) / g;
    return g > 0 ? std::fabs(f) / g : 1e9;
  }
  // distance(p) < tol without the square root (the RANSAC inner loop).
  bool within(const Eigen::Vector2d& p, double tol) const {
    const double dx = p.x() - c.x(), dy = p.y() - c.y();
    const double qx = cs * dx + sn * dy, qy = -sn * dx + cs * dy;
    const double ia = 1.0 / (a * a), ib = 1.0 / (b * b);
    const double f = qx * qx * ia + qy * qy * ib - 1.0;
    const double gx = 2 * qx * ia, gy = 2 * qy * ib;
    return f * f < tol * tol * (gx * gx + gy * gy);
  }
  double meanRadius() const { return std::sqrt(a * b); }
  // The point at eccentric anomaly t (radians from the a axis).
  Eigen::Vector2d at(double t) const {
    return c + a * Eigen::Vector2d(cs, sn) * std::cos(t) +
           b * Eigen::Vector2d(-sn, cs) * std::sin(t);
  }

  // The ellipse through five points (the conic's null vector), or false when the
  // conic through them is not an ellipse.
  static bool throughFive(const Eigen::Vector2d* p, Ellipse* out) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i = 0; i < 5; ++i) mean += p[i];
    mean /= 5;
    double scale = 0;
    for (int i = 0; i < 5; ++i) scale += (p[i] - mean).norm();
    scale = scale > 0 ? 5 / scale : 1;
    // Centred on the points' mean, which lies inside the curve, the conic cannot pass
    // through the origin, so F = 1 fixes its scale.
    Eigen::Matrix<double, 5, 5> M;
    for (int i = 0; i < 5; ++i) {
      const double x = (p[i].x() - mean.x()) * scale, y = (p[i].y() - mean.y()) * scale;
      M.row(i) << x * x, x * y, y * y, x, y;
    }
    const Eigen::PartialPivLU<Eigen::Matrix<double, 5, 5>> lu(M);
    const Eigen::Matrix<double, 5, 1> k = lu.solve(-Eigen::Matrix<double, 5, 1>::Ones());
    if (!k.allFinite()) return false;
    const double A = k(0), B = k(1), C = k(2), D = k(3), E = k(4), F = 1.0;
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) return false;
    const double x0 = (2 * C * D - B * E) / disc, y0 = (2 * A * E - B * D) / disc;
    const double F0 = A * x0 * x0 + B * x0 * y0 + C * y0 * y0 + D * x0 + E * y0 + F;
    const Eigen::Matrix2d Q = (Eigen::Matrix2d() << A, 0.5 * B, 0.5 * B, C).finished();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(Q);
    const double l0 = es.eigenvalues()(0), l1 = es.eigenvalues()(1);
    if (-F0 / l0 <= 0 || -F0 / l1 <= 0) return false;
    out->c = mean + Eigen::Vector2d(x0, y0) / scale;
    out->a = std::sqrt(-F0 / l0) / scale;
    out->b = std::sqrt(-F0 / l1) / scale;
    const Eigen::Vector2d v = es.eigenvectors().col(0);
    const double norm = v.norm();
    out->cs = v.x() / norm;
    out->sn = v.y() / norm;
    return std::isfinite(out->a) && std::isfinite(out->b);
  }
  double minorRadius() const { return std::min(a, b); }
  double majorRadius() const { return std::max(a, b); }
  double perimeter() const {
    const double h = (a - b) * (a - b) / ((a + b) * (a + b));
    return std::numbers::pi * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
  }
  // Distance along the ray from `origin` (inside) in direction `u` to the ellipse.
  double rayHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& u) const {
    const Eigen::Vector2d q = local(origin);
    const Eigen::Vector2d du(cs * u.x() + sn * u.y(), -sn * u.x() + cs * u.y());
    const double A = du.x() * du.x() / (a * a) + du.y() * du.y() / (b * b);
    const double B = 2 * (q.x() * du.x() / (a * a) + q.y() * du.y() / (b * b));
    const double C = q.x() * q.x() / (a * a) + q.y() * q.y() / (b * b) - 1;
    const double disc = std::max(0.0, B * B - 4 * A * C);
    return (-B + std::sqrt(disc)) / (2 * A);
  }
};

struct Candidate {
  cv::RotatedRect rect;
  Ellipse e;
  std::vector<Eigen::Vector2d> support;
  double coverage = 0;
};

bool plausible(const Ellipse& e, const ConnectorDetectorOptions& o, double min_scale) {
  const double a = e.majorRadius(), b = e.minorRadius();
  return b >= min_scale * o.min_rim_radius_px && a <= o.max_rim_radius_px && b > 0.5 * a;
}

bool plausible(const cv::RotatedRect& r, const ConnectorDetectorOptions& o, double min_scale) {
  const double a = 0.5 * std::max(r.size.width, r.size.height);
  const double b = 0.5 * std::min(r.size.width, r.size.height);
  return std::isfinite(a) && std::isfinite(b) && b >= min_scale * o.min_rim_radius_px &&
         a <= o.max_rim_radius_px && b > 0.5 * a;
}

// Edge pixels of `edges` within `tol` px of the ellipse.
std::vector<Eigen::Vector2d> gather(const cv::Mat& edges, const Ellipse& e, double tol) {
  std::vector<Eigen::Vector2d> out;
  const double r = std::max(e.a, e.b) + tol + 1;
  const int u0 = std::max(0, static_cast<int>(e.c.x() - r));
  const int u1 = std::min(edges.cols - 1, static_cast<int>(e.c.x() + r));
  const int v0 = std::max(0, static_cast<int>(e.c.y() - r));
  const int v1 = std::min(edges.rows - 1, static_cast<int>(e.c.y() + r));
  for (int v = v0; v <= v1; ++v) {
    const uint8_t* row = edges.ptr<uint8_t>(v);
    for (int u = u0; u <= u1; ++u)
      if (row[u] && e.within(Eigen::Vector2d(u, v), tol)) out.emplace_back(u, v);
  }
  return out;
}

cv::RotatedRect fit(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<cv::Point2f> cv_pts;
  cv_pts.reserve(pts.size());
  for (const auto& p : pts)
    cv_pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return cv::fitEllipseAMS(cv_pts);
}

bool refitCandidate(const cv::Mat& edges, Candidate* c, const ConnectorDetectorOptions& o) {
  std::vector<Eigen::Vector2d> previous;
  for (int round = 0; round < 4; ++round) {
    c->support = gather(edges, c->e, round == 0 ? 2.0 : round == 1 ? 1.5 : 1.0);
    if (c->support.size() < 20) return false;
    // The same support as the last round's: the same fit (already checked and taken).
    if (round > 0 && c->support == previous) continue;
    previous = c->support;
    c->rect = fit(c->support);
    if (!plausible(c->rect, o, 0.5)) return false;
    c->e = Ellipse::from(c->rect);
  }
  c->coverage = std::min(1.0, static_cast<double>(c->support.size()) / c->e.perimeter());
  return true;
}

float bilinear(const cv::Mat& img, double x, double y) {
  x = std::clamp(x, 0.0, img.cols - 1.001);
  y = std::clamp(y, 0.0, img.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

double meanInside(const cv::Mat& gray, const Ellipse& outer, const Ellipse* inner) {
  double sum = 0;
  int n = 0;
  const double r = std::max(outer.a, outer.b);
  for (int v = std::max(0, static_cast<int>(outer.c.y() - r));
       v <= std::min(gray.rows - 1, static_cast<int>(outer.c.y() + r)); v += 2)
    for (int u = std::max(0, static_cast<int>(outer.c.x() - r));
         u <= std::min(gray.cols - 1, static_cast<int>(outer.c.x() + r)); u += 2) {
      const Eigen::Vector2d p(u, v);
      const Eigen::Vector2d qo = outer.local(p);
      if (qo.x() * qo.x() / (outer.a * outer.a) + qo.y() * qo.y() / (outer.b * outer.b) > 1)
        continue;
      if (inner) {
        const Eigen::Vector2d qi = inner->local(p);
        if (qi.x() * qi.x() / (inner->a * inner->a) + qi.y() * qi.y() / (inner->b * inner->b) < 1)
          continue;
      }
      sum += gray.at<float>(v, u);
      ++n;
    }
  return n ? sum / n : 0;
}

// The unit directions (cos phi, sin phi) at phi = 2 pi k / rays, k = 0..rays-1; kept
// per thread for the last `rays` asked for.
const std::vector<Eigen::Vector2d>& rayDirections(int rays) {
  thread_local std::vector<Eigen::Vector2d> dirs;
  thread_local int count = -1;
  if (count != rays) {
    dirs.clear();
    for (int k = 0; k < rays; ++k) {
      const double phi = 2 * std::numbers::pi * k / rays;
      dirs.emplace_back(std::cos(phi), std::sin(phi));
    }
    count = rays;
  }
  return dirs;
}

// Along `rays` rays from `c`, the strongest grey-level step (either sign) between
// lo and hi times the ray's distance to `ref` scaled by `scale`; the first step of
// at least half the strongest is taken, so a rim edge wins over a silhouette
// further out. Sub-pixel by a parabola through the derivative peak.
std::vector<Eigen::Vector2d> radialEdges(const cv::Mat& gray, const Eigen::Vector2d& c,
                                         const Ellipse& ref, double scale, double lo, double hi,
                                         int rays) {
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> strength;
  std::vector<double> I, D;
  const std::vector<Eigen::Vector2d>& dirs = rayDirections(rays);
  for (int k = 0; k < rays; ++k) {
    const Eigen::Vector2d& u = dirs[static_cast<size_t>(k)];
    const double r = ref.rayHit(c, u) * scale;
    const double r0 = lo * r - 1.5, r1 = hi * r + 1.5, step = 0.5;
    const int m = static_cast<int>((r1 - r0) / step) + 1;
    if (m < 5) continue;
    I.resize(m);
    D.assign(m, 0.0);
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector2d p = c + (r0 + j * step) * u;
      I[j] = bilinear(gray, p.x(), p.y());
    }
    double dmax = 0;
    for (int j = 1; j + 1 < m; ++j) {
      D[j] = std::fabs(I[j + 1] - I[j - 1]);
      dmax = std::max(dmax, D[j]);
    }
    if (dmax <= 0) continue;
    int pick = -1;
    for (int j = 2; j + 2 < m; ++j)
      if (D[j] >= 0.5 * dmax && D[j] >= D[j - 1] && D[j] >= D[j + 1]) {
        pick = j;
        break;
      }
    if (pick < 0) continue;
    const double den = D[pick - 1] - 2 * D[pick] + D[pick + 1];
    const double off = den < 0 ? std::clamp(0.5 * (D[pick - 1] - D[pick + 1]) / den, -0.5, 0.5) : 0;
    pts.push_back(c + (r0 + (pick + off) * step) * u);
    strength.push_back(D[pick]);
  }
  // Rays through a slot find only a weak step; drop them.
  if (strength.empty()) return pts;
  std::vector<double> sorted = strength;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<Eigen::Vector2d> kept;
  for (size_t i = 0; i < pts.size(); ++i)
    if (strength[i] >= 0.4 * median) kept.push_back(pts[i]);
  return kept;
}

// RANSAC (five-point fits) then cv::fitEllipseAMS on the inliers, trimmed twice.
// `inliers` is the size of the final support.
bool fitRobustEllipse(const std::vector<Eigen::Vector2d>& pts, const ConnectorDetectorOptions& o,
                      std::mt19937_64& rng, Candidate* out, double* inliers) {
  if (pts.size() < 12) return false;
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  Ellipse best;
  size_t best_n = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    Eigen::Vector2d sample[5];
    for (int k = 0; k < 5; ++k) sample[k] = pts[pick(rng)];
    Ellipse e;
    if (!Ellipse::throughFive(sample, &e) || !plausible(e, o, 0.3)) continue;
    // Counted in blocks; stopped once the points left could not beat the best.
    size_t n = 0;
    for (size_t i = 0; i < pts.size();) {
      const size_t end = std::min(pts.size(), i + 64);
      for (; i < end; ++i) n += e.within(pts[i], 1.0);
      if (n + (pts.size() - i) <= best_n) break;
    }
    if (n > best_n) {
      best_n = n;
      best = e;
      if (best_n > 0.85 * pts.size()) break;
    }
  }
  if (best_n < 10) return false;
  Ellipse e = best;
  std::vector<Eigen::Vector2d> support, previous;
  for (double tol : {1.0, 0.7, 0.7}) {
    support.clear();
    for (const auto& p : pts)
      if (e.distance(p) < tol) support.push_back(p);
    if (support.size() < 10) return false;
    // The same support as the last round's: the same fit (already checked and taken).
    if (support == previous) continue;
    out->rect = fit(support);
    if (!plausible(out->rect, o, 0.3)) return false;
    e = Ellipse::from(out->rect);
    previous = support;
  }
  out->e = e;
  out->support = support;
  *inliers = static_cast<double>(support.size());
  return true;
}

// Step 4 from one seed of the bore's edge: the bore edge (searched twice, the second
// time from the first fit), then the rim's outer edge near r_bore / ratio, with the
// coverage, ratio and concentricity checks. Coverages are stored in the candidates.
bool rimAndBoreFromBoreSeed(const cv::Mat& gray, const Ellipse& seed, double ratio,
                            const ConnectorDetectorOptions& o, std::mt19937_64& rng,
                            Candidate* inner, Candidate* outer) {
  Candidate in, out;
  double cov_in = 0, cov_out = 0;
  if (!fitRobustEllipse(radialEdges(gray, seed.c, seed, 1.0, 0.8, 1.2, o.rays), o, rng, &in,
                        &cov_in))
    return false;
  const Ellipse first = in.e;
  if (!fitRobustEllipse(radialEdges(gray, first.c, first, 1.0, 0.9, 1.1, o.rays), o, rng, &in,
                        &cov_in))
    return false;
  const auto rim_pts = radialEdges(gray, in.e.c, in.e, 1.0 / ratio, 0.9, 1.12, o.rays);
  if (!fitRobustEllipse(rim_pts, o, rng, &out, &cov_out)) return false;
  cov_in /= o.rays;
  cov_out /= o.rays;
  if (cov_in < o.min_coverage || cov_out < o.min_coverage) return false;
  if (std::fabs(in.e.meanRadius() / out.e.meanRadius() - ratio) > o.ratio_tolerance) return false;
  if ((in.e.c - out.e.c).norm() > o.max_center_offset_px + 0.02 * out.e.meanRadius()) return false;
  in.coverage = cov_in;
  out.coverage = cov_out;
  *inner = std::move(in);
  *outer = std::move(out);
  return true;
}

// Step 5: the slots as the model's slot pattern (vision/slot_pattern.h, either
// polarity) in the grey profile round the rim between the two ellipses, sampled at
// the outer ellipse's eccentric angle t (p = c + s (a cos t e_a + b sin t e_b)), in
// which a tilted circle's angles stay the model's up to the view's perspective. With a
// hint (image angles of the model's slots, from a learned detector), only turns within
// a third of the slot spacing of the hinted one are searched. Slots not found: the
// best turn's slots, slots_found = false and a quarter of the score.
ConnectorDetection slotsBetween(const cv::Mat& gray, const Candidate& outer, const Candidate& inner,
                                const ConnectorModel& model, const ConnectorDetectorOptions& o,
                                const std::vector<double>* hint) {
  ConnectorDetection det;
  const Ellipse& e = outer.e;
  const Eigen::Vector2d c = e.c;
  const Eigen::Vector2d ea(e.cs, e.sn), eb(-e.sn, e.cs);
  auto atEccentric = [&](double t, double scale) {
    return Eigen::Vector2d(c + scale * (e.a * std::cos(t) * ea + e.b * std::sin(t) * eb));
  };
  auto eccentricOf = [&](double image_angle) {
    const Eigen::Vector2d u(std::cos(image_angle), std::sin(image_angle));
    return std::atan2(u.dot(eb) / e.b, u.dot(ea) / e.a);
  };
  const double ratio = model.boreRadiusMm() / model.outerRadiusMm();
  const int n = o.profile_samples;
  std::vector<double> profile(n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    double s = 0;
    for (double f : {0.3, 0.5, 0.7}) {
      const Eigen::Vector2d p = atEccentric(t, ratio + f * (1 - ratio));
      if (p.x() < 1 || p.y() < 1 || p.x() > gray.cols - 2 || p.y() > gray.rows - 2)
        s = std::numeric_limits<double>::quiet_NaN();
      else
        s += bilinear(gray, p.x(), p.y());
    }
    profile[k] = s / 3;
  }
  const double r_mid = 0.5 * (model.outerRadiusMm() + model.boreRadiusMm());
  const int half = std::max(2, static_cast<int>(std::ceil(0.5 * model.slot_width_mm / r_mid * n /
                                                          (2 * std::numbers::pi))));
  const size_t n_slots = model.slot_angles_deg.size();
  std::vector<double> slot_rad;
  for (const double a : model.slot_angles_deg) slot_rad.push_back(a * std::numbers::pi / 180.0);
  SlotPatternOptions po = o.slots;
  if (hint && hint->size() == n_slots) {
    double gap = 2 * std::numbers::pi;
    for (size_t i = 0; i + 1 < n_slots; ++i) gap = std::min(gap, slot_rad[i + 1] - slot_rad[i]);
    if (n_slots > 1) gap = std::min(gap, 2 * std::numbers::pi + slot_rad[0] - slot_rad.back());
    double sx = 0, sy = 0;
    for (size_t k = 0; k < n_slots; ++k) {
      const double d = eccentricOf((*hint)[k]) - slot_rad[k];
      sx += std::cos(d);
      sy += std::sin(d);
    }
    po.hint_turn_rad = std::atan2(sy, sx);
    po.max_turn_from_hint_rad = gap / 3;
  }
  const SlotPattern pattern = findSlotPattern(profile, slot_rad, half, po);
  if (pattern.polarity == 0) return det;  // no turn at all (the rim mostly off the image)

  std::vector<double> slots;
  for (const double t : pattern.angle_rad) {
    const Eigen::Vector2d d = atEccentric(t, 1.0) - c;
    slots.push_back(std::atan2(d.y(), d.x()));
  }
  std::sort(slots.begin(), slots.end());
  det.detected = true;
  det.slots_found = pattern.found;
  det.slot_polarity = pattern.polarity;
  det.rim_ellipse = outer.rect;
  det.bore_ellipse = inner.rect;
  det.center_px = c;
  for (const double phi : slots) {
    const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
    det.slot_px.push_back(c + outer.e.rayHit(c, u) * u);
    det.slot_inner_px.push_back(c + inner.e.rayHit(c, u) * u);
    det.slot_angle_rad.push_back(phi);
  }
  det.rim_edge_px = outer.support;
  det.bore_edge_px = inner.support;
  det.score = 0.5 * (std::min(1.0, outer.coverage) + std::min(1.0, inner.coverage)) *
              std::min(1.0, 2.0 * std::max(0.0, pattern.contrast)) * (pattern.found ? 1.0 : 0.25);
  return det;
}

}  // namespace

namespace {

// A rim/bore pair the depth can judge: true when it agrees (or cannot be judged).
using PairCheck = std::function<bool(const Candidate& outer, const Candidate& inner)>;

// Steps 1-5 of detectConnectorClassic; with `check`, step 4 skips the pairs it refuses
// and tries up to `max_seeds` bore seeds.
ConnectorDetection detectClassic(const cv::Mat& image, const ConnectorModel& model,
                                 const ConnectorDetectorOptions& o, const PairCheck* check,
                                 size_t max_seeds) {
  ConnectorDetection det;
  cv::Mat gray8;
  if (image.channels() == 3)
    cv::cvtColor(image, gray8, cv::COLOR_BGR2GRAY);
  else
    gray8 = image;
  cv::Mat blur8;
  cv::GaussianBlur(gray8, blur8, cv::Size(5, 5), 1.0);
  cv::Mat scratch;
  const double otsu = cv::threshold(blur8, scratch, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const double hi = std::clamp(otsu, 20.0, 200.0);
  cv::Mat edges;
  cv::Canny(blur8, edges, 0.5 * hi, hi, 3, true);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);

  // 2. Ellipse candidates.
  std::mt19937_64 rng(o.seed);
  std::vector<Candidate> candidates;
  const double min_len = 0.25 * 2 * std::numbers::pi * (0.5 * o.min_rim_radius_px);
  for (const auto& contour : contours) {
    if (contour.size() < std::max<size_t>(12, static_cast<size_t>(min_len))) continue;
    const cv::Rect box = cv::boundingRect(contour);
    if (std::max(box.width, box.height) < o.min_rim_radius_px ||
        std::min(box.width, box.height) > 2.2 * o.max_rim_radius_px)
      continue;
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(contour.size());
    for (const auto& p : contour) pts.emplace_back(p.x, p.y);
    // Samples are five points along a stretch of the chain, which mostly lies on one
    // curve even when the contour runs round the rim's outer and inner edges; after
    // each ellipse its inliers leave and the next is sought.
    std::vector<bool> taken(pts.size(), false);
    for (int round = 0; round < 3; ++round) {
      const size_t len = pts.size();
      std::uniform_int_distribution<size_t> pick(0, len - 1);
      Ellipse best;
      size_t best_inliers = 0;
      for (int it = 0; it < o.contour_ransac_iterations; ++it) {
        const size_t start = pick(rng);
        Eigen::Vector2d sample[5];
        // Stretches of a sixth, a quarter and a third of the chain in turn: short ones
        // stay on one curve, long ones condition the fit.
        const size_t span = std::max<size_t>(20, len / (6 - it % 3));
        for (int k = 0; k < 5; ++k) sample[k] = pts[(start + k * span / 4) % len];
        Ellipse e;
        if (!Ellipse::throughFive(sample, &e)) {
          // Five close points on a noisy arc often fit a hyperbola exactly; the
          // direct least-squares fit is constrained to ellipses.
          std::vector<cv::Point2f> cv_sample;
          for (const auto& q : sample)
            cv_sample.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
          e = Ellipse::from(cv::fitEllipseDirect(cv_sample));
          if (!std::isfinite(e.a) || !std::isfinite(e.b) || !std::isfinite(e.c.x())) continue;
        }
        if (!plausible(e, o, 0.5)) continue;
        size_t inliers = 0;
        for (size_t i = 0; i < len; ++i) inliers += !taken[i] && e.within(pts[i], 1.5);
        if (inliers > best_inliers) {
          best_inliers = inliers;
          best = e;
          if (best_inliers > len / 2) break;  // most of the chain: good enough for a seed
        }
      }
      if (best_inliers < 20 || best_inliers < 0.2 * best.perimeter()) break;
      for (size_t i = 0; i < len; ++i) taken[i] = taken[i] || best.within(pts[i], 1.5);
      // Skip a candidate already found from another contour.
      bool duplicate = false;
      for (const auto& c : candidates)
        duplicate |=
            (c.e.c - best.c).norm() < 1.5 && std::fabs(c.e.meanRadius() - best.meanRadius()) < 1.5;
      if (duplicate) continue;
      Candidate c;
      c.e = best;
      if (refitCandidate(edges, &c, o)) candidates.push_back(std::move(c));
    }
  }

  // 3. The bore: a candidate with an annulus of the model's ratio around it that
  // differs in grey level from its inside (a bright rim round a dark bore).
  cv::Mat gray;
  blur8.convertTo(gray, CV_32F);
  const double ratio = model.boreRadiusMm() / model.outerRadiusMm();
  struct Ranked {
    size_t index;
    double score;
  };
  std::vector<Ranked> bores;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Ellipse& e = candidates[i].e;
    if (e.meanRadius() < ratio * o.min_rim_radius_px) continue;
    Ellipse inside = e, ring_in = e, ring_out = e;
    inside.a *= 0.85, inside.b *= 0.85;
    ring_in.a *= 1.15, ring_in.b *= 1.15;
    ring_out.a *= 0.9 / ratio, ring_out.b *= 0.9 / ratio;
    const double contrast =
        std::fabs(meanInside(gray, ring_out, &ring_in) - meanInside(gray, inside, nullptr));
    if (contrast < o.min_rim_contrast) continue;
    bores.push_back({i, candidates[i].coverage * contrast});
  }
  std::sort(bores.begin(), bores.end(),
            [](const Ranked& a, const Ranked& b) { return a.score > b.score; });

  // 4. Sub-pixel edges along rays from the bore's centre: the bore edge near the
  // candidate, then the rim's outer edge near radius r_bore / ratio.
  Candidate outer, inner;
  double best_cov = 0;
  // Each seed is tried as the bore's edge and as the rim's outer edge.
  for (size_t attempt = 0; attempt < 2 * std::min<size_t>(max_seeds, bores.size()); ++attempt) {
    Candidate in, out;
    Ellipse seed = candidates[bores[attempt / 2].index].e;
    if (attempt % 2 == 1) {
      seed.a *= ratio;
      seed.b *= ratio;
    }
    if (!rimAndBoreFromBoreSeed(gray, seed, ratio, o, rng, &in, &out)) continue;
    if (check && !(*check)(out, in)) continue;
    if (in.coverage + out.coverage > best_cov) {
      best_cov = in.coverage + out.coverage;
      outer = out;
      inner = in;
    }
    if (in.coverage > 0.8 && out.coverage > 0.8) break;  // no other seed will do better
  }
  if (best_cov == 0) return det;
  return slotsBetween(gray, outer, inner, model, o, nullptr);
}

}  // namespace

ConnectorDetection detectConnectorClassic(const cv::Mat& image, const ConnectorModel& model,
                                          const ConnectorDetectorOptions& o) {
  return detectClassic(image, model, o, nullptr, 3);
}

ConnectorDetection detectConnectorClassicWithDepth(const cv::Mat& image, const cv::Mat& depth_mm,
                                                   const PinholeCamera& camera,
                                                   const ConnectorModel& model,
                                                   const ConnectorDetectorOptions& o,
                                                   const ConnectorDepthCheckOptions& d) {
  if (depth_mm.type() != CV_16UC1 || depth_mm.size() != image.size())
    throw std::invalid_argument(
        "detectConnectorClassicWithDepth: depth must be CV_16UC1 of the "
        "image's size");
  if (d.max_seeds < 1 || !(d.max_size_mismatch > 0))
    throw std::invalid_argument(
        "detectConnectorClassicWithDepth: max_seeds must be >= 1 and max_size_mismatch > 0");
  const PairCheck check = [&](const Candidate& outer, const Candidate& inner) {
    std::vector<double> z;
    for (int k = 0; k < 72; ++k) {
      const double t = k * 2 * std::numbers::pi / 72;
      const Eigen::Vector2d p = 0.5 * (outer.e.at(t) + inner.e.at(t));
      const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
      if (u < 0 || v < 0 || u >= depth_mm.cols || v >= depth_mm.rows) continue;
      const uint16_t mm = depth_mm.at<uint16_t>(v, u);
      if (mm > 0) z.push_back(mm);
    }
    if (z.size() < 12) return true;
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    const double expected = camera.fx() * model.outerRadiusMm() / z[z.size() / 2];
    return std::fabs(outer.e.majorRadius() / expected - 1.0) <= d.max_size_mismatch;
  };
  return detectClassic(image, model, o, &check, static_cast<size_t>(d.max_seeds));
}

ConnectorDetection refineConnectorDetection(const cv::Mat& image, const ConnectorModel& model,
                                            const cv::RotatedRect& rim_seed,
                                            const std::vector<double>& slot_angle_hint_rad,
                                            const ConnectorDetectorOptions& o) {
  const double ratio = model.boreRadiusMm() / model.outerRadiusMm();
  std::mt19937_64 rng(o.seed);
  const Ellipse full_rim = Ellipse::from(rim_seed);
  if (!std::isfinite(full_rim.a) || !std::isfinite(full_rim.b) || full_rim.a <= 0 ||
      full_rim.b <= 0 || !full_rim.c.allFinite())
    return {};
  // Only the part of the image the searches can reach (2.5 seed radii and a margin round
  // the seed's centre) is converted and blurred, with 4 more pixels so that the blur
  // inside it is the whole image's; the search runs in its coordinates.
  const cv::Rect frame(0, 0, image.cols, image.rows);
  const double reach = 2.5 * full_rim.majorRadius() + 10;
  const cv::Rect roi = cv::Rect(cvFloor(full_rim.c.x() - reach), cvFloor(full_rim.c.y() - reach),
                                cvCeil(2 * reach), cvCeil(2 * reach)) &
                       frame;
  if (roi.width < 8 || roi.height < 8) return {};
  const cv::Rect padded = cv::Rect(roi.x - 4, roi.y - 4, roi.width + 8, roi.height + 8) & frame;
  cv::Mat gray8;
  if (image.channels() == 3)
    cv::cvtColor(image(padded), gray8, cv::COLOR_BGR2GRAY);
  else
    gray8 = image(padded);
  cv::Mat blur8, gray;
  cv::GaussianBlur(gray8, blur8, cv::Size(5, 5), 1.0);
  blur8(roi - padded.tl()).convertTo(gray, CV_32F);
  const Eigen::Vector2d shift(roi.x, roi.y);
  Ellipse rim = full_rim;
  rim.c -= shift;
  Candidate outer, inner;
  double best_cov = 0;
  // The seed as the rim's outer edge, then (a seed that caught the bore) as the bore's.
  for (const double scale : {ratio, 1.0}) {
    Ellipse seed = rim;
    seed.a *= scale;
    seed.b *= scale;
    Candidate in, out;
    if (!rimAndBoreFromBoreSeed(gray, seed, ratio, o, rng, &in, &out)) continue;
    // The refined rim must stay near the seed: edges of the wrong object are refused.
    if ((out.e.c - rim.c).norm() > 0.5 * rim.meanRadius() ||
        std::fabs(out.e.meanRadius() / rim.meanRadius() - 1) > 0.35)
      continue;
    if (in.coverage + out.coverage > best_cov) {
      best_cov = in.coverage + out.coverage;
      outer = out;
      inner = in;
    }
    if (in.coverage > 0.8 && out.coverage > 0.8) break;
  }
  if (best_cov == 0) return {};
  ConnectorDetection d = slotsBetween(gray, outer, inner, model, o,
                                      slot_angle_hint_rad.empty() ? nullptr : &slot_angle_hint_rad);
  // Back to the image's coordinates (image angles are unchanged by the shift).
  const cv::Point2f s2(static_cast<float>(shift.x()), static_cast<float>(shift.y()));
  d.rim_ellipse.center += s2;
  d.bore_ellipse.center += s2;
  d.center_px += shift;
  for (auto* pts : {&d.slot_px, &d.slot_inner_px, &d.rim_edge_px, &d.bore_edge_px})
    for (auto& p : *pts) p += shift;
  return d;
}

void drawConnectorDetection(cv::Mat* bgr, const ConnectorDetection& d) {
  if (!d.detected) {
    cv::putText(*bgr, "no connector", cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.7,
                cv::Scalar(0, 0, 255), 2);
    return;
  }
  for (const auto& p : d.rim_edge_px)
    cv::circle(*bgr, cv::Point(cvRound(p.x()), cvRound(p.y())), 0, cv::Scalar(0, 255, 255), -1);
  for (const auto& p : d.bore_edge_px)
    cv::circle(*bgr, cv::Point(cvRound(p.x()), cvRound(p.y())), 0, cv::Scalar(255, 255, 0), -1);
  cv::ellipse(*bgr, d.rim_ellipse, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
  cv::ellipse(*bgr, d.bore_ellipse, cv::Scalar(0, 140, 255), 1, cv::LINE_AA);
  cv::drawMarker(*bgr, cv::Point(cvRound(d.center_px.x()), cvRound(d.center_px.y())),
                 cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 10, 1);
  for (size_t k = 0; k < d.slot_px.size(); ++k) {
    const cv::Point a(cvRound(d.slot_px[k].x()), cvRound(d.slot_px[k].y()));
    const cv::Point b(cvRound(d.slot_inner_px[k].x()), cvRound(d.slot_inner_px[k].y()));
    cv::line(*bgr, a, b, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
    cv::circle(*bgr, a, 3, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
    cv::putText(*bgr, std::to_string(k), a + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(255, 0, 255), 1);
  }
  char text[64];
  std::snprintf(text, sizeof text, "score %.2f", d.score);
  cv::putText(*bgr, text, cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 255, 0),
              1);
}

}  // namespace vdock
