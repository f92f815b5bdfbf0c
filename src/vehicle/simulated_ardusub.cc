#include "vehicle/simulated_ardusub.h"

#include <chrono>

#include "core/error.h"

namespace vdock {

SimulatedArduSub::SimulatedArduSub(std::unique_ptr<mavlink::ByteLink> link,
                                   const SimulatedArduSubConfig& config)
    : link_(std::move(link)),
      config_(config),
      protocol_(config.protocol),
      rov_(config.rov, config.start),
      voltages_(neutralVoltages(config.protocol.voltages.neutral_v)) {
  if (!(config_.physics_rate_hz >= 50 && config_.physics_rate_hz <= 10000))
    throw InputError("simulated ArduSub", "physics_rate_hz", "expected 50..10000 Hz");
  start_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  VehicleState s = config_.start;
  s.time_s = 0;
  rov_.setState(s);
  thread_ = std::thread([this] { run(); });
}

SimulatedArduSub::~SimulatedArduSub() { stop(); }

void SimulatedArduSub::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

double SimulatedArduSub::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
             .count() -
         start_s_;
}

void SimulatedArduSub::run() {
  mavlink::FrameParser parser(mavlink::knownCrcExtra);
  std::vector<uint8_t> bytes;
  const double dt = 1.0 / config_.physics_rate_hz;
  while (!stop_) {
    const bool got = link_->receive(&bytes, 2);
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = now();
    if (got) {
      parser.push(bytes.data(), bytes.size());
      mavlink::Frame f;
      while (parser.next(&f))
        for (const auto& reply : protocol_.receive(f, t, rov_.state()))
          if (!silent_) link_->send(reply);
    }
    while (physics_t_ + dt <= t) {
      voltages_ = protocol_.thrusterVoltages(physics_t_, rov_.state());
      rov_.step(voltages_, dt);
      physics_t_ += dt;
    }
    VehicleState s = rov_.state();
    s.time_s = physics_t_;
    rov_.setState(s);
    for (const auto& frame : protocol_.telemetry(t, s))
      if (!silent_) link_->send(frame);
  }
}

VehicleState SimulatedArduSub::state() {
  std::lock_guard<std::mutex> lock(mutex_);
  return rov_.state();
}
bool SimulatedArduSub::armed() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.armed();
}
uint32_t SimulatedArduSub::mode() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.mode();
}
bool SimulatedArduSub::pilotInputFailsafe() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.pilotInputFailsafe(now());
}
uint64_t SimulatedArduSub::manualControlAccepted() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.manualControlAccepted();
}
uint64_t SimulatedArduSub::manualControlIgnored() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.manualControlIgnored();
}
ManualControlAxes SimulatedArduSub::lastManualControl() {
  std::lock_guard<std::mutex> lock(mutex_);
  return protocol_.lastManualControl();
}
ThrusterVoltages SimulatedArduSub::lastVoltages() {
  std::lock_guard<std::mutex> lock(mutex_);
  return voltages_;
}

}  // namespace vdock
