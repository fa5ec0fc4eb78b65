// io/interrupt.hpp — temporary output removed when a run is interrupted.
//
// A run stopped by Ctrl-C (SIGINT), SIGTERM or SIGHUP must not leave its
// temporary folder behind. A signal handler may only call async-signal-safe
// functions, which rules out walking and deleting a folder tree, and a flag
// set by a handler would have to be polled by every long computation. So the
// cleanup is not done in a handler: install_interrupt_cleanup() blocks these signals in
// the calling thread (call it first in main(), before any other thread
// starts, so that every thread made later inherits the mask) and starts one
// thread that waits for them with sigwait(). That thread runs in an ordinary
// context: it takes the registry's lock, removes every registered temporary
// path (renamed first, since the run's other threads may still be writing
// into it), restores the signal's default action and raises it again, so the
// process ends as killed by that signal (a shell shows 128 + its number). It
// never gives the lock back, so nothing registered can be created again.
// Threads that a library starts before main() (OpenBLAS starts its pool when
// it is loaded) do not have the mask, and a signal sent to the process may be
// delivered to one of them: for them a handler is installed that only hands
// the signal on to the waiting thread (pthread_kill, async-signal-safe).
//
// Whoever creates, moves or removes a registered path does it inside an
// InterruptGuard, which holds the same lock: an interrupt waits until a
// folder is moved into place whole (or not at all) and is never half-way.
// Without install_interrupt_cleanup() (a library user, a test) signals keep
// their usual meaning and the guards cost one uncontended mutex.
//
// A SIGKILL cannot be caught; its leftovers are named so that the next run
// into the same target removes them (see io/output.hpp).
#pragma once

#include <filesystem>
#include <mutex>

namespace swelldem::io {

// Blocks SIGINT, SIGTERM and SIGHUP (those not ignored at start) and starts
// the thread that cleans up and re-raises them. Call once, first in main().
void install_interrupt_cleanup();

// While alive, an interrupt's cleanup waits. Paths added are removed (with
// everything under them) if the process is interrupted; drop() takes a path
// off the list once it is moved into place or removed.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  void add(const std::filesystem::path& temporary);
  void drop(const std::filesystem::path& temporary);

 private:
  std::unique_lock<std::mutex> lock_;
};

}  // namespace swelldem::io
