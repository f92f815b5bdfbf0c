#include "experiment/docking_plots.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"

namespace vdock {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void writeDockingPlots(const std::filesystem::path& dir, const DockingScenario& scenario,
                       const std::vector<DockingLogRow>& log) {
  std::filesystem::create_directories(dir);
  // Columns (1-based in gnuplot): 1 t, 2 fitness, 3-6 true x y z yaw, 7-10 est x y z yaw,
  // 11 desired x, 12-14 vehicle world x y z, 15 state index.
  std::vector<std::vector<double>> rows;
  rows.reserve(log.size());
  for (const DockingLogRow& r : log) {
    const bool e = r.has_estimate;
    rows.push_back({r.time_s, r.fitness, r.true_relative.x, r.true_relative.y, r.true_relative.z,
                    r.true_relative.yaw * kDeg, e ? r.estimated.x : kNaN, e ? r.estimated.y : kNaN,
                    e ? r.estimated.z : kNaN, e ? r.estimated.yaw * kDeg : kNaN, r.setpoint.x,
                    r.p_world_vehicle_mm.x(), r.p_world_vehicle_mm.y(), r.p_world_vehicle_mm.z(),
                    static_cast<double>(static_cast<int>(r.state))});
  }
  writeGnuplotTable(dir / "docking_plot.dat",
                    {"time_s", "fitness", "true_x_mm", "true_y_mm", "true_z_mm", "true_yaw_deg",
                     "est_x_mm", "est_y_mm", "est_z_mm", "est_yaw_deg", "desired_x_mm",
                     "world_x_mm", "world_y_mm", "world_z_mm", "state"},
                    rows);

  const DockingThresholds& d = scenario.thresholds;
  std::ostringstream gp;
  gp << "# Written by vdock (docking_plots.cc); run with: gnuplot docking_plots.gp\n"
     << "set datafile missing NaN\n"
     << "set terminal pngcairo size 1000,1400 font 'Sans,10'\n"
     << "set output 'docking_time_series.png'\n";
  // State changes: a dashed vertical line in every panel, the new state's name on top.
  double t_end = log.empty() ? 1.0 : log.back().time_s;
  int changes = 0;
  std::ostringstream labels;
  for (size_t i = 1; i < log.size(); ++i) {
    if (log[i].state == log[i - 1].state) continue;
    ++changes;
    gp << "set arrow " << changes << " from " << log[i].time_s << ", graph 0 to " << log[i].time_s
       << ", graph 1 nohead dt 2 lc rgb '#808080'\n";
    labels << "set label " << changes << " " << gnuplotQuoted(dockingStateName(log[i].state))
           << " at " << log[i].time_s << ", graph " << 1.03 + 0.07 * ((changes - 1) % 3)
           << " rotate by 15 font 'Sans,8'\n";  // staggered: close changes stay legible
  }
  gp << "set multiplot layout 5,1 title "
     << gnuplotQuoted(
            "Docking run: " + std::filesystem::path(scenario.source).filename().string() + "  (" +
            std::to_string(static_cast<int>(std::lround(scenario.turbidity_ftu))) + " FTU)")
     << " noenhanced\n"
     << "set grid\nset xrange [0:" << std::max(t_end, 1e-3) << "]\n"
     << "set key outside right top\nset lmargin 12\nset rmargin 22\n"
     << labels.str() << "set tmargin 4\n"
     << "set ylabel 'fitness F'\nset yrange [0:1.4]\n"
     << "plot 'docking_plot.dat' u 1:2 w l lw 1.5 lc rgb '#1f77b4' t 'F (RM-GA)', "
     << d.detect_fitness << " w l dt 3 lc rgb '#d62728' t 'detect threshold'\n"
     << "unset label\nset tmargin 1\nset autoscale y\n"
     << "set ylabel 'x (depth) [mm]'\n"
     << "plot 'docking_plot.dat' u 1:3 w l lw 1.5 lc rgb 'black' t 'true', "
        "'' u 1:7 w l lc rgb '#d62728' t 'estimated', "
        "'' u 1:11 w l dt 2 lc rgb '#2ca02c' t 'desired x_d'\n"
     << "set ylabel 'y (horizontal) [mm]'\n"
     << "plot 'docking_plot.dat' u 1:4 w l lw 1.5 lc rgb 'black' t 'true', "
        "'' u 1:8 w l lc rgb '#d62728' t 'estimated', "
     << d.servo_setpoint.y << " w l dt 2 lc rgb '#2ca02c' t 'set-point'\n"
     << "set ylabel 'z (vertical) [mm]'\n"
     << "plot 'docking_plot.dat' u 1:5 w l lw 1.5 lc rgb 'black' t 'true', "
        "'' u 1:9 w l lc rgb '#d62728' t 'estimated', "
     << d.servo_setpoint.z << " w l dt 2 lc rgb '#2ca02c' t 'set-point'\n"
     << "set ylabel 'yaw [deg]'\nset xlabel 'time [s]'\n"
     << "plot 'docking_plot.dat' u 1:6 w l lw 1.5 lc rgb 'black' t 'true', "
        "'' u 1:10 w l lc rgb '#d62728' t 'estimated', "
     << d.servo_setpoint.yaw * kDeg << " w l dt 2 lc rgb '#2ca02c' t 'set-point'\n"
     << "unset multiplot\n";

  // 3D path: world x, y and height (-z: the ROV world's z points down).
  const Eigen::Vector3d m = scenario.p_world_marker;
  gp << "reset\nset datafile missing NaN\n"
     << "set terminal pngcairo size 1000,800 font 'Sans,10'\n"
     << "set output 'docking_trajectory_3d.png'\n"
     << "set title 'Vehicle path (world frame; height = -z)'\n"
     << "set xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset zlabel 'height -z [mm]' rotate parallel\n"
     << "set grid\nset view 62, 35\nset ticslevel 0\nset key top left\n"
     << "splot 'docking_plot.dat' u 12:13:(-$14) w l lw 2 lc rgb '#1f77b4' t 'vehicle origin', "
        "'' every ::0::0 u 12:13:(-$14) w p pt 7 ps 1.5 lc rgb '#2ca02c' t 'start', "
        "'' every ::"
     << (log.empty() ? 0 : log.size() - 1) << "::" << (log.empty() ? 0 : log.size() - 1)
     << " u 12:13:(-$14) w p pt 9 ps 1.8 lc rgb '#ff7f0e' t 'end', "
     << "'-' u 1:2:3 w p pt 5 ps 2 lc rgb '#d62728' t 'marker'\n"
     << m.x() << " " << m.y() << " " << -m.z() << "\ne\n";
  const std::filesystem::path script = dir / "docking_plots.gp";
  writeTextFile(script, gp.str());
  runGnuplotScript(script);
}

}  // namespace vdock
