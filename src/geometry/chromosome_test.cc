#include "geometry/chromosome.h"

#include <random>

#include <gtest/gtest.h>

#include "core/testing.h"
#include "geometry/se3.h"

namespace vdock {
namespace {

TEST(Chromosome, EncodeDecodeRoundTripsToGridResolution) {
  std::mt19937_64 rng(testing::seedFromTestName());
  const GeneCoding coding(SearchBox{});
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p =
        coding.box().min_mm + (coding.box().max_mm - coding.box().min_mm)
                                  .cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    // Rotations up to 120 deg (eta >= 0.5): near eta = 0 the coding itself loses
    // resolution (d eta = -eps . d eps / eta), a property of the seeds' coding.
    Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
    if (std::abs(q.w()) < 0.5) continue;
    const Eigen::Isometry3d T = makePose(q, p);
    Eigen::Isometry3d back;
    ASSERT_TRUE(coding.decode(coding.encode(T), &back));
    EXPECT_LE((back.translation() - p).cwiseAbs().maxCoeff(),
              0.5 * coding.positionStep().maxCoeff() + 1e-9);
    // eps has step 2/4095; the rotation angle error is about twice that per axis.
    EXPECT_LT(rotationAngleBetween(T, back), 0.004);
  }
}

TEST(Chromosome, DecodeRejectsEpsilonOutsideUnitBall) {
  const GeneCoding coding(SearchBox{});
  Gene g;
  g.field = {0, 0, 0, kFieldMax, kFieldMax, kFieldMax};  // eps = (1, 1, 1)
  Eigen::Isometry3d T;
  EXPECT_FALSE(coding.decode(g, &T));
  g.field[3] = g.field[4] = g.field[5] = kFieldMax / 2;
  EXPECT_TRUE(coding.decode(g, &T));
  EXPECT_TRUE(isValidPose(T, 1e-9));
}

TEST(Chromosome, BitZeroIsMostSignificantBitOfX) {
  Gene g;
  flipGeneBit(&g, 0);
  EXPECT_EQ(g.field[0], 1u << 11);
  flipGeneBit(&g, 71);
  EXPECT_EQ(g.field[5], 1u);
  EXPECT_TRUE(geneBit(g, 0));
  EXPECT_TRUE(geneBit(g, 71));
  EXPECT_FALSE(geneBit(g, 1));
}

TEST(Chromosome, TwoPointCrossoverTakesExactlyTheMiddleBitsFromB) {
  std::mt19937_64 rng(testing::seedFromTestName());
  std::uniform_int_distribution<int> f(0, kFieldMax), cut(0, kGeneBits);
  for (int trial = 0; trial < 200; ++trial) {
    Gene a, b;
    for (int i = 0; i < kGeneFields; ++i) {
      a.field[i] = static_cast<uint16_t>(f(rng));
      b.field[i] = static_cast<uint16_t>(f(rng));
    }
    int c1 = cut(rng), c2 = cut(rng);
    if (c1 > c2) std::swap(c1, c2);
    const Gene child = twoPointCrossover(a, b, c1, c2);
    for (int bit = 0; bit < kGeneBits; ++bit)
      ASSERT_EQ(geneBit(child, bit), (bit >= c1 && bit < c2) ? geneBit(b, bit) : geneBit(a, bit))
          << "bit " << bit << " cuts " << c1 << "," << c2;
  }
}

TEST(Chromosome, SearchBoxValidity) {
  SearchBox box;
  EXPECT_TRUE(box.isValid());
  box.max_mm.x() = box.min_mm.x();
  EXPECT_FALSE(box.isValid());
}

}  // namespace
}  // namespace vdock
