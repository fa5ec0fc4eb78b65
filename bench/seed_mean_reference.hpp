// seed_mean_reference.hpp — the stored seed-mean curves the benchmarks compare with.
//
// bench/reference/F<F>N_seed_mean_qs.csv: the per-x mean and standard deviation of Δh/h0 over many
// seeds of the default scene, quasi-static driver at qs_tolerance 1e-2 with 25 curve points (how
// they were made: bench/README.md). Header-only: two benchmarks read it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "swelldem/io/table.hpp"

namespace swelldem::bench {

struct SeedMean {
  std::vector<double> x, mean, sd;
  double seeds = 0;
};

inline SeedMean read_seed_mean(double force) {
  const auto path =
      std::filesystem::path(SWELLDEM_BENCH_DIR) / "reference" / fmt::format("F{:g}N_seed_mean_qs.csv", force);
  const io::Table t = io::read_csv(path.string());
  SeedMean m;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    m.x.push_back(t.number(i, t.column("x")));
    m.mean.push_back(t.number(i, t.column("dh_h0_mean")));
    m.sd.push_back(t.number(i, t.column("dh_h0_sd")));
    m.seeds = t.number(i, t.column("seeds"));
  }
  return m;
}

}  // namespace swelldem::bench
