// Writes the seed of the packing reader's fuzz corpus: a packing of N particles
// (default 6) prepared from the default scene, as swelldem prepare writes it.
// Made at fuzzing time, not shipped: a packing file holds every scene key.
//   packing_seed FILE [N]
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "swelldem/dem/packing_file.hpp"
#include "swelldem/dem/preparation.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: packing_seed FILE [N]\n");
    return 1;
  }
  swelldem::dem::Scene scene;
  scene.n_particles = argc > 2 ? std::atoi(argv[2]) : 6;
  std::ofstream(argv[1], std::ios::binary) << swelldem::dem::packing_json(swelldem::dem::prepare(scene));
  return 0;
}
