#pragma once
// Runs the vdock binary of this build (VDOCK_BINARY) as a user would, for the
// command-line tests: stdout and stderr are captured through files in `dir`.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

namespace vdock::testing {

struct CliRun {
  int exit_code;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline CliRun vdock(const std::string& args, const std::filesystem::path& dir) {
  const std::string cmd = std::string(VDOCK_BINARY) + " " + args + " > " +
                          (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), slurp(dir / "out.txt"), slurp(dir / "err.txt")};
}

// Bad input: a non-zero exit that is not a crash, exactly one line on stderr that
// mentions `mentions`, nothing on stdout.
inline void expectOneLineError(const CliRun& r, const std::string& mentions) {
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.exit_code, 128) << "crashed";
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(mentions), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace vdock::testing
