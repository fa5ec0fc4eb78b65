// Tests for include/swelldem/workflow/predictive_band.hpp and include/swelldem/distribute/parallel.hpp.
#include "swelldem/workflow/predictive_band.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "swelldem/distribute/parallel.hpp"

namespace swelldem {
namespace {

TEST(ParallelFor, SameResultsForAnyThreadCountAndRethrows) {
  auto run = [](int threads) {
    std::vector<double> out(97);
    parallel_for(out.size(), threads, [&](std::size_t i) { out[i] = std::sin(static_cast<double>(i)); });
    return out;
  };
  EXPECT_EQ(run(1), run(2));
  EXPECT_EQ(run(1), run(8));
  EXPECT_THROW(parallel_for(10, 2, [](std::size_t i) { if (i == 3) throw std::runtime_error("x"); }),
               std::runtime_error);
}

}  // namespace
}  // namespace swelldem
