#include "tools/cli/report.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "tools/cli/command.hpp"

extern char** environ;

namespace rtr::cli {
namespace {

struct ProcessOutcome {
  bool started = false;
  int start_error = 0;  ///< errno of posix_spawnp when not started (ENOENT: no such program)
  int exit_code = -1;   ///< 128 + signal when killed
  std::string stderr_text;
};

/// Runs args[0] (looked up on PATH) with stdout inherited and stderr captured.
ProcessOutcome runCapturingStderr(const std::vector<std::string>& args) {
  int fds[2];
  if (::pipe(fds) != 0)
    throw CommandFailure(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  ProcessOutcome outcome;
  outcome.start_error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  outcome.started = outcome.start_error == 0;
  if (outcome.started) {
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
      if (n > 0) outcome.stderr_text.append(buffer, static_cast<std::size_t>(n));
      if (n == 0 || (n < 0 && errno != EINTR)) break;
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ::close(fds[0]);
  return outcome;
}

std::string pythonInterpreter() {
  if (const char* env = std::getenv("RTR_PYTHON"); env != nullptr && *env != '\0') return env;
  // Debian's interpreter even when another python3 (pyenv, a virtualenv) comes first on PATH.
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

void writeReport(const std::vector<std::filesystem::path>& run_dirs,
                 const std::filesystem::path& out) {
  if (run_dirs.empty()) throw CommandFailure("report: no run directory given");
  // RTR_SOURCE_DIR: the source tree rtr was built from (a compile definition,
  // tools/CMakeLists.txt).
  const std::filesystem::path script =
      std::filesystem::path(RTR_SOURCE_DIR) / "tools/report/report.py";
  if (!std::filesystem::is_regular_file(script)) {
    throw CommandFailure(
        script.string() +
        ": the report script is missing (rtr runs it from the source tree it was built from)");
  }
  const std::string python = pythonInterpreter();
  std::vector<std::string> args{python, script.string(), "-o", out.string(), "--"};
  for (const auto& d : run_dirs) args.push_back(d.string());
  const ProcessOutcome outcome = runCapturingStderr(args);
  if (!outcome.started) {
    throw CommandFailure(
        python + ": cannot run it (" + std::strerror(outcome.start_error) +
        "): the report needs the Debian packages python3 and python3-matplotlib "
        "(apt-get install python3-matplotlib), or RTR_PYTHON set to a python3 that has matplotlib");
  }
  if (outcome.exit_code != 0) {
    const std::string message = trimmed(outcome.stderr_text);
    throw CommandFailure(message.empty() ? script.string() + " failed with exit code " +
                                               std::to_string(outcome.exit_code)
                                         : message);
  }
  std::cerr << outcome.stderr_text;
}

}  // namespace rtr::cli
