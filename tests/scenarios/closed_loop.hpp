#pragma once
// Helpers of the closed-loop scenario tests: a per-process scratch directory, a session run and
// file reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sim/scenario.hpp"
#include "sim/session.hpp"
#include "tests/scratch_dir.hpp"

namespace rtr::sim::test {
namespace fs = std::filesystem;

inline const fs::path kRepo = RTR_SOURCE_DIR;

inline fs::path scratch(const std::string& name) {
  // Under the per-process scratch root: removed when every test passed, kept otherwise.
  const fs::path dir = rtr::test::scratchRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

inline std::string readFile(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json readJson(const fs::path& f) { return nlohmann::json::parse(readFile(f)); }

inline SessionResult run(const fs::path& scenario_file, const fs::path& out) {
  const Scenario sc = loadScenario(scenario_file);
  SessionOptions options;
  options.output = out;
  options.software_version = "test";
  return runSession(sc, options);
}

}  // namespace rtr::sim::test
