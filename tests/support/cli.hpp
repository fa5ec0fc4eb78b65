// tests/support/cli.hpp — runs the built `swelldem` program for CLI tests.
// SWELLDEM_CLI (path of the binary) and SWELLDEM_TEST_TMP (a scratch folder)
// are set by tests/CMakeLists.txt. The environment variable SWELLDEM_TEST_CLI,
// when set, names another binary to run instead (e.g. an older build, to see
// a test fail before a fix).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace swelldem::test {

inline std::string cli_path() {
  const char* other = std::getenv("SWELLDEM_TEST_CLI");
  return other != nullptr && *other != '\0' ? other : SWELLDEM_CLI;
}

struct CliResult {
  int status;       // exit code, -1 if killed
  std::string out;  // stdout and stderr together
};

// Runs any shell command, stdout and stderr together.
inline CliResult run_command(const std::string& command) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int st = ::pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// Runs the program with `args` (a shell command line's arguments).
inline CliResult run_cli(const std::string& args) { return run_command(cli_path() + " " + args); }

// A fresh, empty scratch folder for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(SWELLDEM_TEST_TMP) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Starts the program without waiting and without a shell (one argument per element), stdout and
// stderr into `log`, with SIGINT, SIGTERM and SIGHUP at their default action and unblocked, whatever
// the test runner ignores or blocks (a background job ignores SIGINT).
inline pid_t spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> all{cli_path()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &files, &attr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return pid;
}

struct Ended {
  int code = -1;    // exit code, -1 if ended by a signal
  int signal = 0;   // the signal that ended it, 0 if it exited
};

inline Ended wait_cli(pid_t pid) {
  int st = 0;
  if (::waitpid(pid, &st, 0) != pid) return {};
  if (WIFEXITED(st)) return {WEXITSTATUS(st), 0};
  return {-1, WIFSIGNALED(st) ? WTERMSIG(st) : 0};
}

}  // namespace swelldem::test
