// workflow/prepare.hpp — a set of loaded packings, one per seed, spread over ranks and threads.
//
// `swelldem prepare` makes the packings that `simulate --packing` and `calibrate --packings` swell
// without preparing again: packing i is the scene prepared (dem::prepare: cloud, deposition, plate
// loaded with F, equilibrium) with seed = scene seed + i. The packings are independent runs, so they
// go through distribute::run_members like an ensemble's members and come back in seed order,
// whatever rank or thread made them. A packing a stability guard stops is kept as its message, not
// as an error: the others are still worth writing, and the caller reports the stopped ones.
// Under mpirun, prepare_packings returns on rank 0 only (distribute::RankFinished elsewhere).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "swelldem/dem/oedometer.hpp"
#include "swelldem/dem/scene.hpp"
#include "swelldem/distribute/distribute.hpp"

namespace swelldem {

struct PreparedPacking {
  std::uint64_t seed = 0;
  std::string file;          // dem::packing_file_name(seed)
  std::string text;          // the packing file's content (dem::packing_json); empty when stopped
  std::string stop_message;  // the guard's message when a stability guard stopped it
  double h0 = 0;             // m, the loaded height
  long deposition_steps = 0, loading_steps = 0;
  bool complete() const { return stop_message.empty(); }
};

// count packings of `scene` (seeds scene.seed, ..., scene.seed + count - 1), `threads` at a time
// on each rank, in seed order. `scene` must have passed dem::validate. `run_progress` is called
// now and then inside each preparation, on the thread running it; a caller abandons the set by
// throwing from it.
std::vector<PreparedPacking> prepare_packings(const dem::Scene& scene, std::size_t count, int threads,
                                              const distribute::Done& progress = {},
                                              const dem::Progress& run_progress = {});

}  // namespace swelldem
