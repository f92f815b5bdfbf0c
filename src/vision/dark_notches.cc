#include "vision/dark_notches.h"

#include <algorithm>
#include <cmath>

namespace vdock {

std::vector<DarkNotch> findDarkNotches(const std::vector<double>& profile, int count,
                                       int half_width, double min_depth,
                                       double min_relative_depth) {
  std::vector<DarkNotch> out;
  const int n = static_cast<int>(profile.size());
  if (n == 0) return out;
  std::vector<double> sorted;
  for (double v : profile)
    if (!std::isnan(v)) sorted.push_back(v);
  if (sorted.size() < profile.size() / 4) return out;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  auto wrap = [n](int k) { return ((k % n) + n) % n; };
  std::vector<bool> used(n, false);
  // Unknown samples (off the image) are never a notch, nor next to one: a slot half
  // out of view would have a biased centre.
  for (int k = 0; k < n; ++k)
    if (std::isnan(profile[k]))
      for (int j = -3 * half_width; j <= 3 * half_width; ++j) used[wrap(k + j)] = true;
  for (int s = 0; s < count; ++s) {
    int idx = -1;
    for (int k = 0; k < n; ++k)
      if (!used[k] && (idx < 0 || profile[k] < profile[idx])) idx = k;
    if (idx < 0) break;
    const double depth = median - profile[idx];
    if (depth < std::max(min_depth, min_relative_depth * median)) break;
    const double level = median - 0.5 * depth;
    double sw = 0, swj = 0;
    for (int j = -3 * half_width; j <= 3 * half_width; ++j) {
      const double value = profile[wrap(idx + j)];
      const double w = std::isnan(value) ? 0.0 : std::max(0.0, level - value);
      sw += w;
      swj += w * j;
    }
    for (int j = -4 * half_width; j <= 4 * half_width; ++j) used[wrap(idx + j)] = true;
    double centre = idx + (sw > 0 ? swj / sw : 0.0);
    centre = std::fmod(centre + n, static_cast<double>(n));
    out.push_back({centre, depth / std::max(1e-9, median)});
  }
  return out;
}

}  // namespace vdock
