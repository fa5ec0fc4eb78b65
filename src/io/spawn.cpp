#include "swelldem/io/spawn.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <string_view>

extern char** environ;

namespace swelldem::io {
namespace {

// The spawn attributes: every signal unblocked and the interrupt signals at their default action.
struct SpawnAttributes {
  posix_spawnattr_t attr{};
  SpawnAttributes() {
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&defaults, sig);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  }
  ~SpawnAttributes() { posix_spawnattr_destroy(&attr); }
};

// stdin from /dev/null, stdout and stderr into the pipe's write end.
struct SpawnFiles {
  posix_spawn_file_actions_t actions{};
  explicit SpawnFiles(const std::array<int, 2>& pipe_fds) {
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
  }
  ~SpawnFiles() { posix_spawn_file_actions_destroy(&actions); }
};

std::string read_until_end(int fd) {
  std::string text;
  std::array<char, 4096> buf{};
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n > 0)
      text.append(buf.data(), static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR)
      return text;
  }
}

}  // namespace

ProgramResult run_program(const std::string& program, const std::vector<std::string>& args) {
  ProgramResult result;
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::array<int, 2> fds{};
  if (::pipe2(fds.data(), O_CLOEXEC) != 0) return result;
  pid_t pid = 0;
  {
    const SpawnAttributes attributes;
    const SpawnFiles files(fds);
    result.started = ::posix_spawnp(&pid, program.c_str(), &files.actions, &attributes.attr, argv.data(), environ) == 0;
  }
  ::close(fds[1]);
  if (result.started) result.output = read_until_end(fds[0]);
  ::close(fds[0]);
  if (!result.started) return result;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  // posix_spawnp reports a program it could not execute as exit status 127 of the child.
  if (result.exit_status == 127 && find_program(program).empty()) result.started = false;
  return result;
}

std::filesystem::path find_program(const std::string& program) {
  if (program.empty()) return {};
  auto executable = [](const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.find('/') != std::string::npos) return executable(program) ? std::filesystem::path(program) : std::filesystem::path();
  const char* env = std::getenv("PATH");
  const std::string_view path = env != nullptr ? env : "/usr/local/bin:/usr/bin:/bin";
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const std::string dir(path.substr(start, end - start));
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (executable(candidate)) return candidate;
    start = end + 1;
  }
  return {};
}

}  // namespace swelldem::io
