// distribute_bench — what spreading members over MPI ranks costs, apart from the members' work.
//
//   distribute_bench overhead [members] [points] [repeats]
//
// Runs `members` members that do no work and return what an ensemble member of calibrate returns
// (its run and its run at the fitted parameters, `points` curve points each: 26 by default, as
// the default quasi-static driver records), through distribute::run_members, `repeats` times,
// and prints on rank 0 the wall time per member of the best and the median repeat: the cost of
// handing out an index, encoding, sending, receiving and decoding a member (MessagePack). Start it
// under mpirun (`mpirun -np 2 build-mpi/bench/distribute_bench overhead`) to measure MPI; without
// mpirun it measures the encoding alone. MPI start-up is measured outside, by timing
// `mpirun -np P swelldem --version` against `swelldem --version`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "swelldem/dem/run_result_json.hpp"
#include "swelldem/distribute/distribute.hpp"

using namespace swelldem;

namespace {

dem::RunResult sample_run(int points) {
  dem::RunResult r;
  r.complete = true;
  for (int k = 0; k < points; ++k)
    r.curve.push_back({1000L * k, 1e-3 * k, 0.02 * k, 1e-2 + 1e-5 * k, 1e-3 * k, 1e-12, 1e-3, 0.01, 3.9});
  return r;
}

int overhead(int members, int points, int repeats) {
  const dem::RunResult run = sample_run(points);
  std::vector<double> per_member_us;
  std::size_t bytes = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> results;
    try {
      results = distribute::run_members(static_cast<std::size_t>(members), 1, [&](std::size_t) {
        return distribute::to_bytes({{"run", dem::run_result_to_json(run)}, {"at_fit", dem::run_result_to_json(run)}});
      });
    } catch (const distribute::RankFinished&) {
      continue;  // another rank: its members went to rank 0
    }
    for (const auto& b : results) {
      const auto j = distribute::from_bytes(b);
      (void)dem::run_result_from_json(j.at("run"));
      (void)dem::run_result_from_json(j.at("at_fit"));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    per_member_us.push_back(1e6 * s / members);
    bytes = results.front().size();
  }
  if (!distribute::is_root()) return 0;
  std::sort(per_member_us.begin(), per_member_us.end());
  std::printf("ranks %d  members %d  bytes/member %zu  repeats %d\n", distribute::ranks(), members, bytes, repeats);
  std::printf("per member: best %.1f us, median %.1f us\n", per_member_us.front(),
              per_member_us[per_member_us.size() / 2]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const distribute::Session mpi(argc, argv);
  const std::string what = argc > 1 ? argv[1] : "";
  if (what != "overhead") {
    if (distribute::is_root()) std::fprintf(stderr, "usage: distribute_bench overhead [members] [points] [repeats]\n");
    return 1;
  }
  return overhead(argc > 2 ? std::atoi(argv[2]) : 256, argc > 3 ? std::atoi(argv[3]) : 26,
                  argc > 4 ? std::atoi(argv[4]) : 9);
}
