// The engine's worker threads (see worker_team.hpp): a generation counter announces a task, a
// pending counter reports the end of it; both are spun on briefly, then waited on.
#include "swelldem/dem/worker_team.hpp"

#include <atomic>
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

#include "swelldem/error.hpp"

namespace swelldem::dem {
namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Pause instructions before a waiting thread sleeps: some tens of microseconds.
constexpr int kSpins = 1 << 12;

// Waits until `value` differs from `old`: spins, then sleeps on the atomic.
template <class T>
T wait_change(const std::atomic<T>& value, T old) {
  for (int spin = 0;; ++spin) {
    const T now = value.load(std::memory_order_acquire);
    if (now != old) return now;
    if (spin < kSpins) cpu_relax();
    else value.wait(old, std::memory_order_acquire);
  }
}

}  // namespace

struct WorkerTeam::Shared {
  std::atomic<std::uint32_t> generation{0};  // +1 per task handed out (wraps)
  std::atomic<int> pending{0};               // workers still on the current task
  bool stopping = false;                     // written before the last generation bump
  void (*function)(void*, int, int) = nullptr;
  void* context = nullptr;
  int size = 1;
  std::vector<std::thread> threads;

  void work(int t) {
    std::uint32_t seen = 0;
    for (;;) {
      seen = wait_change(generation, seen);
      if (stopping) return;
      function(context, t, size);
      if (pending.fetch_sub(1, std::memory_order_acq_rel) == 1) pending.notify_one();
    }
  }
};

WorkerTeam::WorkerTeam(int threads) : size_(threads) {
  if (threads < 1) throw InputError("a worker team needs at least one thread");
  if (threads == 1) return;
  shared_ = std::make_unique<Shared>();
  shared_->size = threads;
  for (int t = 1; t < threads; ++t) shared_->threads.emplace_back([s = shared_.get(), t] { s->work(t); });
}

WorkerTeam& WorkerTeam::operator=(const WorkerTeam& other) {
  if (this != &other) *this = WorkerTeam(other.size());
  return *this;
}

WorkerTeam::WorkerTeam(WorkerTeam&& other) noexcept
    : shared_(std::move(other.shared_)), size_(std::exchange(other.size_, 1)) {}

WorkerTeam& WorkerTeam::operator=(WorkerTeam&& other) noexcept {
  if (this != &other) {
    stop();
    shared_ = std::move(other.shared_);
    size_ = std::exchange(other.size_, 1);
  }
  return *this;
}

WorkerTeam::~WorkerTeam() { stop(); }

void WorkerTeam::stop() {
  if (!shared_) return;
  shared_->stopping = true;
  shared_->generation.fetch_add(1, std::memory_order_release);
  shared_->generation.notify_all();
  for (auto& th : shared_->threads) th.join();
  shared_.reset();
  size_ = 1;
}

void WorkerTeam::dispatch(void (*function)(void*, int, int), void* context) {
  Shared& s = *shared_;
  s.function = function;
  s.context = context;
  s.pending.store(s.size - 1, std::memory_order_relaxed);
  s.generation.fetch_add(1, std::memory_order_release);
  s.generation.notify_all();
  function(context, 0, s.size);
  for (int left = s.pending.load(std::memory_order_acquire); left != 0;) left = wait_change(s.pending, left);
}

}  // namespace swelldem::dem
