// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Limits the loader checks so a run cannot overflow, spin or blame the wrong input (issue #16):
// the tick count, clutter that cannot succeed, the seed range, and cross-field checks that
// used to be reported at :1:1.

#include <string>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim {
namespace {

// line 1..8; extra text starts at line 9
const std::string kRobot =
    "description = \"limits\"\n"
    "[world]\n"
    "min = [0, 0]\n"
    "max = [10, 10]\n"
    "[[robots]]\n"
    "name = \"R0\"\n"
    "start = { x = 1, y = 1 }\n"
    "goal = [8, 8]\n";

::testing::AssertionResult rejected_at(const std::string& text, const std::string& where_key) {
  try {
    (void)load_scenario_text(text, "lim.toml");
    return ::testing::AssertionFailure() << "accepted:\n" << text;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind("lim.toml:" + where_key, 0) != 0) {
      return ::testing::AssertionFailure()
             << "message: " << what << "\nexpected it to start with: lim.toml:" << where_key;
    }
    return ::testing::AssertionSuccess();
  }
}

TEST(ScenarioLimitsTest, TicksPerSeedAreCountedLikeTheRunnerAndBounded) {
  EXPECT_EQ(ticks_per_seed(10, 0.1), 100);
  EXPECT_EQ(ticks_per_seed(240, 0.1), 2400);
  EXPECT_EQ(ticks_per_seed(0.25, 0.1), 3);
  EXPECT_GT(ticks_per_seed(1, 1e-17), 1e16);  // no integer overflow: a double
}

// control_period = 1e-17 used to give zero ticks, exit 0 and a negative time_s
TEST(ScenarioLimitsTest, TooManyTicksPerSeedIsAnErrorAtTheKey) {
  EXPECT_TRUE(rejected_at(kRobot + "[run]\ncontrol_period = 1e-17\n",
                          "10:18: run.control_period: t_max / control_period"));
  EXPECT_TRUE(rejected_at(kRobot + "[run]\ncontrol_period = 0.05\n[termination]\nt_max = 1e6\n",
                          "10:18: run.control_period:"));
  // exactly the maximum is fine: 1e6 s at 0.1 s
  EXPECT_NO_THROW((void)load_scenario_text(kRobot + "[termination]\nt_max = 1e6\n", "lim.toml"));
}

TEST(ScenarioLimitsTest, TheRunnerRefusesTooManyTicksInsteadOfWrappingToZero) {
  Scenario s = load_scenario_text(kRobot, "lim.toml");
  s.control_period = 1e-17;
  EXPECT_THROW((void)run_seed(s, 0), std::invalid_argument);
}

// the range used to reach the runner, which blamed a --seeds that was never given
TEST(ScenarioLimitsTest, TooLargeADefaultSeedRangeIsAnErrorAtTheFileKey) {
  EXPECT_TRUE(rejected_at(kRobot + "[run]\nseeds = [0, 9223372036854775807]\n",
                          "10:9: run.seeds: the range holds 9223372036854775807 seeds"));
  EXPECT_TRUE(rejected_at(kRobot + "[run]\nseeds = [5, 10000006]\n", "10:9: run.seeds:"));
  EXPECT_NO_THROW((void)load_scenario_text(kRobot + "[run]\nseeds = [5, 10000005]\n", "lim.toml"));
}

// the sub-step limit used to be reported at :1:1
TEST(ScenarioLimitsTest, ARadiusTooSmallForTheSubStepsIsReportedAtTheRadiusKey) {
  EXPECT_TRUE(rejected_at(kRobot + "[controller]\nradius = 1e-9\n", "10:10: controller.radius:"));
  EXPECT_TRUE(rejected_at(kRobot + "[robots.controller]\nradius = 1e-9\n",
                          "10:10: robots[0].controller.radius:"));
}

TEST(ScenarioLimitsTest, ClutterThatCannotSucceedIsAnErrorBeforeTheRun) {
  // no route even without clutter: a 10 m world, a disc of 4.8 m cannot pass the walls' 0.4 m
  EXPECT_TRUE(rejected_at(kRobot + "[clutter]\nroute_inflation = 4.8\n",
                          "10:19: clutter.route_inflation: no route"));
  // a wall across the world, the clutter table is blamed
  EXPECT_TRUE(rejected_at(kRobot + "[[obstacles]]\nmin = [4.9, 0]\nmax = [5.1, 10]\n"
                                   "[clutter]\ndensity = 0.1\n",
                          "12:1: clutter: no route"));
  // at most 1000 attempts (it was 100,000: 22 min per seed)
  EXPECT_TRUE(
      rejected_at(kRobot + "[clutter]\nmax_attempts = 1001\n", "10:16: clutter.max_attempts:"));
  EXPECT_NO_THROW(
      (void)load_scenario_text(kRobot + "[clutter]\nmax_attempts = 1000\n", "lim.toml"));
}

}  // namespace
}  // namespace vpf::sim
