// The wall-clock docking loop's safety rules with a scripted observation source and a
// recording vehicle: neutral whenever there is no target, neutral last whatever ends the
// run, and the ends themselves (input over, vehicle lost, interrupt).

#include <chrono>

#include <gtest/gtest.h>

#include "control/live_docking_loop.h"

namespace vdock {
namespace {

// Detected at (x 800, y 15, z -20) mm seen square for `detected_frames`, then nothing, for
// `frames` in all.
class ScriptedObservations : public ObservationSource {
 public:
  ScriptedObservations(int frames, int detected_frames)
      : frames_(frames), detected_(detected_frames) {}
  bool next(double time_s, MarkerObservation* o) override {
    if (index_ >= frames_) return false;
    *o = MarkerObservation{};
    o->time_s = time_s;
    if (index_ < detected_) {
      o->detected = true;
      o->fitness = 0.9;
      o->T_left_marker.translation() = Eigen::Vector3d(15, -20, 800);  // camera: x right, z fwd
    }
    ++index_;
    return true;
  }

 private:
  int frames_, detected_, index_ = 0;
};

class RecordingVehicle : public DockingVehicle {
 public:
  void command(const ThrusterVoltages& v) override { sent.push_back(v); }
  NavigationReading navigation() override { return {}; }
  bool alive() override { return lose_after < 0 || static_cast<int>(sent.size()) < lose_after; }
  std::string statusLine() override { return "test"; }
  std::vector<ThrusterVoltages> sent;
  int lose_after = -1;  // commands after which the vehicle is lost
};

bool isNeutralCommand(const ThrusterVoltages& v) {
  for (double x : v)
    if (x != 2.5) return false;
  return true;
}

LiveDockingOptions fastLiveOptions() {
  LiveDockingOptions o;
  o.frame_rate_hz = 100;
  return o;
}

TEST(LiveDockingLoop, SendsNeutralWheneverTheTargetIsLostAndAtTheEnd) {
  DockingScenario scenario;
  scenario.T_vehicle_left.linear() = RelativePoseAxes::forwardCameraRotation();
  scenario.thresholds.search_surge_offset_v = 0.3;  // a search creep the loop must not send
  ScriptedObservations source(30, 10);
  RecordingVehicle vehicle;
  std::atomic<bool> interrupt{false};
  const LiveDockingResult r =
      runLiveDocking(scenario, source, vehicle, fastLiveOptions(), interrupt);
  EXPECT_EQ(r.end, LiveDockingEnd::kEndOfInput);
  ASSERT_EQ(r.log.size(), 30u);
  EXPECT_EQ(r.log[0].state, DockingState::kVisualServoing);
  EXPECT_FALSE(isNeutralCommand(r.log[0].sent_v));  // 200 mm too far: forward
  EXPECT_GT(r.log[0].sent_v[kSurgeChannel], 2.5);
  bool saw_lost = false;
  for (const LiveDockingRow& row : r.log) {
    if (row.state == DockingState::kLostTarget || row.state == DockingState::kSearch) {
      saw_lost = true;
      EXPECT_TRUE(isNeutralCommand(row.sent_v)) << row.time_s;
      EXPECT_TRUE(row.neutral_forced);
    }
  }
  EXPECT_TRUE(saw_lost);
  ASSERT_FALSE(vehicle.sent.empty());
  EXPECT_TRUE(isNeutralCommand(vehicle.sent.back()));
}

TEST(LiveDockingLoop, SearchAidsAreNeverSentToTheVehicle) {
  DockingScenario scenario;
  scenario.thresholds.search_surge_offset_v = 0.3;
  ScriptedObservations source(5, 0);
  RecordingVehicle vehicle;
  std::atomic<bool> interrupt{false};
  const LiveDockingResult r =
      runLiveDocking(scenario, source, vehicle, fastLiveOptions(), interrupt);
  ASSERT_EQ(r.log.size(), 5u);
  EXPECT_GT(r.log[0].machine_v[kSurgeChannel], 2.5);  // the machine asked for its creep
  for (const auto& v : vehicle.sent) EXPECT_TRUE(isNeutralCommand(v));
}

TEST(LiveDockingLoop, StopsWithNeutralWhenTheVehicleIsLost) {
  DockingScenario scenario;
  ScriptedObservations source(1000, 1000);
  RecordingVehicle vehicle;
  vehicle.lose_after = 5;
  std::atomic<bool> interrupt{false};
  const LiveDockingResult r =
      runLiveDocking(scenario, source, vehicle, fastLiveOptions(), interrupt);
  EXPECT_EQ(r.end, LiveDockingEnd::kVehicleLost);
  EXPECT_EQ(r.periods, 5);
  EXPECT_FALSE(isNeutralCommand(vehicle.sent[3]));
  EXPECT_TRUE(isNeutralCommand(vehicle.sent.back()));
}

TEST(LiveDockingLoop, StopsWithNeutralOnInterrupt) {
  DockingScenario scenario;
  ScriptedObservations source(1000, 1000);
  RecordingVehicle vehicle;
  std::atomic<bool> interrupt{false};
  int periods = 0;
  const LiveDockingResult r = runLiveDocking(scenario, source, vehicle, fastLiveOptions(),
                                             interrupt, [&](const LiveDockingRow&) {
                                               if (++periods == 3) interrupt = true;
                                             });
  EXPECT_EQ(r.end, LiveDockingEnd::kInterrupted);
  EXPECT_EQ(r.periods, 3);
  EXPECT_TRUE(isNeutralCommand(vehicle.sent.back()));
}

TEST(LiveDockingLoop, PacesPeriodsAtTheFrameRate) {
  DockingScenario scenario;
  ScriptedObservations source(11, 0);
  RecordingVehicle vehicle;
  std::atomic<bool> interrupt{false};
  LiveDockingOptions o;
  o.frame_rate_hz = 50;
  const LiveDockingResult r = runLiveDocking(scenario, source, vehicle, o, interrupt);
  ASSERT_EQ(r.log.size(), 11u);
  EXPECT_NEAR(r.log.back().time_s, 0.2, 0.03);  // 10 periods of 20 ms
}

}  // namespace
}  // namespace vdock
