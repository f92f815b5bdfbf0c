#pragma once
// Test helpers: a seed derived from the running test's name, so that a failing case
// replays exactly (PoseLib's habit), and a scratch directory per test and build.

#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace vdock::testing {

inline uint64_t seedFromTestName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

// TMP/vdock_tests/BUILD/SUITE_NAME, BUILD a hash of the test executable's path: two builds
// on one machine running the same test at once do not share (and clobber) its files.
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::error_code ec;
  const std::string exe = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : exe) h = (h ^ c) * 1099511628211ull;
  auto dir = std::filesystem::temp_directory_path() / "vdock_tests" /
             std::to_string(h % 1000000007) /
             (std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vdock::testing
