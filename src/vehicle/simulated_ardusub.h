#pragma once
// The simulated ROV (RovDynamics) flown by the ArduSub stand-in (ardusub_stand_in.h) on the
// wall clock, over a real link: what `vdock sim-vehicle` runs, and what the MAVLink tests
// dock against. A background thread reads the link (poll timeouts of 2 ms), integrates the
// physics up to the present in fixed steps of 1 / physics_rate_hz with the stand-in's
// thruster command, and sends the stand-in's telemetry. setSilent(true) stops everything it
// sends (a vehicle that vanished) while the physics goes on.

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "io/mavlink/mavlink_link.h"
#include "vehicle/ardusub_stand_in.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

struct SimulatedArduSubConfig {
  ArduSubStandInConfig protocol;
  RovConfig rov;
  VehicleState start;
  double physics_rate_hz = 400;
};

class SimulatedArduSub {
 public:
  // Starts the thread. Throws InputError for a bad config.
  SimulatedArduSub(std::unique_ptr<mavlink::ByteLink> link, const SimulatedArduSubConfig& config);
  ~SimulatedArduSub();

  VehicleState state();  // time_s: seconds since the start
  bool armed();
  uint32_t mode();
  bool pilotInputFailsafe();
  uint64_t manualControlAccepted();
  uint64_t manualControlIgnored();
  ManualControlAxes lastManualControl();
  ThrusterVoltages lastVoltages();
  void setSilent(bool silent) { silent_ = silent; }
  int localPort() const { return link_->localPort(); }
  void stop();

 private:
  void run();
  double now() const;
  std::unique_ptr<mavlink::ByteLink> link_;
  SimulatedArduSubConfig config_;
  ArduSubStandIn protocol_;
  RovDynamics rov_;
  std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> silent_{false};
  ThrusterVoltages voltages_;
  double start_s_ = 0;
  double physics_t_ = 0;
};

}  // namespace vdock
