#pragma once
// Dark notches in a circular intensity profile (the connector's slots seen as dips in
// the grey level sampled round its rim).

#include <vector>

namespace vdock {

struct DarkNotch {
  double index = 0;     // fractional sample index of the notch centre, in [0, n)
  double contrast = 0;  // (median - minimum) / median of the profile
};

// Finds up to `count` notches, darkest first: each is the darkness-weighted centroid
// (weights = how far below the half-depth level each sample is) of the samples within
// 3 * half_width of a minimum; samples within 4 * half_width of a found notch are not
// searched again. A dip shallower than max(min_depth, min_relative_depth * median)
// stops the search, so fewer than `count` notches may come back. NaN samples are
// unknown (off the image): no notch is reported within 3 * half_width of one.
std::vector<DarkNotch> findDarkNotches(const std::vector<double>& profile, int count,
                                       int half_width, double min_depth = 6.0,
                                       double min_relative_depth = 0.2);

}  // namespace vdock
