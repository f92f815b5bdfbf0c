#include "vehicle/rov_dynamics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/testing.h"

namespace vdock {
namespace {

constexpr double kDt = 1.0 / 400.0;

RovConfig neutrallyBuoyant() {
  RovConfig config;
  config.body.water_density_kg_m3 =
      config.body.mass_kg / config.body.displaced_volume_m3;  // W == B
  return config;
}

// The voltage that makes the thruster curve give `thrust_n` forward.
double voltageForThrust(const ThrusterCurve& c, double thrust_n) {
  const double s = thrust_n / c.max_forward_thrust_n;
  return c.neutral_v + c.deadband_v + s * (c.max_v - c.neutral_v - c.deadband_v);
}

void run(RovDynamics& rov, const ThrusterVoltages& v, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < n; ++i) rov.step(v, kDt);
}

TEST(RovDynamics, DefaultMassesMatchTheBlueRov2HeavyModel) {
  const Eigen::Vector4d m = bluerov2Heavy().totalMass();
  EXPECT_NEAR(m[0], 19.86, 1e-9);
  EXPECT_NEAR(m[1], 20.62, 1e-9);
  EXPECT_NEAR(m[2], 32.18, 1e-9);
  EXPECT_NEAR(m[3], 0.592, 1e-9);
  // Fresh water: W - B = (13.5 - 13.4) * 9.81.
  EXPECT_NEAR(bluerov2Heavy().netWeightN(), 0.981, 1e-9);
}

TEST(RovDynamics, SurgeTerminalVelocitySolvesTheDampingEquation) {
  RovConfig config = neutrallyBuoyant();
  RovDynamics rov(config);
  const double thrust = 30.0;
  ThrusterVoltages v = neutralVoltages();
  v[kSurgeChannel] = voltageForThrust(config.thruster, thrust);
  EXPECT_NEAR(rov.generalizedForce(v)[0], thrust, 1e-9);
  run(rov, v, 10.0);
  // 141 u^2 + 13.7 u = 30
  const double expected = (-13.7 + std::sqrt(13.7 * 13.7 + 4 * 141 * thrust)) / (2 * 141);
  EXPECT_NEAR(rov.state().velocity_mps.x(), expected, 1e-6);
  EXPECT_NEAR(rov.state().velocity_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(rov.state().yaw_rate_radps, 0.0, 1e-12);
  // Straight ahead at yaw 0: world x grows, world y does not.
  EXPECT_GT(rov.state().p_world_m.x(), 0.8 * expected * 10.0 - 0.5);
  EXPECT_NEAR(rov.state().p_world_m.y(), 0.0, 1e-12);
}

TEST(RovDynamics, SwayWithoutThrustDecaysHyperbolically) {
  // Pure quadratic damping: m22 v' = -217 |v| v  ->  v(t) = v0 / (1 + 217 v0 t / m22).
  RovDynamics rov(neutrallyBuoyant());
  VehicleState s;
  s.velocity_mps = {0.0, 0.4, 0.0};
  rov.setState(s);
  run(rov, neutralVoltages(), 2.0);
  const double expected = 0.4 / (1.0 + 217.0 * 0.4 * 2.0 / 20.62);
  EXPECT_NEAR(rov.state().velocity_mps.y(), expected, 1e-6);
}

TEST(RovDynamics, HeaveWithoutThrustFollowsLinearQuadraticDecay) {
  // m w' = -(a + b w) w  ->  w(t) = a / ((a / w0 + b) e^{a t / m} - b).
  RovDynamics rov(neutrallyBuoyant());
  VehicleState s;
  s.velocity_mps = {0.0, 0.0, 0.3};
  rov.setState(s);
  run(rov, neutralVoltages(), 1.5);
  const double a = 33.0, b = 190.0, m = 32.18, w0 = 0.3, t = 1.5;
  const double expected = a / ((a / w0 + b) * std::exp(a * t / m) - b);
  EXPECT_NEAR(rov.state().velocity_mps.z(), expected, 1e-6);
}

TEST(RovDynamics, SurgeWithoutThrustDecaysAsTheClosedForm) {
  RovDynamics rov(neutrallyBuoyant());
  VehicleState s;
  s.velocity_mps = {0.5, 0.0, 0.0};
  rov.setState(s);
  run(rov, neutralVoltages(), 1.0);
  const double a = 13.7, b = 141.0, m = 19.86, w0 = 0.5, t = 1.0;
  EXPECT_NEAR(rov.state().velocity_mps.x(), a / ((a / w0 + b) * std::exp(a * t / m) - b), 1e-6);
}

TEST(RovDynamics, YawTerminalRateSolvesQuadraticDamping) {
  RovConfig config = neutrallyBuoyant();
  RovDynamics rov(config);
  ThrusterVoltages v = neutralVoltages();
  v[kYawChannel] = voltageForThrust(config.thruster, 10.0);  // 2 N m through the 0.2 m arm
  run(rov, v, 5.0);
  EXPECT_NEAR(rov.state().yaw_rate_radps, std::sqrt(2.0 / 1.5), 1e-6);
  EXPECT_NEAR(rov.state().velocity_mps.norm(), 0.0, 1e-12);
}

TEST(RovDynamics, NetWeightSinksAtTheHeaveTerminalVelocity) {
  RovDynamics rov(RovConfig{});
  run(rov, neutralVoltages(), 10.0);
  const double wb = bluerov2Heavy().netWeightN();
  const double expected = (-33.0 + std::sqrt(33.0 * 33.0 + 4 * 190.0 * wb)) / (2 * 190.0);
  EXPECT_NEAR(rov.state().velocity_mps.z(), expected, 1e-7);
  EXPECT_GT(rov.state().p_world_m.z(), 0.0);  // z is down
}

TEST(RovDynamics, WithoutThrustTheVehicleDriftsWithTheCurrent) {
  RovConfig config = neutrallyBuoyant();
  config.current_world_mps = {0.0, 0.1, 0.0};
  RovDynamics rov(config, vehicleStateAt({0, 0, 0}, M_PI / 2));
  run(rov, neutralVoltages(), 30.0);
  // Facing world +y, the current is pure surge in the body frame.
  EXPECT_NEAR(rov.state().velocity_mps.x(), 0.1, 1e-3);
  EXPECT_NEAR(rov.state().velocity_mps.y(), 0.0, 1e-6);
  EXPECT_NEAR(rov.state().p_world_m.x(), 0.0, 1e-6);
  EXPECT_GT(rov.state().p_world_m.y(), 2.0);
}

TEST(RovDynamics, SurgeAtYaw90MovesAlongWorldY) {
  RovConfig config = neutrallyBuoyant();
  RovDynamics rov(config, vehicleStateAt({1000, 2000, 500}, M_PI / 2));
  ThrusterVoltages v = neutralVoltages();
  v[kSurgeChannel] = 4.0;
  run(rov, v, 2.0);
  const Eigen::Isometry3d T = rov.state().T_world_vehicle();
  EXPECT_NEAR(T.translation().x(), 1000.0, 1e-6);
  EXPECT_GT(T.translation().y(), 2300.0);
  EXPECT_NEAR(T.translation().z(), 500.0, 1e-9);
}

TEST(RovDynamics, Rk4AtTheDefaultRateIsConverged) {
  // Halving the step changes a 3 s manoeuvre by far less than a millimetre.
  auto runAt = [](double dt) -> Eigen::Vector3d {
    RovDynamics rov(RovConfig{});
    ThrusterVoltages v{4.0, 3.2, 2.0, 1.5};
    const int n = static_cast<int>(std::lround(3.0 / dt));
    for (int i = 0; i < n; ++i) rov.step(v, dt);
    return rov.state().T_world_vehicle().translation();
  };
  EXPECT_LT((runAt(1.0 / 200.0) - runAt(1.0 / 400.0)).norm(), 0.01);
}

TEST(RovDynamics, ThrusterNoiseIsSeededAndReproducible) {
  auto runWith = [](uint64_t seed) -> Eigen::Vector3d {
    RovConfig config;
    config.thrust_noise_fraction = 0.1;
    config.seed = seed;
    RovDynamics rov(config);
    run(rov, {4.0, 3.0, 2.0, 3.5}, 2.0);
    return rov.state().T_world_vehicle().translation();
  };
  const uint64_t seed = testing::seedFromTestName();
  EXPECT_EQ(runWith(seed), runWith(seed));
  EXPECT_GT((runWith(seed) - runWith(seed + 1)).norm(), 1e-3);
}

TEST(RovDynamics, PoolLimitsStopTheVehicleAtTheFloorAndAWall) {
  RovConfig config = neutrallyBuoyant();
  config.limits.enabled = true;
  config.limits.min_m = {-1.0, -1.0, 0.1};
  config.limits.max_m = {100.0, 1.0, 1.3};  // no end wall within reach
  RovDynamics rov(config, vehicleStateAt({0, 0, 1000}, M_PI / 4));
  ThrusterVoltages v = neutralVoltages();
  v[kHeaveChannel] = 5.0;  // full thrust down
  v[kSurgeChannel] = 5.0;  // and forward, heading 45 deg between +x and +y
  run(rov, v, 20.0);
  const VehicleState& s = rov.state();
  EXPECT_DOUBLE_EQ(s.p_world_m.z(), 1.3);  // on the floor
  EXPECT_DOUBLE_EQ(s.p_world_m.y(), 1.0);  // against the +y wall
  EXPECT_DOUBLE_EQ(s.velocity_mps.z(), 0.0);
  // Pressed against the wall: the world velocity has no component into it (the vehicle
  // may slide or turn along it; the Munk moment of the model turns it).
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  EXPECT_LE(sn * s.velocity_mps.x() + c * s.velocity_mps.y(), 1e-12);
  EXPECT_GT(rov.contactSteps(), 0);
  // Without limits the same run ends well below the floor.
  RovDynamics free(neutrallyBuoyant(), vehicleStateAt({0, 0, 1000}, M_PI / 4));
  run(free, v, 20.0);
  EXPECT_GT(free.state().p_world_m.z(), 2.0);
}

}  // namespace
}  // namespace vdock
