#pragma once
// Seed 003's Appendix A tables (data/seed003/table_A1.csv, A2, A3): the docking
// interface poses set on the 6-DoF platform, in the robot base frame, and what the
// seed's two methods (OpenCV, YOLOv8) recovered and achieved.
//
// Columns (header names; metres and degrees as printed):
//   no, target_x_m, target_y_m, target_z_m, target_rx_deg, target_ry_deg, target_rz_deg
//   A1/A2 also: opencv_{x_m..rz_deg}, opencv_docked, yolo_{x_m..rz_deg}, yolo_docked
//   A3 also:    opencv_docked, opencv_time_s, yolo_docked, yolo_time_s (empty = failed)
//
// Attitude convention: the Aubo controller's RPY, R = Rz(rz) Ry(ry) Rx(rx) (fixed axes
// x, then y, then z). We read the pose as T_base_connector with z the insertion
// direction (into the tank): with this convention z points away from the base and
// down at about 45 deg, where the arm can reach to insert; the seed does not say so.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace vdock::experiment {

struct SeedMethodResult {
  std::optional<Eigen::Isometry3d> T_base_connector;  // recovered pose (A1, A2)
  bool docked = false;
  std::optional<double> time_s;  // docking time (A3, when docked)
};

struct SeedDockingRow {
  int no = 0;
  Eigen::Isometry3d T_base_connector = Eigen::Isometry3d::Identity();  // the set pose
  SeedMethodResult opencv, yolo;
};

// The pose of x, y, z (m) and rx, ry, rz (deg) in mm and rad.
Eigen::Isometry3d seedPose(double x_m, double y_m, double z_m, double rx_deg, double ry_deg,
                           double rz_deg);

// Every row of the file. Throws InputError naming the file and the field ("row 3:
// target_rx_deg") when a column is missing or a value is not a number / True / False.
std::vector<SeedDockingRow> readSeedDockingTable(const std::filesystem::path& path);

}  // namespace vdock::experiment
