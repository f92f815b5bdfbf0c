#pragma once
// The vehicle a live docking loop drives (control/live_docking_loop.h): it takes the
// controller's four channel voltages and gives back the vehicle's own navigation (depth,
// heading, yaw rate) and whether it is still there. The implementation is MavlinkVehicle:
// a real autopilot (ArduSub), or vdock's simulated ROV behind the same protocol
// (simulated_ardusub.h, `vdock sim-vehicle`); the loop's unit tests use a recording fake.
// The simulated-time DockingLoop (control/docking_loop.h) keeps its own RovDynamics: it
// steps physics between control periods on simulated time, which no wall-clock vehicle
// can do, and its runs stay reproducible to the bit.

#include <string>

#include "vehicle/navigation_sensors.h"
#include "vehicle/rov_dynamics.h"

namespace vdock {

class DockingVehicle {
 public:
  virtual ~DockingVehicle() = default;
  // The controller's command: voltages per channel (surge, yaw, heave, sway; neutral 2.5 V,
  // above neutral pushes along the vehicle's + axis), held until the next call.
  virtual void command(const ThrusterVoltages& voltages_v) = 0;
  // The freshest navigation the vehicle reported (has_depth / has_heading false when the
  // vehicle has not reported it recently).
  virtual NavigationReading navigation() = 0;
  // False once the vehicle is lost (e.g. no heartbeat for the link's timeout): the loop
  // then stops. A lost vehicle is an event, not an error.
  virtual bool alive() = 0;
  // One short line for the operator: link, mode, arming, what was last sent.
  virtual std::string statusLine() = 0;
};

}  // namespace vdock
