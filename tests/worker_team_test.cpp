// The engine's worker team: every part of a task runs once per call, on its own thread, and the
// call returns only when all are done; a team of one runs inline; copies have threads of their own.
#include "swelldem/dem/worker_team.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "swelldem/error.hpp"

namespace {
using swelldem::dem::WorkerTeam;

TEST(WorkerTeam, EveryPartRunsOncePerCallAndTheCallWaits) {
  WorkerTeam team(3);
  ASSERT_EQ(team.size(), 3);
  std::vector<int> done(3, 0);
  std::vector<std::thread::id> who(3);
  for (int call = 1; call <= 500; ++call) {
    auto task = [&](int t, int T) {
      EXPECT_EQ(T, 3);
      ++done[static_cast<std::size_t>(t)];
      who[static_cast<std::size_t>(t)] = std::this_thread::get_id();
    };
    team.run(task);
    for (int t = 0; t < 3; ++t) ASSERT_EQ(done[static_cast<std::size_t>(t)], call);  // all done on return
  }
  EXPECT_EQ(who[0], std::this_thread::get_id());  // part 0 on the caller
  EXPECT_NE(who[1], who[0]);
  EXPECT_NE(who[2], who[1]);
}

TEST(WorkerTeam, OneThreadRunsInlineAndCopiesOwnTheirThreads) {
  WorkerTeam one(1);
  std::thread::id id;
  auto task = [&](int, int) { id = std::this_thread::get_id(); };
  one.run(task);
  EXPECT_EQ(id, std::this_thread::get_id());
  WorkerTeam a(2);
  WorkerTeam b = a;  // its own workers: both usable, also after the original is gone
  std::atomic<int> sum{0};
  auto add = [&](int t, int) { sum += t + 1; };
  a.run(add);
  b.run(add);
  { WorkerTeam gone = std::move(a); }
  b.run(add);
  EXPECT_EQ(sum.load(), 9);
  EXPECT_THROW(WorkerTeam(0), swelldem::InputError);
}

}  // namespace
