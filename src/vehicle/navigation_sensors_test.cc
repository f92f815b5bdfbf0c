#include "vehicle/navigation_sensors.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

NavigationSensorsConfig bothOn() {
  NavigationSensorsConfig c;
  c.depth.enabled = true;
  c.heading.enabled = true;
  return c;
}

TEST(NavigationSensors, OffSensorsReportNothing) {
  NavigationSensors sensors(NavigationSensorsConfig{}, 1);
  EXPECT_FALSE(sensors.any());
  const NavigationReading r = sensors.read(vehicleStateAt({0, 0, 1000}, 0.3));
  EXPECT_FALSE(r.has_depth);
  EXPECT_FALSE(r.has_heading);
}

TEST(NavigationSensors, DepthIsTheTrueDepthPlusBiasNoiseAndQuantisation) {
  NavigationSensorsConfig c = bothOn();
  c.depth.bias_mm = 7;
  NavigationSensors sensors(c, testing::seedFromTestName());
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const NavigationReading r = sensors.read(vehicleStateAt({0, 0, 1234}, 0, k / 30.0));
    ASSERT_TRUE(r.has_depth);
    // Quantised to the 2 mm resolution.
    EXPECT_NEAR(std::remainder(r.depth_mm, c.depth.resolution_mm), 0.0, 1e-9);
    sum += r.depth_mm - 1234;
    sum2 += (r.depth_mm - 1234 - 7) * (r.depth_mm - 1234 - 7);
  }
  EXPECT_NEAR(sum / n, 7, 0.3);
  // 3 mm noise plus the quantisation's 2 / sqrt(12) mm.
  EXPECT_NEAR(std::sqrt(sum2 / n), std::hypot(3.0, 2.0 / std::sqrt(12.0)), 0.2);
}

TEST(NavigationSensors, HeadingDriftsAsARandomWalkAndIsSeeded) {
  NavigationSensorsConfig c = bothOn();
  c.heading.noise_rad = 0;
  c.heading.drift_rad_per_sqrt_s = 1.0 * M_PI / 180;
  // Over many independent 30 s runs the drift's spread grows as sqrt(t).
  double sum2 = 0;
  const int runs = 300;
  for (int i = 0; i < runs; ++i) {
    NavigationSensors sensors(c, testing::seedFromTestName() + i);
    NavigationReading r;
    for (int k = 0; k <= 900; ++k) r = sensors.read(vehicleStateAt({0, 0, 0}, 0.5, k / 30.0));
    sum2 += (r.heading - 0.5) * (r.heading - 0.5);
  }
  EXPECT_NEAR(std::sqrt(sum2 / runs) * 180 / M_PI, std::sqrt(30.0), 0.6);
  NavigationSensors a(c, 9), b(c, 9);
  for (int k = 0; k < 10; ++k) {
    VehicleState s = vehicleStateAt({0, 0, 500}, 0.1, k / 30.0);
    s.yaw_rate_radps = 0.2;
    const NavigationReading ra = a.read(s), rb = b.read(s);
    EXPECT_EQ(ra.heading, rb.heading);
    EXPECT_EQ(ra.depth_mm, rb.depth_mm);
    EXPECT_NEAR(ra.yaw_rate_radps, 0.2, 0.05);
  }
}

}  // namespace
}  // namespace vdock
