// Tests for include/swelldem/distribute/distribute.hpp in one process (one rank, with or without MPI): every
// index's result in index order for any thread count, progress counted once per member, the
// lowest index's error rethrown with its kind, rank 0's inputs shared, the calls of a series each
// made from its own inputs, any number of them. Runs over several ranks
// are tested under mpirun by distribute_mpi_test (MPI build).
#include "swelldem/distribute/distribute.hpp"

#include <atomic>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace swelldem::distribute {
namespace {

TEST(Distribute, OneRankOutsideMpirun) {
  EXPECT_EQ(rank(), 0);
  EXPECT_EQ(ranks(), 1);
  EXPECT_TRUE(is_root());
}

TEST(Distribute, ResultsInIndexOrderForAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::atomic<int> calls{0};
    std::vector<std::size_t> counts;
    const auto r = run_members(
        7, threads,
        [&](std::size_t i) {
          ++calls;
          return std::string(i, 'a') + std::to_string(i * i);
        },
        [&](std::size_t done, std::size_t total) {
          EXPECT_EQ(total, 7u);
          counts.push_back(done);
        });
    ASSERT_EQ(r.size(), 7u);
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(r[i], std::string(i, 'a') + std::to_string(i * i));
    EXPECT_EQ(calls, 7);
    EXPECT_EQ(counts, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7}));
  }
  EXPECT_TRUE(run_members(0, 2, [](std::size_t) { return std::string("x"); }).empty());
}

TEST(Distribute, LowestIndexErrorRethrownWithItsKind) {
  auto task = [](std::size_t i) -> std::string {
    if (i == 5) throw InputError("five");
    if (i == 3) throw NumericalError("three");
    return "ok";
  };
  for (int threads : {1, 3}) {
    try {
      run_members(8, threads, task);
      FAIL() << "no error";
    } catch (const NumericalError& e) {
      EXPECT_STREQ(e.what(), "three");
    }
  }
}

TEST(Distribute, BytesKeepAJsonValue) {
  const nlohmann::json j = {{"a", 0.1}, {"b", {1, 2, 3}}, {"c", "text"}, {"d", -0.0}};
  EXPECT_EQ(from_bytes(to_bytes(j)), j);
  const std::string with_zero("a\0b", 3);
  EXPECT_EQ(from_root(with_zero), with_zero);
}

TEST(Distribute, CallsOfASeriesEachMadeFromTheirInputs) {
  // The task of a call is make(inputs): a prefix carried by the inputs, then the index.
  std::vector<std::string> seen;
  const TaskOf make = [&](const std::string& inputs) -> Task {
    seen.push_back(inputs);
    return [inputs](std::size_t i) { return inputs + std::to_string(i); };
  };
  const std::string with_zero("p\0", 2);
  for (int threads : {1, 3}) {
    seen.clear();
    std::vector<std::size_t> counts;
    const auto first = run_members(3, threads, "a", make);
    const auto second = run_members(2, threads, with_zero, make, [&](std::size_t done, std::size_t) { counts.push_back(done); });
    const auto third = run_members(0, threads, "c", make);
    end_calls();
    EXPECT_EQ(first, (std::vector<std::string>{"a0", "a1", "a2"}));
    EXPECT_EQ(second, (std::vector<std::string>{with_zero + "0", with_zero + "1"}));
    EXPECT_TRUE(third.empty());
    EXPECT_EQ(seen, (std::vector<std::string>{"a", with_zero, "c"}));  // one task per call, made once
    EXPECT_EQ(counts, (std::vector<std::size_t>{1, 2}));
  }
}

TEST(Distribute, SeriesErrorRethrownAndRankZeroDoesNotServe) {
  const TaskOf make = [](const std::string& inputs) -> Task {
    return [inputs](std::size_t i) -> std::string {
      if (inputs == "bad" && i == 1) throw NumericalError("one");
      return "ok";
    };
  };
  EXPECT_EQ(run_members(2, 2, "good", make).size(), 2u);
  EXPECT_THROW(run_members(3, 2, "bad", make), NumericalError);
  EXPECT_THROW(serve_calls(1, make), std::logic_error);  // rank 0 makes the calls, it serves none
}

}  // namespace
}  // namespace swelldem::distribute
