// dem/worker_team.hpp — a few threads that run the loops of one engine's step together.
//
// The engine splits its force loop, kicks and drift over T threads: run(task) calls task(t, T)
// on threads t = 0 .. T-1 (t = 0 is the calling thread) and returns when every call has
// returned. How the work is split is the caller's business; the engine splits so that no result
// depends on T (every sum has one fixed order, see engine.cpp). Between two calls the workers
// spin for a few tens of microseconds (the serial gaps inside a step are shorter than a sleep
// and a wake-up), then sleep on an atomic wait. A team of one thread starts no thread and runs
// the task inline. A copy of a team has threads of its own (an Engine copy must not share
// workers with the original). Tasks must not throw.
#pragma once

#include <cstddef>
#include <memory>
#include <utility>

namespace swelldem::dem {

// Part t of T of [0, count): contiguous, in order, sizes differing by at most one (how the engine
// shares out chunks and blocks among a team's threads).
inline std::pair<std::size_t, std::size_t> share_of(std::size_t count, int t, int T) {
  const auto t_ = static_cast<std::size_t>(t), T_ = static_cast<std::size_t>(T);
  return {count * t_ / T_, count * (t_ + 1) / T_};
}

class WorkerTeam {
 public:
  explicit WorkerTeam(int threads = 1);
  WorkerTeam(const WorkerTeam& other) : WorkerTeam(other.size()) {}
  WorkerTeam& operator=(const WorkerTeam& other);
  WorkerTeam(WorkerTeam&& other) noexcept;
  WorkerTeam& operator=(WorkerTeam&& other) noexcept;
  ~WorkerTeam();

  int size() const { return size_; }

  // Calls task(t, size()) for every t in [0, size()), concurrently; returns when all are done.
  template <class Task>
  void run(Task& task) {
    if (size_ == 1) {
      task(0, 1);
      return;
    }
    dispatch([](void* context, int t, int threads) { (*static_cast<Task*>(context))(t, threads); }, &task);
  }

 private:
  struct Shared;
  void dispatch(void (*function)(void*, int, int), void* context);
  void stop();

  std::unique_ptr<Shared> shared_;  // null when size_ == 1
  int size_ = 1;
};

}  // namespace swelldem::dem
