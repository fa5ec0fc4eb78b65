// distribute/parallel.hpp — independent runs spread over threads, deterministically.
//
// Force sweeps and uncertainty ensembles are sets of independent DEM runs.
// parallel_for runs task(i) for every i on a few std::threads; each task
// writes only its own result slot, so the outcome is the same whatever the
// thread count (same inputs, same bits). Work is handed out by an atomic
// counter, so a slow run does not hold up the others. While a task runs on one of several
// threads, in_parallel_runs() is true: a DEM engine asked to choose its own thread count then
// takes one (the cores are already busy with runs).
#pragma once

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace swelldem {

// Threads to use when the user did not say: the cores this process may run on (its CPU affinity,
// which mpirun and Slurm narrow to a rank's share), else the machine's.
inline int default_threads() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// True on the threads of a parallel_for that uses more than one.
inline bool& in_parallel_runs() {
  thread_local bool inside = false;
  return inside;
}

// Calls task(i) for i in [0, n) on at most `threads` threads. If tasks throw,
// the exception of the lowest i is rethrown after every thread has joined.
template <class Task>
void parallel_for(std::size_t n, int threads, Task&& task) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const auto count = static_cast<std::size_t>(std::clamp(threads, 1, static_cast<int>(std::max<std::size_t>(n, 1))));
  auto worker = [&] {
    const bool outer = in_parallel_runs();
    in_parallel_runs() = outer || count > 1;
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    in_parallel_runs() = outer;
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace swelldem
