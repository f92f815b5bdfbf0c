#include "vision/slot_pattern.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

constexpr double kPi = std::numbers::pi;

// A rim profile of n samples at level 120 with noise, and a notch of depth `step`
// (negative: brighter) and half width w samples at each slot angle + turn.
std::vector<double> profileWithSlots(int n, const std::vector<double>& slots_rad, double turn_rad,
                                     double step, int w, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::vector<double> p(n);
  for (int k = 0; k < n; ++k) {
    p[k] = 120 + noise(rng);
    for (const double a : slots_rad) {
      const double d = std::remainder(2 * kPi * k / n - a - turn_rad, 2 * kPi) * n / (2 * kPi);
      if (std::fabs(d) <= w) p[k] -= step;
    }
  }
  return p;
}

const std::vector<double> kThreeSlots = {0.0, 2 * kPi / 3, 4 * kPi / 3};

TEST(SlotPattern, FindsDarkNotchesAndTheirTurn) {
  const auto p = profileWithSlots(720, kThreeSlots, 0.5, 40.0, 6, testing::seedFromTestName());
  const SlotPattern s = findSlotPattern(p, kThreeSlots, 6);
  ASSERT_TRUE(s.found) << s.reason;
  EXPECT_EQ(s.polarity, 1);
  // Modulo the pattern's 120 degree symmetry.
  EXPECT_NEAR(std::remainder(s.turn_rad - 0.5, 2 * kPi / 3), 0.0, 0.01);
  EXPECT_LT(s.ambiguity, 0.3);
  EXPECT_GT(s.turn_sigma_rad, 0.0);
  EXPECT_LT(s.turn_sigma_rad, 0.01);
}

TEST(SlotPattern, FindsBrightNotchesAsWellAsDarkOnes) {
  const auto p = profileWithSlots(720, kThreeSlots, 1.1, -40.0, 6, testing::seedFromTestName());
  const SlotPattern s = findSlotPattern(p, kThreeSlots, 6);
  ASSERT_TRUE(s.found) << s.reason;
  EXPECT_EQ(s.polarity, -1);
  EXPECT_NEAR(std::remainder(s.turn_rad - 1.1, 2 * kPi / 3), 0.0, 0.01);
}

TEST(SlotPattern, UnequalSlotsFixTheTurnWithoutSymmetry) {
  const std::vector<double> slots = {0.0, 0.9, 2.5};
  const auto p = profileWithSlots(720, slots, 2.0, 30.0, 6, testing::seedFromTestName());
  const SlotPattern s = findSlotPattern(p, slots, 6);
  ASSERT_TRUE(s.found) << s.reason;
  EXPECT_NEAR(std::remainder(s.turn_rad - 2.0, 2 * kPi), 0.0, 0.01);
}

TEST(SlotPattern, ReportsNothingOnARimWithoutSlots) {
  const auto p = profileWithSlots(720, {}, 0.0, 0.0, 6, testing::seedFromTestName());
  const SlotPattern s = findSlotPattern(p, kThreeSlots, 6);
  EXPECT_FALSE(s.found);
  EXPECT_FALSE(s.reason.empty());
}

TEST(SlotPattern, ANotchOffThePatternMakesItAmbiguousNotFound) {
  // Two equally deep rival patterns, turned 60 degrees apart.
  auto p = profileWithSlots(720, kThreeSlots, 0.0, 40.0, 6, testing::seedFromTestName());
  const auto q = profileWithSlots(720, kThreeSlots, kPi / 3, 40.0, 6, 7);
  for (size_t k = 0; k < p.size(); ++k) p[k] += q[k] - 120;
  const SlotPattern s = findSlotPattern(p, kThreeSlots, 6);
  EXPECT_FALSE(s.found);
  EXPECT_GT(s.ambiguity, 0.9);
}

}  // namespace
}  // namespace vdock
