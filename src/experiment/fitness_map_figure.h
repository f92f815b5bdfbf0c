#pragma once
// A fitness map (estimate/rmga/fitness_map.h) as files: the grid as CSV, and the two
// figures of `vdock fitness-map` drawn by gnuplot (pngcairo, gnuplot_plot.h):
//   <stem>_surface.png  F over the two axes as a pm3d surface seen from above at an angle,
//                       the style of seed 002's Fig. 13 (II) ("3D graph of fitness
//                       distribution in the x-y plane");
//   <stem>_heat.png     the same seen from straight above, a heat map.
// Both mark the given poses (the estimator's, the grid's maximum, the truth) with a key;
// the surface draws each mark at the height of F at that pose and again as a flag at the
// top of the F axis, joined by a line (a mark under a higher neighbour stays visible).
//
// Files, in `dir` (which must exist), each written atomically: the CSV (one row per grid
// point, columns <axis0 column>, <axis1 column>, fitness, fitness_hue, fitness_brightness;
// rows run along axis 0 first), <stem>.dat (the grid in gnuplot's blocks), <stem>.gp (the
// script: `cd dir && gnuplot <stem>.gp` redraws both PNGs), and the PNGs.

#include <filesystem>
#include <string>
#include <vector>

#include "estimate/rmga/fitness_map.h"

namespace vdock {

struct FitnessMapMark {
  enum class Kind { kEstimate, kPeak, kTruth };
  Kind kind = Kind::kEstimate;
  std::string label;    // the key's text
  double u = 0, v = 0;  // on the map's axes (poseCoordinate)
  double fitness = 0;   // F at the marked pose
};

struct FitnessMapFigureOptions {
  std::string title;             // figure title (a second line gives the peak)
  std::string u_label, v_label;  // axis labels; empty: the axes' label()
  std::string u_name, v_name;    // the axes in the title's peak line; empty: their names
  std::string stem = "fitness_map";
  std::string csv_name = "map.csv";
  bool draw = true;  // run gnuplot (false: data and script only)
};

// Writes the files above and returns their names (relative to dir). Throws DeviceError
// when gnuplot is missing or fails (with draw set).
std::vector<std::string> writeFitnessMapFiles(const std::filesystem::path& dir,
                                              const FitnessMap& map,
                                              const std::vector<FitnessMapMark>& marks,
                                              const FitnessMapFigureOptions& options);

// The marks of a map: the grid maximum, and each pose given (estimate, truth) at its
// coordinates on the map's axes with F evaluated there.
FitnessMapMark fitnessMapMark(const FitnessMap& map, const MarkerFitness& fitness,
                              const Eigen::Isometry3d& T_left_marker, FitnessMapMark::Kind kind,
                              const std::string& label);
FitnessMapMark fitnessMapPeakMark(const FitnessMap& map);

}  // namespace vdock
