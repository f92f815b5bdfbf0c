#include "geometry/chromosome.h"

#include <algorithm>
#include <cmath>

namespace vdock {

namespace {
double fieldToUnit(uint16_t v) { return static_cast<double>(v) / kFieldMax; }
uint16_t unitToField(double u) {
  return static_cast<uint16_t>(std::lround(std::clamp(u, 0.0, 1.0) * kFieldMax));
}
}  // namespace

bool SearchBox::isValid() const {
  return min_mm.allFinite() && max_mm.allFinite() && (max_mm.array() > min_mm.array()).all();
}

GeneCoding::GeneCoding(const SearchBox& box) : box_(box) {
  step_ = (box.max_mm - box.min_mm) / kFieldMax;
}

Eigen::Vector3d GeneCoding::decodePosition(const Gene& g) const {
  return box_.min_mm + step_.cwiseProduct(Eigen::Vector3d(g.field[0], g.field[1], g.field[2]));
}

Eigen::Vector3d GeneCoding::decodeEpsilon(const Gene& g) const {
  return {2.0 * fieldToUnit(g.field[3]) - 1.0, 2.0 * fieldToUnit(g.field[4]) - 1.0,
          2.0 * fieldToUnit(g.field[5]) - 1.0};
}

bool GeneCoding::decode(const Gene& g, Eigen::Isometry3d* T) const {
  const Eigen::Vector3d eps = decodeEpsilon(g);
  const double n2 = eps.squaredNorm();
  if (n2 > 1.0) return false;
  const Eigen::Quaterniond q(std::sqrt(1.0 - n2), eps.x(), eps.y(), eps.z());
  T->setIdentity();
  T->linear() = q.toRotationMatrix();
  T->translation() = decodePosition(g);
  return true;
}

Gene GeneCoding::encode(const Eigen::Isometry3d& T) const {
  Gene g;
  const Eigen::Vector3d u =
      (T.translation() - box_.min_mm).cwiseQuotient(box_.max_mm - box_.min_mm);
  for (int i = 0; i < 3; ++i) g.field[i] = unitToField(u[i]);
  Eigen::Quaterniond q(Eigen::Matrix3d(T.linear()));
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d eps = q.vec();
  for (int i = 0; i < 3; ++i) g.field[3 + i] = unitToField((eps[i] + 1.0) / 2.0);
  // Rounding can push |eps| just over 1 near eta = 0; pull it back inside.
  while (decodeEpsilon(g).squaredNorm() > 1.0) {
    for (int i = 3; i < 6; ++i) {
      if (g.field[i] > kFieldMax / 2 + 1)
        --g.field[i];
      else if (g.field[i] < kFieldMax / 2)
        ++g.field[i];
    }
  }
  return g;
}

bool geneBit(const Gene& g, int bit) {
  const int f = bit / kBitsPerField;
  const int b = kBitsPerField - 1 - bit % kBitsPerField;
  return (g.field[f] >> b) & 1u;
}

void flipGeneBit(Gene* g, int bit) {
  const int f = bit / kBitsPerField;
  const int b = kBitsPerField - 1 - bit % kBitsPerField;
  g->field[f] ^= static_cast<uint16_t>(1u << b);
}

Gene twoPointCrossover(const Gene& a, const Gene& b, int cut_a, int cut_b) {
  Gene child = a;
  for (int f = 0; f < kGeneFields; ++f) {
    const int lo = f * kBitsPerField;
    const int hi = lo + kBitsPerField;
    const int s = std::max(lo, cut_a);
    const int e = std::min(hi, cut_b);
    if (s >= e) continue;
    // Bits [s, e) of the string are field bits (hi-e) .. (hi-s-1), counted from the LSB.
    const uint16_t mask = static_cast<uint16_t>(((1u << (e - s)) - 1u) << (hi - e));
    child.field[f] = static_cast<uint16_t>((a.field[f] & ~mask) | (b.field[f] & mask));
  }
  return child;
}

}  // namespace vdock
