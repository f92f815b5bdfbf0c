#include "experiment/seed003_table.h"

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace vdock::experiment {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

class RowReader {
 public:
  RowReader(const std::string& source, int line, const std::map<std::string, size_t>& columns,
            const std::vector<std::string>& cells)
      : source_(source), line_(line), columns_(columns), cells_(cells) {}

  bool has(const std::string& name) const { return columns_.count(name) > 0; }

  const std::string& text(const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) throw InputError(source_, name, "column missing");
    if (it->second >= cells_.size())
      throw InputError(source_, field(name), "value missing (short row)");
    return cells_[it->second];
  }

  std::optional<double> optionalNumber(const std::string& name) const {
    const std::string& t = text(name);
    if (t.empty()) return std::nullopt;
    size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || !std::isfinite(v))
      throw InputError(source_, field(name), "expected a number, got '" + t + "'");
    return v;
  }

  double number(const std::string& name) const {
    const auto v = optionalNumber(name);
    if (!v) throw InputError(source_, field(name), "expected a number, got an empty cell");
    return *v;
  }

  bool flag(const std::string& name) const {
    const std::string& t = text(name);
    if (t == "True" || t == "true" || t == "1") return true;
    if (t == "False" || t == "false" || t == "0") return false;
    throw InputError(source_, field(name), "expected True or False, got '" + t + "'");
  }

  Eigen::Isometry3d pose(const std::string& prefix) const {
    return seedPose(number(prefix + "x_m"), number(prefix + "y_m"), number(prefix + "z_m"),
                    number(prefix + "rx_deg"), number(prefix + "ry_deg"),
                    number(prefix + "rz_deg"));
  }

  std::string field(const std::string& name) const {
    return "line " + std::to_string(line_) + ": " + name;
  }

 private:
  const std::string& source_;
  int line_;
  const std::map<std::string, size_t>& columns_;
  const std::vector<std::string>& cells_;
};

SeedMethodResult methodResult(const RowReader& row, const std::string& method) {
  SeedMethodResult m;
  if (row.has(method + "_x_m")) m.T_base_connector = row.pose(method + "_");
  m.docked = row.flag(method + "_docked");
  if (row.has(method + "_time_s")) {
    m.time_s = row.optionalNumber(method + "_time_s");
    if (m.docked && !m.time_s)
      throw InputError("", row.field(method + "_time_s"), "docked but no time");
  }
  return m;
}

}  // namespace

Eigen::Isometry3d seedPose(double x_m, double y_m, double z_m, double rx_deg, double ry_deg,
                           double rz_deg) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rz_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry_deg * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = 1000.0 * Eigen::Vector3d(x_m, y_m, z_m);
  return T;
}

std::vector<SeedDockingRow> readSeedDockingTable(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(source, "", "cannot open the seed table");
  std::string line;
  if (!std::getline(in, line)) throw InputError(source, "", "empty file (expected a header)");
  std::map<std::string, size_t> columns;
  const auto header = splitCsv(line);
  for (size_t i = 0; i < header.size(); ++i) columns[header[i]] = i;
  for (const char* c : {"no", "target_x_m", "target_y_m", "target_z_m", "target_rx_deg",
                        "target_ry_deg", "target_rz_deg", "opencv_docked", "yolo_docked"})
    if (!columns.count(c)) throw InputError(source, c, "column missing from the header");
  std::vector<SeedDockingRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto cells = splitCsv(line);
    const RowReader row(source, line_no, columns, cells);
    SeedDockingRow r;
    const double no = row.number("no");
    if (no != std::floor(no) || no < 0)
      throw InputError(source, row.field("no"), "expected a row number");
    r.no = static_cast<int>(no);
    r.T_base_connector = row.pose("target_");
    try {
      r.opencv = methodResult(row, "opencv");
      r.yolo = methodResult(row, "yolo");
    } catch (const InputError& e) {
      if (!e.source().empty()) throw;
      throw InputError(source, e.field(), "docked but no time");
    }
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(source, "", "no rows after the header");
  return rows;
}

}  // namespace vdock::experiment
