// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Workers, the threads inside one seed (issue #21): every index once per job, jobs one after
// the other, exceptions back to the caller, and the worker number within the team.
#include "run/workers.hpp"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace vpf::sim {
namespace {

TEST(WorkersTest, EveryIndexRunsOnceAndJobsFollowEachOther) {
  for (const int threads : {1, 2, 4}) {
    Workers team(threads);
    EXPECT_EQ(team.size(), threads);
    std::vector<int> calls(1000, 0);
    std::atomic<int> wrong_worker{0};
    for (int job = 0; job < 50; ++job) {
      // a job sees everything the previous one wrote: each adds 1 to what is there
      team.for_each(calls.size(), [&](int w, std::size_t i) {
        if (w < 0 || w >= threads) {
          ++wrong_worker;
        }
        calls[i] = calls[i] + 1;
      });
    }
    for (std::size_t i = 0; i < calls.size(); ++i) {
      ASSERT_EQ(calls[i], 50) << "index " << i << " on " << threads << " threads";
    }
    EXPECT_EQ(wrong_worker.load(), 0);
    team.for_each(0, [](int, std::size_t) {
      FAIL() << "no index in an empty job";
    });
  }
}

TEST(WorkersTest, AnExceptionReachesTheCallerAndTheTeamGoesOn) {
  Workers team(3);
  std::atomic<int> ran{0};
  EXPECT_THROW(team.for_each(500,
                             [&](int, std::size_t i) {
                               ++ran;
                               if (i == 250) {
                                 throw std::runtime_error("index 250");
                               }
                             }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 500);  // the other indices still ran
  std::atomic<int> after{0};
  team.for_each(100, [&](int, std::size_t) {
    ++after;
  });
  EXPECT_EQ(after.load(), 100);
}

}  // namespace
}  // namespace vpf::sim
