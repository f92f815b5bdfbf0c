#pragma once
// vdock's simulated ROV as an ArduSub stand-in on MAVLink v2: the protocol side of
// `vdock sim-vehicle`, free of sockets and clocks (the caller passes time and the vehicle's
// state), so its rules can be tested frame by frame. It follows ArduSub (GCS_MAVLink.cpp,
// joystick.cpp, failsafe.cpp): heartbeat and telemetry (attitude, pressure depth, VFR_HUD),
// arm/disarm and mode commands with COMMAND_ACK, MANUAL_CONTROL only from system 255 and to
// this system, neutral thrust while disarmed, ALT_HOLD depth hold, the pilot-input failsafe.
// Input: received frames, time (s), the vehicle state; output: frames to send and the
// thruster voltages. Every rule with its message fields: docs/hardware_mavlink.md,
// "vehicle/ardusub_stand_in.h".

#include <cstdint>
#include <string>
#include <vector>

#include "io/mavlink/mavlink_frame.h"
#include "io/mavlink/mavlink_messages.h"
#include "vehicle/manual_control_mapping.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

struct ArduSubStandInConfig {
  uint8_t system_id = 1;
  uint8_t component_id = 1;
  uint8_t gcs_system_id = 255;         // SYSID_MYGCS
  double pilot_input_timeout_s = 3.0;  // FS_PILOT_TIMEOUT
  double heartbeat_period_s = 1.0;
  double attitude_period_s = 0.1;
  double pressure_period_s = 0.2;
  double local_position_period_s = 0.1;
  bool send_local_position = true;
  double surface_pressure_hpa = 1013.25;
  double water_density_kg_m3 = 1000.0;
  uint32_t initial_mode = mavlink::kSubManual;
  int alt_hold_deadband = 50;         // of MANUAL_CONTROL z about 500
  double depth_hold_v_per_mm = 0.01;  // heave V per mm below the held depth (> 0)
  VoltageRange voltages;
  std::string validate() const;
};

class ArduSubStandIn {
 public:
  explicit ArduSubStandIn(const ArduSubStandInConfig& config);

  // A frame received at t_s; returns the frames to send at once (COMMAND_ACK).
  std::vector<std::vector<uint8_t>> receive(const mavlink::Frame& frame, double t_s,
                                            const VehicleState& state);
  // The periodic frames due at t_s (call often: every few ms).
  std::vector<std::vector<uint8_t>> telemetry(double t_s, const VehicleState& state);
  // The thruster command at t_s (see above).
  ThrusterVoltages thrusterVoltages(double t_s, const VehicleState& state);

  bool armed() const { return armed_; }
  uint32_t mode() const { return mode_; }
  bool pilotInputFailsafe(double t_s) const;
  uint64_t manualControlAccepted() const { return manual_accepted_; }
  uint64_t manualControlIgnored() const { return manual_ignored_; }
  const ManualControlAxes& lastManualControl() const { return last_axes_; }

 private:
  template <class M>
  std::vector<uint8_t> frame(const M& message);
  ArduSubStandInConfig config_;
  uint8_t sequence_ = 0;
  bool armed_ = false;
  uint32_t mode_;
  ManualControlAxes last_axes_;
  double last_manual_s_ = -1e9;
  bool holding_ = false;
  double hold_depth_mm_ = 0;
  double next_heartbeat_s_ = 0, next_attitude_s_ = 0, next_pressure_s_ = 0, next_local_s_ = 0;
  uint64_t manual_accepted_ = 0, manual_ignored_ = 0;
};

}  // namespace vdock
