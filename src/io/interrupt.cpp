#include "swelldem/io/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace swelldem::io {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<fs::path> paths;
};

// Never destroyed: the cleanup thread may still use it while the process exits.
Registry& registry() {
  static Registry* r = new Registry;
  return *r;
}

thread_local int guards_held = 0;

// Removes a folder that another thread may still be writing into: renamed first, so that no new
// file can be opened under its old name, then removed until nothing is left (a file opened just
// before the rename makes one pass fail with "not empty"). The new name keeps the old one as its
// prefix: if the process dies meanwhile, the next run's leftover cleanup still recognises it.
void remove_while_written(const fs::path& p) {
  std::error_code ec;
  fs::path doomed = p;
  doomed += "-interrupted";
  fs::rename(p, doomed, ec);
  if (ec) doomed = p;
  for (int pass = 0; pass < 100 && fs::exists(fs::symlink_status(doomed, ec)); ++pass) {
    fs::remove_all(doomed, ec);
    if (ec) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

[[noreturn]] void clean_up_and_reraise(int sig) {
  registry().mutex.lock();  // never unlocked: nothing registered is created again
  for (const auto& p : registry().paths) remove_while_written(p);
  std::signal(sig, SIG_DFL);
  sigset_t one;
  sigemptyset(&one);
  sigaddset(&one, sig);
  pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
  std::raise(sig);
  ::_exit(128 + sig);  // only if the default action did not end the process
}

// The cleanup thread; set before forward_to_cleanup() is installed.
pthread_t cleanup_thread;

// The handler, for a signal delivered to a thread that does not block it (one that a library
// started before main(), e.g. a BLAS thread pool): hands it on to the cleanup thread, which waits
// for it in sigwait(). pthread_kill is async-signal-safe.
void forward_to_cleanup(int sig) { pthread_kill(cleanup_thread, sig); }

// At exit, wait for a cleanup already under way instead of cutting it short.
void wait_for_cleanup_at_exit() {
  if (guards_held == 0) registry().mutex.lock();
}

}  // namespace

void install_interrupt_cleanup() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler != SIG_IGN) sigaddset(&set, sig);
  }
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::atexit(wait_for_cleanup_at_exit);
  std::thread waiter([set] {
    int sig = 0;
    if (sigwait(&set, &sig) == 0) clean_up_and_reraise(sig);
  });
  cleanup_thread = waiter.native_handle();
  waiter.detach();
  struct sigaction forward {};
  forward.sa_handler = forward_to_cleanup;
  forward.sa_flags = SA_RESTART;
  sigfillset(&forward.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP})
    if (sigismember(&set, sig) == 1) sigaction(sig, &forward, nullptr);
}

InterruptGuard::InterruptGuard() : lock_(registry().mutex) { ++guards_held; }

InterruptGuard::~InterruptGuard() { --guards_held; }

void InterruptGuard::add(const fs::path& temporary) { registry().paths.push_back(temporary); }

void InterruptGuard::drop(const fs::path& temporary) {
  auto& paths = registry().paths;
  paths.erase(std::remove(paths.begin(), paths.end(), temporary), paths.end());
}

}  // namespace swelldem::io
