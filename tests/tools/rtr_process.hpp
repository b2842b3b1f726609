#pragma once
// Runs the `rtr` binary under test (RTR_BINARY, set by the test's CMake target) with arguments and
// returns its exit code and its standard output and error, for tests of the command line.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace rtr::test {

struct CommandRun {
  int exit_code;
  std::string out;
};

inline CommandRun rtr(const std::string& args) {
  const std::string cmd = std::string(RTR_BINARY) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace rtr::test
