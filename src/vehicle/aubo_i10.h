#pragma once
// The Aubo-i10 arm: its kinematic table, joint limits and speeds, and the tool and
// camera mounted on its flange.
//
// DH table (standard convention, see arm_kinematics.h), from the AUBO SDK constants,
// which reproduce the official URDF (aubo_description/urdf/aubo_i10.urdf): firm.
//   i  d (mm)   a (mm)   alpha   theta offset
//   1  163.2    0        +pi/2   0
//   2  0        647.0    pi      +pi/2
//   3  0        600.5    pi      0
//   4  201.3    0        -pi/2   -pi/2
//   5  102.5    0        +pi/2   0
//   6  94.0     0        0       0
// Joint limits +-3.04 rad (URDF, firm). Joint speeds 150 deg/s for J1-J3 and
// 180 deg/s for J4-J6 (estimate; calibrate before relying on them).

#include <filesystem>

#include "vehicle/arm_kinematics.h"

namespace vdock {

struct ArmModel {
  DhTable dh;
  JointVector q_min;
  JointVector q_max;
  JointVector max_speed;  // rad/s per joint
  // Rigid mounts on the flange (frame 6 of the DH chain).
  Eigen::Isometry3d T_flange_tool = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_flange_camera = Eigen::Isometry3d::Identity();

  bool withinLimits(const JointVector& q, double margin = 0.0) const;
};

// The Aubo-i10 with an identity tool and camera.
ArmModel auboI10();

// Reads the flange mounts of an Aubo-i10 from a JSON file:
//   {"model": "aubo_i10",
//    "T_flange_tool":   {"position_mm": [x, y, z], "quaternion_wxyz": [w, x, y, z]},
//    "T_flange_camera": {"position_mm": [x, y, z], "quaternion_wxyz": [w, x, y, z]},
//    "max_speed_deg_s": [6 numbers]  (optional, overrides the estimated speeds)}
// Throws InputError naming the file and the field on a missing or malformed field.
ArmModel readArmModel(const std::filesystem::path& path);

// Writes the same format.
void writeArmModel(const std::filesystem::path& path, const ArmModel& arm);

}  // namespace vdock
