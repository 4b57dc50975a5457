// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// Simulation::observe() / step(commands), the stepped form the Python package drives (issue
/// #25): with every command left to vpf it is run_seed() number for number, and an external
/// command drives the robot under the same world and outcome rules.

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/results_csv.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/trajectory.hpp>

#include "run/mission.hpp"

namespace vpf::sim {
namespace {

using Commands = std::vector<std::optional<vpf::Command<double>>>;

/// Every number a run writes: its summary row, robots rows and trajectory file.
std::string tables(const SeedResult& r, double period) {
  std::string out = csv::summary_row(r, period) + "\n";
  for (const auto& rb : r.robots) {
    out += csv::robot_row(r.seed, rb, period) + "\n";
  }
  return out + csv::trajectory_csv(r.trajectory, period);
}

/// observe() then step(all nullopt) to the end, as the Python loop with vpf's own commands.
SeedResult observed_run(const Scenario& s, std::uint64_t seed) {
  Simulation sim(s, seed);
  const Commands none(s.robots.size());
  while (true) {
    const auto& obs = sim.observe();
    if (obs.empty()) {
      break;
    }
    EXPECT_EQ(obs.size(), s.robots.size());
    if (!sim.step(none)) {
      break;
    }
  }
  EXPECT_TRUE(sim.finished());
  return sim.take_result();
}

TEST(SimulationStepTest, ObservedStepsWithoutCommandsAreRunSeed) {
  // followers (leader sensor, chain targets), radio-labelled scans, localisation noise
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>>
      cases = {{"narrow_passage", {}},
               {"narrow_passage", {{"sensor.labels", "\"neighbours\""}}},
               {"clutter", {}},
               {"u_trap", {}}};
  for (const auto& [name, sets] : cases) {
    const Scenario s = load_scenario(name, sets);
    for (const std::uint64_t seed : {0ULL, 3ULL}) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const std::string expected = tables(run_seed(s, seed), s.control_period);
      EXPECT_EQ(tables(observed_run(s, seed), s.control_period), expected);
    }
  }
}

TEST(SimulationStepTest, ObserveIsOncePerTickAndEmptyAtTheEnd) {
  const Scenario s = load_scenario("narrow_passage");
  Simulation sim(s, 1);
  const auto first = sim.observe();
  const auto again = sim.observe();
  ASSERT_EQ(first.size(), 3U);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].robot, static_cast<int>(i));
    EXPECT_EQ(first[i].scan.count, again[i].scan.count);
    EXPECT_EQ(first[i].pose.x, again[i].pose.x);
    EXPECT_GT(first[i].scan.count, 0);
  }
  // followers carry the measurement of the robot they follow; the leader does not
  EXPECT_EQ(first[0].target, -1);
  EXPECT_EQ(first[1].target, 0);
  EXPECT_TRUE(first[1].leader.visible);
  EXPECT_GT(first[1].leader.range, 0.0);
  while (sim.step(Commands(3))) {
  }
  EXPECT_TRUE(sim.observe().empty());
  EXPECT_FALSE(sim.step(Commands(3)));
}

TEST(SimulationStepTest, WrongCommandCountThrows) {
  const Scenario s = load_scenario("narrow_passage");
  Simulation sim(s, 0);
  EXPECT_THROW(sim.step(Commands(2)), std::invalid_argument);
  EXPECT_THROW(sim.step(Commands(4)), std::invalid_argument);
  EXPECT_NO_THROW(sim.step(Commands(3)));
}

/// One robot on an empty floor, goal 2 m straight ahead.
Scenario straight_line() {
  Scenario s;
  s.world_min = Vec2d(-1, -3);
  s.world_max = Vec2d(4, 3);
  s.randomization.start_xy = 0;
  s.randomization.start_theta = 0;
  s.termination.t_max = 60;
  RobotSpec r;
  r.name = "R0";
  r.start = Pose2d{0, 0, 0};
  r.has_goal = true;
  r.goal = Vec2d(2, 0);
  s.robots.push_back(r);
  return s;
}

TEST(SimulationStepTest, ExternalCommandsAreClampedAndDeliverAtTheGoal) {
  const Scenario s = straight_line();
  Simulation sim(s, 0);
  const double v_max = sim.params(0).v_max;
  int ticks = 0;
  // far beyond the limits: the robot drives at v_max straight to its goal
  while (sim.step(Commands{vpf::Command<double>{10.0, 0.0}})) {
    ++ticks;
  }
  const SeedResult r = sim.take_result();
  ASSERT_EQ(r.robots.size(), 1U);
  EXPECT_EQ(r.robots[0].outcome, "success");
  EXPECT_EQ(r.trajectory.front().v_mps, v_max);
  EXPECT_EQ(r.trajectory.front().mode, "free");
  // 2 m at v_max, delivered within eps_goal (the controller's own rule)
  EXPECT_NEAR(r.robots[0].path_length_m, 2.0, 0.06);
  EXPECT_NEAR(ticks * s.control_period, 2.0 / v_max, 0.3);
}

TEST(SimulationStepTest, ExternalCommandIntoAWallIsACollision) {
  Scenario s = straight_line();
  Obstacle wall;
  wall.name = "wall";
  wall.shape.kind = Shape::Kind::kBox;
  wall.shape.center = Vec2d(1.0, 0);
  wall.shape.half_extents = Vec2d(0.1, 0.6);
  s.obstacles.push_back(wall);
  Simulation sim(s, 0);
  while (sim.step(Commands{vpf::Command<double>{0.4, 0.0}})) {
  }
  EXPECT_EQ(sim.outcomes(), std::vector<std::string>{"collision"});
  // vpf's own controller goes around it
  Simulation own(s, 0);
  while (own.step(Commands(1))) {
  }
  EXPECT_EQ(own.outcomes(), std::vector<std::string>{"success"});
}

}  // namespace
}  // namespace vpf::sim
