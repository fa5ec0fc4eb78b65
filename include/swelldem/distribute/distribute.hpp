// distribute/distribute.hpp — independent members spread over MPI ranks and their threads, gathered on rank 0.
//
// An ensemble, a force sweep and a set of packings are lists of independent runs. run_members()
// has the shape of parallel_for: it calls task(i) for the indices this rank owns, each rank on its
// own `threads` threads, and hands rank 0 every index's result in index order. A result is keyed
// by its index, never by the rank or thread that made it, and crosses between ranks as bytes
// (MessagePack of a JSON value, doubles bit for bit), so a run gives the same bits on any number
// of ranks and threads. Without MPI (the default build) and on one rank it is parallel_for; the
// results pass through the same encoding, so every build takes the same path through the
// caller's code.
//
// Built with -DSWELLDEM_MPI=ON, the calls to MPI live in src/distribute_mpi.cpp alone. Rank 0
// hands out the indices on request (dynamic assignment: a slow member does not hold the others
// up; SWELLDEM_MPI_SCHEDULE=static gives rank r the indices i with i mod P = r) and collects the
// results as they arrive. Only the main thread of a rank calls MPI, and it waits by polling with
// short sleeps, so a rank that waits leaves its core to the rank that computes.
//
// Only rank 0 goes on past a single run_members(): on the other ranks it ends by throwing RankFinished,
// which main() turns into a quiet exit, so those ranks never reach the code that writes outputs
// or prints results; a command claims its output folder on rank 0 alone (is_root()).
//
// A job whose later members depend on what rank 0 made of the earlier ones (rounds of a design,
// each placed by the previous rounds' results) is a series of calls. The other ranks do not
// follow rank 0's computation between the calls: each one, once it holds what every member needs
// (the scene, the packings), enters serve_calls() and from then on runs only members. Each call
// of the series carries its task's inputs as bytes (what differs from call to call: the runs'
// parameters); rank 0 sends them with the call and every rank, rank 0 too, makes the call's task
// from those same bytes with the same function (TaskOf), so a member gives the same bits wherever
// it runs. The other ranks serve every call in order until rank 0 says the series is over
// (end_calls(): they end with RankFinished). Sending the inputs, rather than having every rank
// repeat rank 0's computation, keeps the other ranks' cores for members and cannot let a rank
// drift from rank 0 (a different thread count or CPU changing a bit of a sampler's result).
//
// Errors, for a single call and for every call of a series alike. An exception thrown by a task
// (an input or numerical error, not a guard stop, which a task returns as its result) is carried
// to rank 0 and rethrown there, the lowest index first, as parallel_for does. An error on rank 0
// while the other ranks wait for it (before the members, or between two calls of a series: bad
// input, an output folder refused on rank 0, a fit or a round that fails) ends every rank in order
// with rank 0's exit code (after_failure). A rank that dies is MPI's to report: mpirun ends every
// rank (rank 0 by SIGTERM, whose cleanup removes its staged output), and since rank 0 writes only
// after every result has arrived, nothing is written.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "swelldem/distribute/parallel.hpp"

namespace swelldem::distribute {

// MPI for the life of the program: made first in main() (before any thread starts) and ended when
// it goes out of scope. Nothing without MPI.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

bool mpi_build();  // built with -DSWELLDEM_MPI=ON
int rank();        // this process's rank (0 without MPI)
int ranks();       // ranks in the job (1 without MPI)
inline bool is_root() { return rank() == 0; }
// On rank 0, for a command that is not distributed: the other ranks end at once and leave it, and
// from now on this job is rank 0 alone (ranks() is 1).
void rank0_alone();

// Thrown on ranks other than 0 once their part of a run is done (see above). Not a
// std::exception, so no error handler takes it for a failure.
struct RankFinished {};

// Thrown on ranks other than 0, where they wait for rank 0 (run_members, from_root, serve_calls),
// when rank 0 failed before it handed out the members (an input refused, an output folder taken,
// the fit failed) or between two calls of a series (a member's error included): rank 0 reports
// the error; this rank ends quietly with rank 0's exit code.
struct RootFailed {
  int code;
};

// What main() does with a run that failed on this rank with exit code `code` (not 0), so that no
// rank is left waiting. Rank 0 before the members or between two calls of a series: tells the
// others (they end with RootFailed) and reports. Another rank before the members (or between two
// calls): learns whether rank 0 failed too (then rank 0 has reported it: quiet) or went on
// without it (report and abort). Any rank during the members (an error outside the members'
// tasks, which are carried to rank 0): report and abort. Without MPI, on one rank and after the
// members (of a single call, or once end_calls() let the series go): report.
enum class AfterFailure { report, quiet, report_and_abort };
AfterFailure after_failure(int code);
// Ends every rank of the job at once (MPI_Abort) with exit code `code`.
[[noreturn]] void abort_job(int code);

using Task = std::function<std::string(std::size_t index)>;
// Called on rank 0 after each member's result arrived (done of total), one call at a time.
using Done = std::function<void(std::size_t done, std::size_t total)>;

// task(i) for i in [0, n) over the ranks, `threads` at a time on each. Rank 0 gets the n results
// in index order; the other ranks throw RankFinished.
std::vector<std::string> run_members(std::size_t n, int threads, const Task& task, const Done& done = {});

// run_members in this process alone: task(i) for i in [0, n) by parallel_for on `threads`
// threads, the results in index order. It is run_members without MPI, and on one rank with it.
inline std::vector<std::string> run_members_here(std::size_t n, int threads, const Task& task,
                                                 const Done& done = {}) {
  std::vector<std::string> results(n);
  std::mutex m;
  std::size_t count = 0;
  parallel_for(n, threads, [&](std::size_t i) {
    results[i] = task(i);
    const std::lock_guard<std::mutex> lock(m);
    ++count;
    if (done) done(count, n);
  });
  return results;
}

// A series of calls (see above). TaskOf makes a call's task from the call's inputs; every rank
// must make the same task from the same bytes.
using TaskOf = std::function<Task(const std::string& inputs)>;

// One call of a series, on rank 0: make(inputs)(i) for i in [0, n) over the ranks, as
// run_members; the other ranks, in serve_calls(), make their task from the same inputs. Without
// MPI and on one rank it is run_members_here(n, threads, make(inputs), done): the inputs pass
// through bytes in every build.
std::vector<std::string> run_members(std::size_t n, int threads, const std::string& inputs, const TaskOf& make,
                                     const Done& done = {});

// On a rank other than 0: runs its share of every call of rank 0's series, in order, on `threads`
// threads, each call's task made by `make`; ends with RankFinished when rank 0 calls end_calls(),
// with RootFailed when rank 0 fails between two calls (or before the first).
[[noreturn]] void serve_calls(int threads, const TaskOf& make);

// On rank 0: the series is over; the ranks in serve_calls() end (RankFinished). Nothing on one
// rank and without MPI.
void end_calls();

// Rank 0's `bytes` on every rank (the inputs every member must share, whoever runs it), before a
// single run_members (not inside a series, whose calls carry their own inputs).
std::string from_root(const std::string& bytes);

// The byte form of a result: MessagePack, which keeps every double's bits.
inline std::string to_bytes(const nlohmann::json& j) {
  const std::vector<std::uint8_t> b = nlohmann::json::to_msgpack(j);
  return {b.begin(), b.end()};
}
inline nlohmann::json from_bytes(const std::string& s) { return nlohmann::json::from_msgpack(s); }

}  // namespace swelldem::distribute
