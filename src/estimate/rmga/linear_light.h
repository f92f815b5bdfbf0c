#pragma once
// sRGB decoding (IEC 61966-2-1) of 8-bit codes to linear light 0..1, as one table shared
// by the rim fit and the pull-in (both measure the frame's light, not its codes).

#include <array>
#include <cmath>

namespace vdock {

inline const std::array<float, 256>& srgbToLinearTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double v = i / 255.0;
      t[i] = static_cast<float>(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
    }
    return t;
  }();
  return table;
}

}  // namespace vdock
