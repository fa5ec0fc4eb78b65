// The distribution layer of the build without MPI (distribute/distribute.hpp): one rank, run_members_here.
#include <cstdlib>
#include <stdexcept>

#include "swelldem/distribute/distribute.hpp"

namespace swelldem::distribute {

Session::Session(int&, char**&) {}
Session::~Session() = default;

bool mpi_build() { return false; }
int rank() { return 0; }
int ranks() { return 1; }
void rank0_alone() {}

std::vector<std::string> run_members(std::size_t n, int threads, const Task& task, const Done& done) {
  return run_members_here(n, threads, task, done);
}

std::vector<std::string> run_members(std::size_t n, int threads, const std::string& inputs, const TaskOf& make,
                                     const Done& done) {
  return run_members_here(n, threads, make(inputs), done);
}

void serve_calls(int, const TaskOf&) { throw std::logic_error("serve_calls on rank 0: there is no other rank"); }

void end_calls() {}

std::string from_root(const std::string& bytes) { return bytes; }

AfterFailure after_failure(int) { return AfterFailure::report; }

void abort_job(int code) { std::exit(code); }

}  // namespace swelldem::distribute
