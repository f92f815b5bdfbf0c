#include "vehicle/thruster_curve.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vdock {
namespace {

TEST(ThrusterCurve, NeutralAndDeadbandGiveNoThrust) {
  const ThrusterCurve c = t200Curve();
  EXPECT_EQ(c.thrustN(2.5), 0.0);
  EXPECT_EQ(c.thrustN(2.5 + 0.099), 0.0);
  EXPECT_EQ(c.thrustN(2.5 - 0.099), 0.0);
  EXPECT_GT(c.thrustN(2.5 + 0.11), 0.0);
  EXPECT_LT(c.thrustN(2.5 - 0.11), 0.0);
}

TEST(ThrusterCurve, FullScaleIsT200ThrustAt16VAndSaturatesBeyond) {
  const ThrusterCurve c = t200Curve(16.0);
  EXPECT_NEAR(c.thrustN(5.0), 50.0, 1e-12);
  EXPECT_NEAR(c.thrustN(0.0), -40.0, 1e-12);
  EXPECT_NEAR(c.thrustN(7.0), 50.0, 1e-12);
  EXPECT_NEAR(c.thrustN(-3.0), -40.0, 1e-12);
}

TEST(ThrusterCurve, LinearBeyondDeadband) {
  const ThrusterCurve c = t200Curve();
  // Halfway between deadband edge and full scale gives half thrust.
  const double v = 2.5 + 0.1 + 0.5 * (2.5 - 0.1);
  EXPECT_NEAR(c.thrustN(v), 25.0, 1e-9);
  // Monotone over the whole range.
  double previous = c.thrustN(0.0);
  for (double x = 0.01; x <= 5.0; x += 0.01) {
    const double t = c.thrustN(x);
    EXPECT_GE(t, previous);
    previous = t;
  }
}

TEST(ThrusterCurve, LowerSupplyGivesLessThrust) {
  EXPECT_NEAR(t200Curve(12.0).thrustN(5.0), 50.0 * std::pow(0.75, 1.2), 1e-9);
  EXPECT_LT(t200Curve(14.8).thrustN(5.0), 50.0);
}

TEST(ThrusterCurve, RejectsDeadbandWiderThanHalfRange) {
  ThrusterCurve c;
  EXPECT_TRUE(c.isValid());
  c.deadband_v = 2.5;
  EXPECT_FALSE(c.isValid());
  c = ThrusterCurve{};
  c.neutral_v = 6.0;
  EXPECT_FALSE(c.isValid());
}

}  // namespace
}  // namespace vdock
