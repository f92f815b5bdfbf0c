#pragma once
// Runs gnuplot on a script that vdock wrote (PNG figures with the pngcairo terminal).
//
// The pattern for every figure: write the data as a whitespace table (writeGnuplotTable)
// and a .gp script beside it whose paths are relative to that folder, then
// runGnuplotScript(script): gnuplot runs in the script's folder, so the folder can be
// moved and the script re-run by hand (`cd DIR && gnuplot fig.gp`).

#include <filesystem>
#include <string>
#include <vector>

namespace vdock {

// True when a `gnuplot` executable is on PATH.
bool gnuplotAvailable();

// Runs `gnuplot script` in the script's folder. Throws DeviceError when gnuplot is missing
// ("gnuplot not found on PATH: install gnuplot-nox (scripts/setup.sh)") or when it fails
// (with the first lines of its error output).
void runGnuplotScript(const std::filesystem::path& script);

// A table for gnuplot: a "# col1 col2 ..." header line, then one line per row with the
// values separated by spaces; non-finite values are written as NaN (gnuplot: missing).
void writeGnuplotTable(const std::filesystem::path& path, const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows);

// A string as a gnuplot string literal (double quotes, escaped).
std::string gnuplotQuoted(const std::string& text);

}  // namespace vdock
