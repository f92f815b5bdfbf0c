#include "experiment/fitness_map_figure.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/json_file.h"
#include "experiment/gnuplot_plot.h"

namespace vdock {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Point type, colours and size of each kind of mark: colours that read on the palette
// (black to light yellow) and on the key's white, each over an outline of the other shade.
struct MarkStyle {
  int point_type;
  const char* colour;
  const char* outline;
  double size;
};
MarkStyle styleOf(FitnessMapMark::Kind kind) {
  switch (kind) {
    case FitnessMapMark::Kind::kEstimate:
      return {6, "#00d8ff", "#000000", 2.6};  // circle
    case FitnessMapMark::Kind::kPeak:
      return {2, "#000000", "#ffffff", 2.6};  // cross
    case FitnessMapMark::Kind::kTruth:
      return {8, "#20d020", "#000000", 2.4};  // triangle
  }
  return {1, "#000000", "#ffffff", 2};
}

}  // namespace

FitnessMapMark fitnessMapMark(const FitnessMap& map, const MarkerFitness& fitness,
                              const Eigen::Isometry3d& T, FitnessMapMark::Kind kind,
                              const std::string& label) {
  FitnessMapMark m;
  m.kind = kind;
  m.label = label;
  const Eigen::Vector2d uv = fitnessMapCoordinates(map.spec, fitness.model(), T);
  m.u = uv[0];
  m.v = uv[1];
  m.fitness = fitness.evaluate(T).total;
  return m;
}

FitnessMapMark fitnessMapPeakMark(const FitnessMap& map) {
  FitnessMapMark m;
  m.kind = FitnessMapMark::Kind::kPeak;
  m.label = "grid maximum";
  m.u = map.u[map.peak_i];
  m.v = map.v[map.peak_j];
  m.fitness = map.peak.total;
  return m;
}

std::vector<std::string> writeFitnessMapFiles(const std::filesystem::path& dir,
                                              const FitnessMap& map,
                                              const std::vector<FitnessMapMark>& marks,
                                              const FitnessMapFigureOptions& o) {
  const int nu = static_cast<int>(map.u.size()), nv = static_cast<int>(map.v.size());
  std::ostringstream csv, dat;
  csv << map.spec.axes[0].columnName() << "," << map.spec.axes[1].columnName()
      << ",fitness,fitness_hue,fitness_brightness\n";
  dat << "# " << map.spec.axes[0].columnName() << " " << map.spec.axes[1].columnName()
      << " fitness fitness_hue fitness_brightness\n";
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const FitnessValue& f = map.at(i, j);
      const std::string row = num(map.u[i]) + "," + num(map.v[j]) + "," + num(f.total) + "," +
                              num(f.hue) + "," + num(f.brightness);
      csv << row << "\n";
      dat << num(map.u[i]) << " " << num(map.v[j]) << " " << num(f.total) << " " << num(f.hue)
          << " " << num(f.brightness) << "\n";
    }
    dat << "\n";  // gnuplot: one block per row of the grid
  }
  const std::string dat_name = o.stem + ".dat", gp_name = o.stem + ".gp";
  const std::string surface = o.stem + "_surface.png", heat = o.stem + "_heat.png";
  writeTextFile(dir / o.csv_name, csv.str());
  writeTextFile(dir / dat_name, dat.str());

  const std::string ul = o.u_label.empty() ? map.spec.axes[0].label() : o.u_label;
  const std::string vl = o.v_label.empty() ? map.spec.axes[1].label() : o.v_label;
  const std::string un = o.u_name.empty() ? map.spec.axes[0].name : o.u_name;
  const std::string vn = o.v_name.empty() ? map.spec.axes[1].name : o.v_name;
  char peak_line[240];
  std::snprintf(peak_line, sizeof peak_line, "grid maximum F = %.4f at %s = %.4g %s, %s = %.4g %s",
                map.peak.total, un.c_str(), map.u[map.peak_i], map.spec.axes[0].unit(), vn.c_str(),
                map.v[map.peak_j], map.spec.axes[1].unit());
  // Two lines: the caller's title, then the peak ("\n" inside a double-quoted string).
  std::string title = gnuplotQuoted(peak_line);
  if (!o.title.empty()) {
    std::string first = gnuplotQuoted(o.title);
    first.pop_back();
    title = first + "\\n" + title.substr(1);
  }
  double fmax = 0;
  for (const FitnessValue& f : map.values) fmax = std::max(fmax, f.total);
  for (const FitnessMapMark& m : marks) fmax = std::max(fmax, m.fitness);
  const double ztop = std::max(0.1, std::ceil(fmax * 10.0 + 0.5) / 10.0);

  std::ostringstream gp;
  gp << "# The fitness map (" << dat_name << ") as a surface and a heat map; written by vdock.\n";
  gp << "$marks << EOD\n";
  for (const FitnessMapMark& m : marks)
    gp << num(m.u) << " " << num(m.v) << " " << num(m.fitness) << "\n";
  gp << "EOD\n";
  gp << "set palette defined (0 '#000004', 0.25 '#3b0f70', 0.5 '#b5367a', 0.75 '#fb8861', 1 "
        "'#fcfdbf')\n"
     << "set cbrange [0:" << num(ztop) << "]\nset cblabel 'fitness F'\n"
     << "set xrange [" << num(map.u.front()) << ":" << num(map.u.back()) << "]\n"
     << "set yrange [" << num(map.v.front()) << ":" << num(map.v.back()) << "]\n"
     << "set xlabel " << gnuplotQuoted(ul) << "\nset ylabel " << gnuplotQuoted(vl) << "\n"
     << "set title " << title << " noenhanced\n";
  const auto markPlots = [&](bool three_d) {
    std::string s;
    for (size_t k = 0; k < marks.size(); ++k) {
      const MarkStyle st = styleOf(marks[k].kind);
      char label[160];
      std::snprintf(label, sizeof label, "%s (F %.3f)", marks[k].label.c_str(), marks[k].fitness);
      const std::string every = " every ::" + std::to_string(k) + "::" + std::to_string(k);
      const std::string point = " w p pt " + std::to_string(st.point_type) + " ps " + num(st.size);
      if (three_d) {
        // At F, then a dashed line up to a flag at the top of the F axis.
        s += ", $marks u 1:2:3" + every + point + " lw 2 lc rgb '" + st.colour + "' notitle";
        s += ", $marks u 1:2:3:(0):(0):(" + num(ztop) + "-$3)" + every +
             " w vectors nohead lw 1.5 dt 2 lc rgb '#202020' notitle";
      }
      const std::string at = three_d ? "1:2:(" + num(ztop) + ")" : "1:2";
      // An outline under each mark so that it reads on light and dark cells.
      s += ", $marks u " + at + every + point + " lw 5 lc rgb '" + st.outline + "' notitle";
      s += ", $marks u " + at + every + point + " lw 2 lc rgb '" + st.colour + "' t " +
           gnuplotQuoted(label);
    }
    return s;
  };
  // The surface: seed 002 Fig. 13 (II).
  gp << "set terminal pngcairo size 1100,800 font 'Sans,11'\nset output '" << surface << "'\n"
     << "set zlabel 'fitness F' rotate parallel\nset zrange [0:" << num(ztop) << "]\n"
     << "set ticslevel 0\nset view 58, 32\nset grid x y z\nset pm3d depthorder border lc rgb "
        "'#00000000' lw 0.2\n"
     << "set xlabel offset 0,-1\nset ylabel offset 1,-1\n"
     << "set key at screen 0.02, screen 0.9 left top box opaque noenhanced\n"
     << "splot '" << dat_name << "' u 1:2:3 w pm3d notitle" << markPlots(true) << "\n";
  // The heat map: the same seen from straight above.
  gp << "unset pm3d\nunset zlabel\nset xlabel offset 0,0\nset ylabel offset 0,0\n"
     << "set terminal pngcairo size 1000,850 font 'Sans,11'\nset output '" << heat << "'\n"
     << "set grid front lc rgb '#808080'\nset bmargin at screen 0.17\n"
     << "set key at screen 0.5, screen 0.01 center bottom horizontal box opaque noenhanced\n"
     << "plot '" << dat_name << "' u 1:2:3 w image notitle" << markPlots(false) << "\n";
  writeTextFile(dir / gp_name, gp.str());
  if (o.draw) runGnuplotScript(dir / gp_name);
  std::vector<std::string> files = {o.csv_name, dat_name, gp_name};
  if (o.draw) files.insert(files.end(), {surface, heat});
  return files;
}

}  // namespace vdock
