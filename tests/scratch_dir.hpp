#pragma once
// Scratch folders for tests: TempDir()/rtr_test_<pid>/<name>, one root per test process (other
// checkouts on the machine run the same tests at the same time, and ctest runs each test case in
// a process of its own). The root is removed when the test program ends, unless a test failed:
// then it is kept, and its path printed, so that what the failing test wrote can be looked at.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

namespace rtr::test {

/// This process's scratch root (not created here).
inline const std::filesystem::path& scratchRoot() {
  static const std::filesystem::path root =
      std::filesystem::path(::testing::TempDir()) / ("rtr_test_" + std::to_string(::getpid()));
  return root;
}

/// An empty folder `name` under the scratch root (whatever was there is removed).
inline std::filesystem::path freshScratchDir(const std::string& name) {
  const std::filesystem::path dir = scratchRoot() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Removes the scratch root after the last test when every test passed.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    if (!std::filesystem::exists(scratchRoot(), ec)) return;
    if (::testing::UnitTest::GetInstance()->Failed()) {
      std::cerr << "test scratch kept for inspection: " << scratchRoot().string() << "\n";
      return;
    }
    std::filesystem::remove_all(scratchRoot(), ec);
  }
};

// Registered once per program by whichever test file includes this header first.
inline const bool kScratchCleanupRegistered =
    (::testing::AddGlobalTestEnvironment(new ScratchCleanup), true);

}  // namespace rtr::test
