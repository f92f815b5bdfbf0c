#include "vision/slot_pattern.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace vdock {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Window mean minus flank mean -> flank minus window (dark notch > 0); NaN when any
// sample used is unknown.
std::vector<double> notchResponse(const std::vector<double>& p, int w) {
  const int n = static_cast<int>(p.size());
  auto at = [&](int k) { return p[((k % n) + n) % n]; };
  std::vector<double> r(n);
  for (int k = 0; k < n; ++k) {
    double win = 0, flank = 0;
    int nf = 0;
    bool unknown = false;
    for (int j = -w; j <= w; ++j) {
      const double v = at(k + j);
      unknown |= std::isnan(v);
      win += v;
    }
    for (int j = 2 * w; j <= 3 * w; ++j) {
      const double a = at(k - j), b = at(k + j);
      unknown |= std::isnan(a) || std::isnan(b);
      flank += a + b;
      nf += 2;
    }
    r[k] = unknown ? std::numeric_limits<double>::quiet_NaN() : flank / nf - win / (2 * w + 1);
  }
  return r;
}

}  // namespace

std::string SlotPatternOptions::validate() const {
  if (!(min_significance > 0)) return "min_significance: expected > 0";
  if (!(max_ambiguity > 0 && max_ambiguity <= 1)) return "max_ambiguity: expected in (0, 1]";
  return "";
}

SlotPattern findSlotPattern(const std::vector<double>& profile,
                            const std::vector<double>& slot_angles_rad, int half_width,
                            const SlotPatternOptions& o) {
  SlotPattern out;
  const int n = static_cast<int>(profile.size());
  const int m = static_cast<int>(slot_angles_rad.size());
  const int w = std::max(1, half_width);
  if (m == 0 || n < 12 * w) {
    out.reason = "profile too short for the slot width";
    return out;
  }
  std::vector<double> known_values, steps;
  for (int k = 0; k < n; ++k) {
    if (!std::isnan(profile[k])) known_values.push_back(profile[k]);
    const double d = profile[(k + 1) % n] - profile[k];
    if (!std::isnan(d)) steps.push_back(std::fabs(d));
  }
  if (known_values.size() < profile.size() / 2) {
    out.reason = "less than half the rim in the image";
    return out;
  }
  const double level = median(known_values);
  // Sample noise from the median absolute step (1.4826 MAD of a difference of two).
  const double sigma = std::max(1e-6, 1.4826 * median(steps) / std::sqrt(2.0));
  const double response_sigma = sigma * std::sqrt(1.0 / (2 * w + 1) + 1.0 / (2 * (w + 1)));
  const std::vector<double> r = notchResponse(profile, w);

  std::vector<int> offset(m);
  for (int j = 0; j < m; ++j)
    offset[j] = static_cast<int>(std::lround(slot_angles_rad[j] / kTwoPi * n));
  auto score = [&](int k0, int s, int* unknown, double* weakest) {
    double sum = 0;
    *unknown = 0;
    *weakest = 1e300;
    for (int j = 0; j < m; ++j) {
      const double v = r[((k0 + offset[j]) % n + n) % n];
      if (std::isnan(v)) {
        ++*unknown;
      } else {
        sum += s * v;
        *weakest = std::min(*weakest, s * v);
      }
    }
    return sum;
  };
  auto allowed = [&](int k0) {
    if (o.max_turn_from_hint_rad < 0) return true;
    const double turn = kTwoPi * k0 / n;
    return std::fabs(std::remainder(turn - o.hint_turn_rad, kTwoPi)) <= o.max_turn_from_hint_rad;
  };
  int best_k = -1, best_s = 0;
  double best = -1e300;
  std::vector<double> scores[2], weakest[2];
  for (int si = 0; si < 2; ++si) {
    const int s = si == 0 ? 1 : -1;
    scores[si].assign(n, -1e300);
    weakest[si].assign(n, -1e300);
    for (int k0 = 0; k0 < n; ++k0) {
      if (!allowed(k0)) continue;
      int unknown = 0;
      const double v = score(k0, s, &unknown, &weakest[si][k0]);
      if (unknown > (m >= 3 ? 1 : 0)) continue;
      scores[si][k0] = v / (m - unknown);
      if (scores[si][k0] > best) best = scores[si][k0], best_k = k0, best_s = s;
    }
  }
  if (best_k < 0 || best <= 0) {
    out.reason = "no notch pattern of the model's slots";
    return out;
  }
  // The pattern maps onto itself under some turns (three slots at 120 deg): those
  // turns are the same answer, not a rival.
  // Rivals by their weakest slot: a turn that puts one slot on one notch is no rival.
  const int best_si = best_s == 1 ? 0 : 1;
  const double best_weakest = std::max(1e-12, weakest[best_si][best_k]);
  double second = 0;
  for (int si = 0; si < 2; ++si)
    for (int k0 = 0; k0 < n; ++k0) {
      if (scores[si][k0] == -1e300 || weakest[si][k0] <= second) continue;
      bool same = false;
      for (int j = 0; j < m && !same; ++j) {
        const int d = ((k0 - best_k - (offset[j] - offset[0])) % n + n) % n;
        same = std::min(d, n - d) <= 4 * w;
      }
      if (!same) second = weakest[si][k0];
    }

  out.polarity = best_s;
  out.angle_rad.resize(m);
  out.known.assign(m, false);
  double sx = 0, sy = 0, sum_response = 0, min_response = 1e300;
  int known = 0;
  std::vector<double> diffs;
  for (int j = 0; j < m; ++j) {
    const int centre = best_k + offset[j];
    double peak = centre;
    double peak_value = -1e300;
    int peak_k = centre;
    for (int d = -w; d <= w; ++d) {
      const double v = best_s * r[((centre + d) % n + n) % n];
      if (!std::isnan(v) && v > peak_value) peak_value = v, peak_k = centre + d;
    }
    if (peak_value > -1e300) {
      const double a = best_s * r[((peak_k - 1) % n + n) % n];
      const double c = best_s * r[((peak_k + 1) % n + n) % n];
      const double den = a - 2 * peak_value + c;
      peak = peak_k;
      if (!std::isnan(a) && !std::isnan(c) && den < 0)
        peak += std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
      out.known[j] = true;
      ++known;
      sum_response += peak_value;
      min_response = std::min(min_response, peak_value);
      const double diff = std::remainder(kTwoPi * peak / n - slot_angles_rad[j], kTwoPi);
      diffs.push_back(diff);
      sx += std::cos(diff);
      sy += std::sin(diff);
    }
    out.angle_rad[j] = std::fmod(kTwoPi * peak / n + 2 * kTwoPi, kTwoPi);
  }
  out.turn_rad = std::fmod(std::atan2(sy, sx) + kTwoPi, kTwoPi);
  double ss = 0;
  for (const double d : diffs) ss += std::pow(std::remainder(d - out.turn_rad, kTwoPi), 2);
  out.residual_rad = known > 0 ? std::sqrt(ss / known) : 0;
  // Unknown slots sit on the pattern.
  for (int j = 0; j < m; ++j)
    if (!out.known[j])
      out.angle_rad[j] = std::fmod(slot_angles_rad[j] + out.turn_rad + 2 * kTwoPi, kTwoPi);
  const double mean_response = known > 0 ? sum_response / known : 0;
  out.significance = mean_response / response_sigma;
  out.ambiguity = std::min(1.0, second / best_weakest);
  out.contrast = mean_response / std::max(1e-9, std::fabs(level));
  const double window_rad = kTwoPi * w / n;
  out.turn_sigma_rad = std::sqrt(
      (ss / std::max(1, known) + std::pow(window_rad / out.significance, 2)) / std::max(1, known) +
      std::pow(kTwoPi / n, 2) / 12);
  if (min_response <= 0)
    out.reason = "a slot of the pattern shows no notch";
  else if (out.significance < o.min_significance)
    out.reason = "slot notches too faint (" + std::to_string(out.significance) + " sigma)";
  else if (out.ambiguity > o.max_ambiguity)
    out.reason = "slot pattern ambiguous (second best " + std::to_string(out.ambiguity) + ")";
  out.found = out.reason.empty();
  return out;
}

}  // namespace vdock
