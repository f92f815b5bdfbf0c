#include "control/dock_tolerance.h"

namespace vdock {

ServoSetpoint dockSeat(const DockingThresholds& thresholds) {
  ServoSetpoint seat = thresholds.servo_setpoint;
  seat.x = thresholds.approach_end_x_mm;
  return seat;
}

RelativePose offsetFromSeat(const ServoSetpoint& seat, const RelativePose& pose) {
  RelativePose d = pose;
  d.x = pose.x - seat.x;
  d.y = pose.y - seat.y;
  d.z = pose.z - seat.z;
  d.yaw = std::remainder(pose.yaw - seat.yaw, 2 * M_PI);
  return d;
}

bool withinDockTolerance(const DockTolerance& tolerance, const ServoSetpoint& seat,
                         const RelativePose& pose) {
  const RelativePose d = offsetFromSeat(seat, pose);
  return std::abs(d.x) <= tolerance.x_mm && std::abs(d.y) <= tolerance.y_mm &&
         std::abs(d.z) <= tolerance.z_mm && std::abs(d.yaw) <= tolerance.yaw;
}

}  // namespace vdock
