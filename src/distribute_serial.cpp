// The distribution layer of the build without MPI (see distribute.hpp): one rank, parallel_for.
#include <cstdlib>
#include <mutex>

#include "swelldem/distribute.hpp"
#include "swelldem/parallel.hpp"

namespace swelldem::distribute {

Session::Session(int&, char**&) {}
Session::~Session() = default;

bool mpi_build() { return false; }
int rank() { return 0; }
int ranks() { return 1; }
void rank0_alone() {}

std::vector<std::string> run_members(std::size_t n, int threads, const Task& task, const Done& done) {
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

std::string from_root(const std::string& bytes) { return bytes; }

AfterFailure after_failure(int) { return AfterFailure::report; }

void abort_job(int code) { std::exit(code); }

}  // namespace swelldem::distribute
