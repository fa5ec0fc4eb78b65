// The distribution layer over MPI (distribute/distribute.hpp), the only file that calls MPI.
//
// Each rank runs its members on a pool of `threads` worker threads; the rank's main thread alone
// talks to the other ranks (MPI_THREAD_FUNNELED). Dynamic assignment: every worker slot asks rank
// 0 for an index, runs it, sends the result and asks again; rank 0's own slots take theirs from
// the same counter. Static assignment: rank r runs the indices i with i mod P = r. Either way a
// result goes to rank 0 as soon as it is made. Messages: CONTROL (rank 0 to the others: go on with
// the bytes shared, the next call of a series with its inputs, the series' end, or rank 0 failed
// with an exit code), REQUEST (empty), ASSIGN (an index, or -1 when none is left), RESULT (index,
// kind, bytes), DONE (the rank has sent everything).
#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

#include <fmt/format.h>

#include "swelldem/distribute/distribute.hpp"
#include "swelldem/error.hpp"
#include "swelldem/distribute/parallel.hpp"

namespace swelldem::distribute {
namespace {

constexpr int kRequest = 1, kAssign = 2, kResult = 3, kDone = 4, kControl = 5;
constexpr auto kPoll = std::chrono::milliseconds(1);  // a main thread looks for messages this often

enum class Schedule { dynamic, static_cyclic };

Schedule schedule() {
  const char* s = std::getenv("SWELLDEM_MPI_SCHEDULE");
  if (s == nullptr || std::string_view(s) == "dynamic") return Schedule::dynamic;
  if (std::string_view(s) == "static") return Schedule::static_cyclic;
  throw InputError(fmt::format("SWELLDEM_MPI_SCHEDULE must be dynamic or static, got '{}'", s));
}

// What one member left: its result's bytes, or the error it threw (kind 1 input, 2 numerical,
// 3 other; `error` is set where it was thrown).
struct Outcome {
  std::size_t index = 0;
  int kind = 0;
  std::string bytes;  // the result, or the error's message
  std::exception_ptr error;
};

Outcome run_one(const Task& task, std::size_t i) {
  Outcome o{i, 0, {}, nullptr};
  try {
    o.bytes = task(i);
  } catch (const InputError& e) {
    o = {i, 1, e.what(), std::current_exception()};
  } catch (const NumericalError& e) {
    o = {i, 2, e.what(), std::current_exception()};
  } catch (const std::exception& e) {
    o = {i, 3, e.what(), std::current_exception()};
  }
  return o;
}

// Worker threads fed with indices by the main thread; finished outcomes are collected with take(),
// which wakes the main thread as soon as one is ready.
class Pool {
 public:
  Pool(int threads, const Task& task) : task_(task) {
    for (int t = 0; t < std::max(1, threads); ++t) threads_.emplace_back([this] { work(); });
  }
  ~Pool() {
    close();
    for (auto& t : threads_) t.join();
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  int size() const { return static_cast<int>(threads_.size()); }
  void give(std::size_t i) {
    const std::lock_guard<std::mutex> lock(m_);
    queue_.push_back(i);
    cv_.notify_one();
  }
  void close() {
    const std::lock_guard<std::mutex> lock(m_);
    closed_ = true;
    cv_.notify_all();
  }
  // The outcomes finished since the last call, waiting up to `wait` for one.
  std::vector<Outcome> take(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(m_);
    finished_cv_.wait_for(lock, wait, [this] { return !finished_.empty(); });
    return std::exchange(finished_, {});
  }

 private:
  void work() {
    in_parallel_runs() = true;  // members of a multi-rank job run side by side: one engine thread each
    for (;;) {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [this] { return closed_ || !queue_.empty(); });
      if (queue_.empty()) return;
      const std::size_t i = queue_.front();
      queue_.pop_front();
      lock.unlock();
      Outcome o = run_one(task_, i);
      lock.lock();
      finished_.push_back(std::move(o));
      finished_cv_.notify_one();
    }
  }
  const Task& task_;
  std::mutex m_;
  std::condition_variable cv_, finished_cv_;
  std::deque<std::size_t> queue_;
  std::vector<Outcome> finished_;
  bool closed_ = false;
  std::vector<std::thread> threads_;
};

// RESULT message: 8 bytes index, 1 byte kind, then the bytes.
std::string encode(const Outcome& o) {
  std::string s(9, '\0');
  const std::uint64_t i = o.index;
  std::memcpy(s.data(), &i, 8);
  s[8] = static_cast<char>(o.kind);
  return s + o.bytes;
}

Outcome decode(const std::string& s) {
  std::uint64_t i = 0;
  std::memcpy(&i, s.data(), 8);
  return {static_cast<std::size_t>(i), static_cast<int>(s[8]), s.substr(9), nullptr};
}

std::exception_ptr rebuilt_error(const Outcome& o) {
  if (o.error) return o.error;
  if (o.kind == 1) return std::make_exception_ptr(InputError(o.bytes));
  if (o.kind == 2) return std::make_exception_ptr(NumericalError(o.bytes));
  return std::make_exception_ptr(std::runtime_error(o.bytes));
}

void send_bytes(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::string receive_bytes(const MPI_Status& st) {
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  std::string s(static_cast<std::size_t>(count), '\0');
  MPI_Recv(s.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}

// Where this rank stands in the run: rank 0 tells the others to go on, or that it failed, each
// time they wait for it (CONTROL: a 4-byte exit code, 0 to go on, then the bytes shared).
struct RunState {
  bool in_members = false;  // inside a call of run_members (from its first message on)
  bool released = false;    // rank 0: every other rank has finished its members and ended
};
RunState& state() {
  static RunState p;
  return p;
}

void send_control(int code, const std::string& bytes) {
  std::string s(4, '\0');
  const std::int32_t c = code;
  std::memcpy(s.data(), &c, 4);
  s += bytes;
  for (int r = 1; r < ranks(); ++r) send_bytes(s, r, kControl);
}

// Another rank: rank 0's next CONTROL message, waited for by polling.
std::pair<int, std::string> receive_control() {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(0, kControl, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    std::this_thread::sleep_for(kPoll);
  }
  const std::string s = receive_bytes(st);
  std::int32_t c = 0;
  std::memcpy(&c, s.data(), 4);
  return {c, s.substr(4)};
}

// Another rank: the bytes rank 0 sends with its go-ahead; RootFailed when rank 0 failed instead.
std::string go_ahead() {
  auto [code, bytes] = receive_control();
  if (code != 0) throw RootFailed{code};
  return bytes;
}

// Rank 0: hands out indices (dynamic), runs its own share, collects every outcome.
class Collector {
 public:
  Collector(std::size_t n, const Done& done) : outcomes_(n), have_(n, false), done_(done) {}
  std::size_t next = 0;  // dynamic: the next index to hand out
  void store(Outcome o) {
    if (o.index >= outcomes_.size() || have_[o.index]) throw std::logic_error("a member's result arrived twice");
    have_[o.index] = true;
    outcomes_[o.index] = std::move(o);
    ++received_;
    if (done_) done_(received_, outcomes_.size());
  }
  // Answers one message from another rank; false when there was none.
  bool serve(int& finished_ranks) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    const std::string body = receive_bytes(st);
    if (st.MPI_TAG == kRequest) {
      const std::int64_t i = next < outcomes_.size() ? static_cast<std::int64_t>(next++) : -1;
      MPI_Send(&i, 1, MPI_INT64_T, st.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
    } else if (st.MPI_TAG == kResult) {
      store(decode(body));
    } else if (st.MPI_TAG == kDone) {
      ++finished_ranks;
    }
    return true;
  }
  bool complete() const { return received_ == outcomes_.size(); }
  std::vector<std::string> results() {
    for (const auto& o : outcomes_)
      if (o.kind != 0) std::rethrow_exception(rebuilt_error(o));  // the lowest index first
    std::vector<std::string> r;
    for (auto& o : outcomes_) r.push_back(std::move(o.bytes));
    return r;
  }

 private:
  std::vector<Outcome> outcomes_;
  std::vector<bool> have_;
  std::size_t received_ = 0;
  const Done& done_;
};

// `last`: the other ranks end after this call (a single call, not one of a series).
std::vector<std::string> run_root(std::size_t n, int threads, const Task& task, const Done& done, Schedule how, bool last) {
  Collector c(n, done);
  Pool pool(threads, task);
  int busy = 0, finished_ranks = 0;
  if (how == Schedule::static_cyclic) {
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(ranks())) pool.give(i);
    pool.close();
  }
  while (!c.complete() || finished_ranks < ranks() - 1) {
    if (how == Schedule::dynamic) {
      for (; busy < pool.size() && c.next < n; ++busy) pool.give(c.next++);
      if (c.next >= n) pool.close();
    }
    for (auto& o : pool.take(kPoll)) {
      c.store(std::move(o));
      --busy;
    }
    while (c.serve(finished_ranks)) {
    }
  }
  if (last) state().released = true;
  state().in_members = false;  // a series: the other ranks wait for the next call again
  return c.results();  // a member's error is thrown here, once every rank is done
}

// Another rank: runs what it is given (dynamic) or owns (static), sends each outcome to rank 0.
void run_other(std::size_t n, int threads, const Task& task, Schedule how) {
  Pool pool(threads, task);
  const std::int64_t none = -1;
  std::size_t given = 0, sent = 0;
  int open_slots = 0;
  if (how == Schedule::static_cyclic) {
    for (auto i = static_cast<std::size_t>(rank()); i < n; i += static_cast<std::size_t>(ranks()), ++given) pool.give(i);
    pool.close();
  } else {
    for (; open_slots < pool.size(); ++open_slots) MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
  }
  while (how == Schedule::dynamic ? open_slots > 0 || sent < given : sent < given) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, kAssign, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      std::int64_t i = none;
      MPI_Recv(&i, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (i == none) {
        --open_slots;
      } else {
        pool.give(static_cast<std::size_t>(i));
        ++given;
      }
      continue;
    }
    for (const auto& o : pool.take(kPoll)) {
      send_bytes(encode(o), 0, kResult);
      ++sent;
      if (how == Schedule::dynamic) MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
    }
  }
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kDone, MPI_COMM_WORLD);
}

// A library user that made no Session (a test) is one rank.
bool started() {
  int yes = 0;
  MPI_Initialized(&yes);
  return yes != 0;
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "swelldem: the MPI library does not allow threads (MPI_THREAD_FUNNELED)\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

Session::~Session() { MPI_Finalize(); }

bool mpi_build() { return true; }

int rank() {
  int v = 0;
  if (started()) MPI_Comm_rank(MPI_COMM_WORLD, &v);
  return v;
}

namespace {
bool alone = false;  // rank0_alone() was called
}  // namespace

int ranks() {
  int v = 1;
  if (started() && !alone) MPI_Comm_size(MPI_COMM_WORLD, &v);
  return v;
}

void rank0_alone() { alone = true; }

std::vector<std::string> run_members(std::size_t n, int threads, const Task& task, const Done& done) {
  const Schedule how = schedule();
  if (ranks() == 1) return run_members_here(n, threads, task, done);  // as without MPI
  if (!is_root()) {
    go_ahead();
    state().in_members = true;
    run_other(n, threads, task, how);
    throw RankFinished{};
  }
  send_control(0, {});
  state().in_members = true;
  return run_root(n, threads, task, done, how, true);
}

namespace {

// A series' CONTROL bytes: 1 byte, 'c' (a call: then 8 bytes n and the inputs) or 'e' (the end).
std::string call_message(std::size_t n, const std::string& inputs) {
  std::string s(9, 'c');
  const std::uint64_t v = n;
  std::memcpy(s.data() + 1, &v, 8);
  return s + inputs;
}

}  // namespace

std::vector<std::string> run_members(std::size_t n, int threads, const std::string& inputs, const TaskOf& make,
                                     const Done& done) {
  const Schedule how = schedule();
  const Task task = make(inputs);
  if (ranks() == 1) return run_members_here(n, threads, task, done);
  if (!is_root()) throw std::logic_error("a call of a series made on a rank other than 0 (it serves them)");
  send_control(0, call_message(n, inputs));
  state().in_members = true;
  return run_root(n, threads, task, done, how, false);
}

void serve_calls(int threads, const TaskOf& make) {
  if (ranks() == 1 || is_root()) throw std::logic_error("serve_calls on rank 0: it makes the calls");
  for (;;) {
    const std::string m = go_ahead();  // RootFailed when rank 0 failed instead
    if (m.size() == 1 && m[0] == 'e') throw RankFinished{};
    if (m.size() < 9 || m[0] != 'c') throw std::logic_error("rank 0 sent a message that is not a call of a series");
    std::uint64_t n = 0;
    std::memcpy(&n, m.data() + 1, 8);
    state().in_members = true;
    const Task task = make(m.substr(9));
    run_other(static_cast<std::size_t>(n), threads, task, schedule());
    state().in_members = false;
  }
}

void end_calls() {
  if (ranks() == 1 || state().released) return;
  if (!is_root()) throw std::logic_error("end_calls on a rank other than 0 (it serves the calls)");
  send_control(0, "e");
  state().released = true;
}

std::string from_root(const std::string& bytes) {
  if (ranks() == 1) return bytes;
  if (!is_root()) return go_ahead();
  send_control(0, bytes);
  return bytes;
}

AfterFailure after_failure(int code) {
  if (ranks() == 1) return AfterFailure::report;
  RunState& p = state();
  if (is_root()) {
    if (p.released) return AfterFailure::report;
    if (p.in_members) return AfterFailure::report_and_abort;
    send_control(code, {});  // every other rank waits for rank 0 (or will): it ends with RootFailed
    return AfterFailure::report;
  }
  if (p.in_members) return AfterFailure::report_and_abort;
  // Failed before its members: rank 0 has failed the same way (it tells so), or went on without it.
  return receive_control().first != 0 ? AfterFailure::quiet : AfterFailure::report_and_abort;
}

void abort_job(int code) {
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

}  // namespace swelldem::distribute
