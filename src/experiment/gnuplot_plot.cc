#include "experiment/gnuplot_plot.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/json_file.h"

namespace vdock {

namespace {

// Single-quoted for /bin/sh.
std::string shellQuoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool gnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

void runGnuplotScript(const std::filesystem::path& script) {
  if (!gnuplotAvailable())
    throw DeviceError("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh) to get " +
                      script.string() + " drawn");
  const std::filesystem::path dir = script.parent_path().empty() ? "." : script.parent_path();
  const std::filesystem::path log = dir / (script.stem().string() + ".gnuplot.log");
  const std::string command = "cd " + shellQuoted(dir.string()) + " && gnuplot " +
                              shellQuoted(script.filename().string()) + " 2> " +
                              shellQuoted(log.filename().string());
  const int rc = std::system(command.c_str());
  if (rc != 0) {
    std::ifstream in(log);
    std::string text, line;
    for (int i = 0; i < 5 && std::getline(in, line); ++i) text += (i ? " | " : "") + line;
    throw DeviceError("gnuplot failed on " + script.string() + ": " + text);
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
}

void writeGnuplotTable(const std::filesystem::path& path, const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows) {
  std::ostringstream out;
  out << "#";
  for (const std::string& c : columns) out << ' ' << c;
  out << '\n';
  char buffer[32];
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (std::isfinite(row[i]))
        std::snprintf(buffer, sizeof buffer, "%.6g", row[i]);
      else
        std::snprintf(buffer, sizeof buffer, "NaN");
      out << (i ? " " : "") << buffer;
    }
    out << '\n';
  }
  writeTextFile(path, out.str());
}

std::string gnuplotQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace vdock
