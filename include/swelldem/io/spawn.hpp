// io/spawn.hpp — other programs started without a shell.
//
// swelldem starts one other program, gnuplot. A command line handed to
// /bin/sh (system, popen) would let a `$`, a backtick or a quote in a path
// become a command. So a program is started by posix_spawnp with its
// arguments as an argv array, each reaching the program byte for byte; no
// shell is ever involved, and a program is found on PATH by the same search
// execvp does. The child starts with an empty signal mask and the default
// action for the signals swelldem blocks (io/interrupt.hpp), reads /dev/null
// and writes stdout and stderr into one pipe that the caller gets back.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace swelldem::io {

struct ProgramResult {
  bool started = false;  // false: the program could not be found or started
  int exit_status = -1;  // the exit status, -1 when it was ended by a signal
  std::string output;    // stdout and stderr together
  bool succeeded() const { return started && exit_status == 0; }
};

// Runs `program` (a name looked up on PATH, or a path) with `args` and waits for it.
ProgramResult run_program(const std::string& program, const std::vector<std::string>& args);

// The executable file `program` would be started from (PATH searched as execvp does), or an empty path.
std::filesystem::path find_program(const std::string& program);

}  // namespace swelldem::io
