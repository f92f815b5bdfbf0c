#pragma once
// Test helpers: a seed derived from the running test's name, so that a failing case
// replays exactly (PoseLib's habit), and a scratch directory per test.

#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace vdock::testing {

inline uint64_t seedFromTestName() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "vdock_tests" /
             (std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vdock::testing
