#pragma once
// A real autopilot (ArduSub) as the DockingVehicle over MAVLink v2 (io/mavlink/), vdock
// speaking as a GCS-class companion (system 255, component 190). A background thread sends
// HEARTBEAT and MANUAL_CONTROL (20 Hz, the last command; manual_control_mapping.h) and reads
// the mode, armed state, heading, yaw rate and depth. connect() waits for the vehicle's
// heartbeat, optionally sets the mode and arms, each confirmed by heartbeat or COMMAND_ACK;
// a refusal or timeout throws DeviceError naming the step and the MAV_RESULT. alive() is
// false after vehicle_timeout_s without a heartbeat. shutdown() (also the destructor) sends
// neutral, disarms only what vdock armed, stops the thread. Messages and timings in full:
// docs/hardware_mavlink.md, "vehicle/mavlink_vehicle.h".

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "io/mavlink/mavlink_frame.h"
#include "io/mavlink/mavlink_link.h"
#include "io/mavlink/mavlink_messages.h"
#include "vehicle/docking_vehicle.h"
#include "vehicle/manual_control_mapping.h"

namespace vdock {

struct MavlinkVehicleConfig {
  uint8_t system_id = 255;     // vdock's system id (ArduSub's SYSID_MYGCS)
  uint8_t component_id = 190;  // MAV_COMP_ID_MISSIONPLANNER
  int target_system = 0;       // 0: the first vehicle heard; else 1..255
  double heartbeat_period_s = 1.0;
  double manual_control_period_s = 0.05;  // (0, 0.1]: at least 10 Hz
  double vehicle_timeout_s = 3.0;         // no heartbeat for this long: lost
  double connect_timeout_s = 10.0;        // for the first heartbeat
  double command_timeout_s = 5.0;         // per mode / arm / disarm request
  double shutdown_neutral_s = 0.3;        // neutral stream before disarming
  bool set_mode = true;
  uint32_t mode = mavlink::kSubAltHold;   // ArduSub custom mode
  bool arm = false;                       // arm in connect() (and disarm in shutdown())
  double surface_pressure_hpa = 1013.25;  // for depth from SCALED_PRESSURE*
  double water_density_kg_m3 = 1000.0;
  double navigation_max_age_s = 1.0;  // older readings are reported as absent
  VoltageRange voltages;              // the controller's voltage range
  // "" when valid, else "field: what" (InputError via throwIfInvalid).
  std::string validate() const;
};

// What the link saw, for the status line, the session record and the tests.
struct MavlinkVehicleStatus {
  bool connected = false;        // a vehicle heartbeat was heard
  bool alive = false;            // heard within vehicle_timeout_s
  double heartbeat_age_s = 1e9;  // since the last vehicle heartbeat
  int vehicle_system = 0, vehicle_component = 0;
  uint32_t custom_mode = 0;
  bool armed = false;
  bool armed_by_us = false;
  uint64_t heartbeats_received = 0, heartbeats_sent = 0, manual_control_sent = 0;
  uint64_t frames_received = 0, bad_checksums = 0, send_failures = 0;
  ManualControlAxes last_sent;
  bool has_local_position = false;
  mavlink::LocalPositionNed local_position;  // as reported (never used for control)
  double local_position_age_s = 1e9;
};

class MavlinkVehicle : public DockingVehicle {
 public:
  // Starts the link thread (heartbeats at once). Throws InputError for a bad config.
  MavlinkVehicle(std::unique_ptr<mavlink::ByteLink> link, const MavlinkVehicleConfig& config);
  ~MavlinkVehicle() override;

  void connect();
  void shutdown();

  void command(const ThrusterVoltages& voltages_v) override;
  NavigationReading navigation() override;
  bool alive() override;
  std::string statusLine() override;
  MavlinkVehicleStatus status();

 private:
  void run();
  void handle(const mavlink::Frame& frame, double now_s);
  template <class M>
  void send(const M& message);
  void sendCommandLong(uint16_t command, float p1, float p2);
  // Repeats `request` each second until `done` holds or the timeout; false on timeout.
  template <class Request, class Done>
  bool requestUntil(Request request, Done done, double timeout_s);
  double now() const;

  std::unique_ptr<mavlink::ByteLink> link_;
  MavlinkVehicleConfig config_;
  std::mutex mutex_;  // guards everything below and the link's send side
  std::condition_variable changed_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool streaming_ = false;  // MANUAL_CONTROL on
  bool shut_down_ = false;
  uint8_t sequence_ = 0;
  ManualControlAxes axes_;
  MavlinkVehicleStatus status_;
  double start_s_ = 0;
  double last_heartbeat_s_ = -1e9;
  double attitude_s_ = -1e9, vfr_s_ = -1e9, pressure_s_ = -1e9, local_s_ = -1e9;
  mavlink::Attitude attitude_;
  float vfr_alt_m_ = 0;
  float pressure_hpa_ = 0;
  int last_ack_command_ = -1;
  int last_ack_result_ = -1;
};

}  // namespace vdock
