// Closed-loop arm docking onto the connector (seed 003) and the pieces of its
// experiments: a short trial that must dock, an unreachable target refused before the
// arm moves, the docking judge, the detector registry, the seed tables.

#include "experiment/arm_docking_trial.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/testing.h"
#include "experiment/arm_experiment.h"
#include "experiment/connector_detectors.h"
#include "experiment/seed003_table.h"
#include "experiment/simulated_hand_eye.h"
#include "geometry/se3.h"

namespace vdock::experiment {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string dataPath(const std::string& name) {
  return std::string(VDOCK_SOURCE_DIR) + "/data/seed003/" + name;
}

ArmRig seedRig(uint64_t seed) {
  const auto rows = readSeedDockingTable(dataPath("table_A1.csv"));
  ArmRigOptions options;
  options.seed = seed;
  return makeArmRig(readArmModel(dataPath("arm.json")), rows.front().T_base_connector, options);
}

TEST(ArmDockingTrial, DocksOntoATableA1PoseWithTheClassicDetector) {
  const ArmRig rig = seedRig(testing::seedFromTestName());
  const auto rows = readSeedDockingTable(dataPath("table_A1.csv"));
  ASSERT_EQ(rows.size(), 10u);
  ArmDockingWorld world = rig.world;
  world.T_base_connector = rows[4].T_base_connector;  // row 5: moved in x and y
  ArmDockingTrialOptions options;
  options.tolerances = dockingTolerancesFor(world.scene.connector);
  options.seed = testing::seedFromTestName();
  const ArmDockingResult r = runArmDockingTrial(
      world, rig.knowledge, makeConnectorDetector("classic", world.scene.connector), rig.q_start,
      options);
  EXPECT_TRUE(r.docked()) << r.failure;
  EXPECT_TRUE(r.arm_moved);
  EXPECT_TRUE(r.redetected);
  // The seed's target: 1 mm and 0.3 deg (issue 5); the calibrated mount adds its error.
  EXPECT_LT(r.position_error_mm, 1.5);
  EXPECT_LT(r.attitude_error_deg, 0.3);
  EXPECT_LT(r.lateral_mm, 1.5);
  EXPECT_LT(r.tilt_deg, 0.5);
  EXPECT_GT(r.approach_s, 0.5);
  EXPECT_GT(r.insertion_s, 0.5);
  EXPECT_NEAR(r.dock_time_s, r.approach_s + r.insertion_s + 1e-3 * r.perception_ms, 1e-9);
  EXPECT_LE(r.max_speed_ratio, 1.0);
  EXPECT_GT(r.perception_ms, 0.0);
}

TEST(ArmDockingTrial, RefusesAnUnreachableConnectorBeforeTheArmMoves) {
  const ArmRig rig = seedRig(testing::seedFromTestName());
  ArmDockingWorld world = rig.world;
  // The same tank face 700 mm further along the connector's axis: in view (1.1 m from
  // the camera), but the stand-off lies beyond the arm's reach (500 mm still docks).
  world.T_base_connector = rig.T_base_connector_nominal * Eigen::Translation3d(0, 0, 700);
  ArmDockingTrialOptions options;
  options.seed = testing::seedFromTestName();
  const ArmDockingResult r = runArmDockingTrial(
      world, rig.knowledge, makeConnectorDetector("classic", world.scene.connector), rig.q_start,
      options);
  ASSERT_TRUE(r.estimated) << r.failure;  // it was seen, so the refusal is the planner's
  EXPECT_EQ(r.outcome, DockingOutcome::kApproachRefused) << r.failure;
  EXPECT_FALSE(r.arm_moved);
  EXPECT_EQ(r.q_final, r.q_start);
  EXPECT_EQ(r.approach_s, 0.0);
  EXPECT_NE(r.failure.find("approach refused"), std::string::npos) << r.failure;
}

TEST(DockingJudge, MeasuresLateralTiltSlotAngleAndDepthInTheConnectorFrame) {
  const ConnectorModel model = seedConnector();
  const Eigen::Isometry3d T_bc = seedPose(-1.0, -0.4, 0.13, 151.8, 36.1, -44.9);
  // Docked exactly, at one of the equivalent rolls: no error.
  Eigen::Isometry3d T_ct = Eigen::Isometry3d::Identity();
  T_ct.linear() = Eigen::AngleAxisd(120 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_ct.translation() << 0, 0, 10;
  DockingErrors e = dockingErrors(T_bc * T_ct, T_bc, model, 10.0);
  EXPECT_NEAR(e.lateral_mm, 0.0, 1e-9);
  EXPECT_NEAR(e.tilt_deg, 0.0, 1e-6);
  EXPECT_NEAR(e.slot_angle_deg, 0.0, 1e-9);
  EXPECT_NEAR(e.axial_mm, 0.0, 1e-9);
  // 3 mm and 4 mm off the axis, 2 mm short, rolled 3 deg past a slot, tilted 2 deg.
  T_ct.linear() = (Eigen::AngleAxisd(243 * kDeg, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  T_ct.translation() << 3, -4, 8;
  e = dockingErrors(T_bc * T_ct, T_bc, model, 10.0);
  EXPECT_NEAR(e.lateral_mm, 5.0, 1e-9);
  EXPECT_NEAR(e.tilt_deg, 2.0, 1e-9);
  EXPECT_NEAR(e.slot_angle_deg, 3.0, 0.01);
  EXPECT_NEAR(e.axial_mm, -2.0, 1e-9);
}

TEST(DockingJudge, TolerancesComeFromTheConnectorModel) {
  ConnectorModel model = seedConnector();
  DockingTolerances t = dockingTolerancesFor(model);
  EXPECT_DOUBLE_EQ(t.lateral_mm, 2.5);
  EXPECT_NEAR(t.tilt_deg, std::atan(2.5 / 30.0) / kDeg, 1e-12);
  EXPECT_NEAR(t.slot_angle_deg, 4.764, 1e-3);
  EXPECT_DOUBLE_EQ(t.axial_mm, 5.0);
  model.slot_width_mm = 8.0;
  model.outer_diameter_mm = 80.0;
  model.slot_depth_mm = 14.0;
  t = dockingTolerancesFor(model);
  EXPECT_DOUBLE_EQ(t.lateral_mm, 4.0);
  EXPECT_NEAR(t.tilt_deg, std::atan(4.0 / 40.0) / kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(t.axial_mm, 7.0);
}

TEST(ConnectorDetectors, ClassicIsThereAndAnUnknownNameIsAnInputErrorNamingIt) {
  EXPECT_TRUE(hasConnectorDetector("classic"));
  EXPECT_EQ(parseDetectorList("classic"), std::vector<std::string>{"classic"});
  try {
    parseDetectorList("classic,nonesuch");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'nonesuch' is not in this build"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("classic"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseDetectorList(""), InputError);
  EXPECT_THROW(parseDetectorList("classic,"), InputError);
  EXPECT_THROW(parseDetectorList("classic,classic"), InputError);
  EXPECT_THROW(makeConnectorDetector("nonesuch", seedConnector()), InputError);
  // A registered detector is found and called (the registry outlives the test, so the
  // counter is shared, not a reference to a local).
  auto calls = std::make_shared<int>(0);
  registerConnectorDetector("test_counting", [calls](const ConnectorModel&) {
    return ConnectorDetectorFn([calls](const cv::Mat&) {
      ++*calls;
      return ConnectorDetection{};
    });
  });
  makeConnectorDetector("test_counting", seedConnector())(cv::Mat());
  EXPECT_EQ(*calls, 1);
}

TEST(SeedTable, ReadsEveryRowOfTheThreeTables) {
  const auto a1 = readSeedDockingTable(dataPath("table_A1.csv"));
  const auto a2 = readSeedDockingTable(dataPath("table_A2.csv"));
  const auto a3 = readSeedDockingTable(dataPath("table_A3.csv"));
  ASSERT_EQ(a1.size(), 10u);
  ASSERT_EQ(a2.size(), 10u);
  ASSERT_EQ(a3.size(), 10u);
  EXPECT_EQ(a1[9].no, 10);
  EXPECT_NEAR(a1[0].T_base_connector.translation().x(), -998.406, 1e-9);
  // A2 row 8: OpenCV failed, YOLOv8 docked; A3 row 9: OpenCV failed, no time.
  EXPECT_FALSE(a2[7].opencv.docked);
  EXPECT_TRUE(a2[7].yolo.docked);
  ASSERT_TRUE(a2[7].opencv.T_base_connector.has_value());
  EXPECT_FALSE(a3[8].opencv.docked);
  EXPECT_FALSE(a3[8].opencv.time_s.has_value());
  ASSERT_TRUE(a3[8].yolo.time_s.has_value());
  EXPECT_DOUBLE_EQ(*a3[8].yolo.time_s, 10.2);
  // Attitude R = Rz(rz) Ry(ry) Rx(rx): the first row's axis points away from the base
  // (-x) and down.
  const Eigen::Vector3d z = a1[0].T_base_connector.linear().col(2);
  EXPECT_LT(z.x(), -0.6);
  EXPECT_LT(z.z(), -0.6);
  const nlohmann::json s = seedTableSummary(a3);
  EXPECT_EQ(s["opencv"]["docked"], 8);
  EXPECT_EQ(s["yolov8"]["docked"], 10);
  EXPECT_NEAR(s["yolov8"]["dock_time_s_mean"].get<double>(), 9.89, 1e-9);
}

TEST(SeedTable, ABadCellIsAnInputErrorNamingTheLineAndColumn) {
  const auto dir = testing::scratchDir();
  std::ifstream in(dataPath("table_A3.csv"));
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  std::ofstream(dir / "bad.csv") << header << "\n"
                                 << first << "\n"
                                 << "2,-0.97,-0.43,0.13,oops,35,-43,True,10.5,True,9.9\n";
  try {
    readSeedDockingTable(dir / "bad.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: target_rx_deg"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "short.csv") << "no,target_x_m\n1,0.5\n";
  EXPECT_THROW(readSeedDockingTable(dir / "short.csv"), InputError);
  EXPECT_THROW(readSeedDockingTable(dir / "missing.csv"), InputError);
}

TEST(SimulatedHandEye, RecoversTheMountWithinTheMeasurementNoise) {
  const ArmModel arm = readArmModel(dataPath("arm.json"));
  const JointVector q = (JointVector() << 0.3, 0.4, 1.6, 0.2, 1.4, 0.1).finished();
  const SimulatedHandEye exact =
      simulateHandEyeCalibration(arm, q, 7, {15, 0.12, 0.35, 400.0, 0.0, 0.0, 0.0});
  ASSERT_TRUE(exact.ok);
  EXPECT_LT(exact.position_error_mm, 1e-6);
  EXPECT_LT(exact.rotation_error_deg, 1e-6);
  const SimulatedHandEye noisy = simulateHandEyeCalibration(arm, q, testing::seedFromTestName());
  ASSERT_TRUE(noisy.ok);
  EXPECT_GT(noisy.position_error_mm, 1e-4);  // the noise is there
  EXPECT_LT(noisy.position_error_mm, 1.5);
  EXPECT_LT(noisy.rotation_error_deg, 0.1);
  // Same seed, same answer.
  const SimulatedHandEye again = simulateHandEyeCalibration(arm, q, testing::seedFromTestName());
  EXPECT_TRUE(again.T_flange_camera.isApprox(noisy.T_flange_camera, 0.0));
}

TEST(ArmRange, ReportsTheContiguousDockedRunAroundTheNominal) {
  std::vector<ArmTrialRow> rows;
  const double offsets[] = {-30, -20, -10, 0, 10, 20, 30};
  const bool docked[] = {true, false, true, true, true, false, true};
  for (int i = 0; i < 7; ++i) {
    ArmTrialRow row{
        ArmTrialSpec{"x", i, Eigen::Isometry3d::Identity(), "x", offsets[i]}, "classic", {}};
    row.result.outcome = docked[i] ? DockingOutcome::kDocked : DockingOutcome::kOutOfTolerance;
    rows.push_back(row);
  }
  const nlohmann::json s = armRangeSummary(rows, {"classic"});
  EXPECT_EQ(s["classic"]["x"]["min"], -10.0);
  EXPECT_EQ(s["classic"]["x"]["max"], 10.0);
  EXPECT_EQ(s["classic"]["x"]["docked"], 5);
  EXPECT_EQ(s["classic"]["x"]["unit"], "mm");
}

}  // namespace
}  // namespace vdock::experiment
