#pragma once
// The RM-GA chromosome of seeds 000/002: 72 bits, 12 each for the marker position
// x, y, z in the left camera frame (inside a search box) and the vector part
// (eps1, eps2, eps3) of a unit quaternion, with eta = sqrt(1 - |eps|^2) >= 0.
//
// Bit 0 is the most significant bit of field 0 (x); bit 71 the least significant of
// field 5 (eps3). Crossover and mutation work on this bit string.

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdock {

inline constexpr int kBitsPerField = 12;
inline constexpr int kGeneFields = 6;
inline constexpr int kGeneBits = kBitsPerField * kGeneFields;
inline constexpr uint16_t kFieldMax = (1u << kBitsPerField) - 1;  // 4095

struct Gene {
  std::array<uint16_t, kGeneFields> field{};  // each in [0, 4095]
  bool operator==(const Gene&) const = default;
};

// Axis-aligned box of marker positions (mm, left camera frame) the GA searches.
struct SearchBox {
  Eigen::Vector3d min_mm{-700.0, -550.0, 250.0};
  Eigen::Vector3d max_mm{700.0, 550.0, 1100.0};
  bool isValid() const;  // finite, and max > min on every axis
};

class GeneCoding {
 public:
  explicit GeneCoding(const SearchBox& box);

  const SearchBox& box() const { return box_; }

  // Decodes to T_left_marker; returns false (pose untouched) when |eps| > 1.
  bool decode(const Gene& gene, Eigen::Isometry3d* T_left_marker) const;
  Eigen::Vector3d decodePosition(const Gene& gene) const;
  // Vector part of the quaternion; |eps| may exceed 1 (an invalid gene).
  Eigen::Vector3d decodeEpsilon(const Gene& gene) const;

  // Nearest gene to a pose (position clamped to the box, quaternion taken with eta >= 0).
  Gene encode(const Eigen::Isometry3d& T_left_marker) const;

  // Grid step of each position axis (mm).
  Eigen::Vector3d positionStep() const { return step_; }

 private:
  SearchBox box_;
  Eigen::Vector3d step_;
};

bool geneBit(const Gene& gene, int bit);
void flipGeneBit(Gene* gene, int bit);

// Two-point crossover: child takes bits [cut_a, cut_b) from `b` and the rest from `a`.
// Requires 0 <= cut_a <= cut_b <= kGeneBits.
Gene twoPointCrossover(const Gene& a, const Gene& b, int cut_a, int cut_b);

}  // namespace vdock
