// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"
#include "shapes.hpp"

namespace vpf::sim {
namespace {

using test::box;

constexpr double kPiD = 3.141592653589793;

RobotSpec single(const std::string& name, double x, double y, double th, double gx, double gy) {
  RobotSpec r;
  r.name = name;
  r.role = RobotSpec::Role::kSingle;
  r.start = Pose2d{x, y, th};
  r.has_goal = true;
  r.goal = Vec2d(gx, gy);
  return r;
}

RobotSpec follower(const std::string& name, const std::string& leader, double x, double y,
                   double th, double l_d, double psi_d) {
  RobotSpec r;
  r.name = name;
  r.role = RobotSpec::Role::kFollower;
  r.start = Pose2d{x, y, th};
  r.leader = leader;
  r.slot_range = l_d;
  r.slot_bearing = psi_d;
  r.params = vpf::default_follower_params<double>();
  return r;
}

Scenario base(double w = 12, double h = 9) {
  Scenario s;
  s.name = "test";
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(w, h);
  s.randomization.start_xy = 0;
  s.randomization.start_theta = 0;
  s.termination.t_max = 60;
  return s;
}

::testing::AssertionResult same(const SeedResult& a, const SeedResult& b) {
  auto fail = [](const std::string& what) {
    return ::testing::AssertionFailure() << what;
  };
  // bitwise equality of doubles (NaN-safe)
  auto eq = [](double x, double y) {
    return std::memcmp(&x, &y, sizeof x) == 0;
  };
  if (a.seed != b.seed || a.outcome != b.outcome || !eq(a.time_s, b.time_s) ||
      a.collisions != b.collisions || !eq(a.min_clearance_m, b.min_clearance_m) ||
      !eq(a.path_length_m, b.path_length_m) || a.pallets_delivered != b.pallets_delivered ||
      !eq(a.waiting_time_s, b.waiting_time_s) || a.robots_blocked != b.robots_blocked) {
    return fail("seed summary differs");
  }
  if (a.robots.size() != b.robots.size() || a.trajectory.size() != b.trajectory.size()) {
    return fail("sizes differ");
  }
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const auto& x = a.robots[i];
    const auto& y = b.robots[i];
    if (x.robot != y.robot || x.name != y.name || x.role != y.role || x.outcome != y.outcome ||
        !eq(x.time_s, y.time_s) || !eq(x.path_length_m, y.path_length_m) ||
        !eq(x.min_clearance_static_m, y.min_clearance_static_m) ||
        !eq(x.min_clearance_robot_m, y.min_clearance_robot_m) || x.collisions != y.collisions ||
        !eq(x.formation_rms_l_m, y.formation_rms_l_m) ||
        !eq(x.formation_max_l_m, y.formation_max_l_m) ||
        !eq(x.formation_rms_psi_rad, y.formation_rms_psi_rad) ||
        !eq(x.formation_max_psi_rad, y.formation_max_psi_rad) ||
        x.circulation_episodes != y.circulation_episodes ||
        x.pallets_delivered != y.pallets_delivered || !eq(x.waiting_time_s, y.waiting_time_s) ||
        x.blocked != y.blocked) {
      return fail("robot ") << i << " differs";
    }
  }
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    const auto& x = a.trajectory[k];
    const auto& y = b.trajectory[k];
    if (!eq(x.time_s, y.time_s) || x.robot != y.robot || !eq(x.x_m, y.x_m) || !eq(x.y_m, y.y_m) ||
        !eq(x.theta_rad, y.theta_rad) || !eq(x.v_mps, y.v_mps) ||
        !eq(x.omega_radps, y.omega_radps) || x.mode != y.mode || x.status != y.status ||
        !eq(x.clearance_m, y.clearance_m) || !eq(x.formation_error_m, y.formation_error_m) ||
        !eq(x.formation_error_rad, y.formation_error_rad) || x.target != y.target) {
      return fail("trajectory sample ") << k << " differs";
    }
  }
  return ::testing::AssertionSuccess();
}

Scenario busy() {
  Scenario s = base();
  s.randomization.start_xy = 0.1;
  s.randomization.start_theta = 0.087;
  s.stations.push_back({"A", box(10.2, 7.9, 1.0, 0.5), {Vec2d(10.2, 6.8)}});
  s.obstacles.push_back({"S1", box(4.25, 3.3, 0.75, 0.7)});
  RobotSpec l = single("R0", 7.0, 4.5, kPiD, 1.8, 2.2);
  l.role = RobotSpec::Role::kLeader;
  l.sensor.noise_sigma = 0.02;
  s.robots.push_back(l);
  RobotSpec f = follower("R1", "R0", 8.2, 4.5, kPiD, 1.0, kPiD);
  f.sensor.noise_sigma = 0.02;
  f.sensor.dropout = 0.01;
  s.robots.push_back(f);
  s.robots.push_back(single("R2", 7.8, 3.4, 0.5, 10.2, 6.8));
  s.clutter.enabled = true;
  s.clutter.area_min = Vec2d(5.5, 6.0);
  s.clutter.area_max = Vec2d(8.5, 8.8);
  s.clutter.density = 0.08;
  WorldEvent e;
  e.time_s = 2.0;
  e.kind = WorldEvent::Kind::kAppear;
  e.obstacle = "crate";
  e.shape = box(3.0, 6.5, 0.3, 0.3);
  s.events.push_back(e);
  s.termination.t_max = 30;
  return s;
}

TEST(RunTest, SameScenarioAndSeedGiveIdenticalResults) {
  const Scenario s = busy();
  const SeedResult a = run_seed(s, 17);
  const SeedResult b = run_seed(s, 17);
  EXPECT_TRUE(same(a, b));
  ASSERT_FALSE(a.trajectory.empty());
  const SeedResult c = run_seed(s, 18);
  EXPECT_FALSE(same(a, c));  // a different seed draws different jitter/noise/clutter
}

// Threads inside a seed (issue #21) change nothing: the same seed on 1, 2 and 3 threads gives
// the same result bit for bit, sample for sample. The scenarios cover what the workers share:
// the radio and neighbour labels (every scenario, the default), formations with chain
// re-targeting (narrow_passage), world events (dynamic_obstacle, busy), a crowd that fills the
// neighbour tables, and the step API.
TEST(RunTest, ThreadsInsideASeedGiveIdenticalResults) {
  std::vector<std::pair<std::string, Scenario>> cases;
  cases.emplace_back("busy", busy());
  Scenario np = load_scenario("narrow_passage");
  np.termination.t_max = 25;
  cases.emplace_back("narrow_passage", np);
  Scenario dyn = load_scenario("dynamic_obstacle");
  dyn.termination.t_max = 15;
  cases.emplace_back("dynamic_obstacle", dyn);
  Scenario crowd = base(40, 40);
  crowd.termination.t_max = 3;
  for (int i = 0; i < 150; ++i) {
    const double x = 2 + 2.5 * (i % 15), y = 2 + 2.5 * (i / 15);
    crowd.robots.push_back(single("r" + std::to_string(i), x, y, 0.4 * i, 38 - x, 38 - y));
  }
  cases.emplace_back("crowd", crowd);
  for (const auto& [name, s] : cases) {
    const SeedResult one = run_seed(s, 4);
    ASSERT_FALSE(one.trajectory.empty()) << name;
    for (const int threads : {2, 3}) {
      RunOptions o;
      o.threads = threads;
      EXPECT_TRUE(same(one, run_seed(s, 4, o))) << name << " on " << threads << " threads";
    }
  }
  // the step API on threads: observe() on the workers, then external commands for some robots
  RunOptions o;
  o.threads = 2;
  const Scenario bs = busy();  // Simulation keeps a reference to its scenario
  Simulation a(bs, 9), b(bs, 9, o);
  for (int tick = 0; tick < 200 && !a.finished(); ++tick) {
    const auto& oa = a.observe();
    const auto& ob = b.observe();
    ASSERT_EQ(oa.size(), ob.size());
    for (std::size_t i = 0; i < oa.size(); ++i) {
      ASSERT_EQ(oa[i].done, ob[i].done) << "tick " << tick << " robot " << i;
      if (oa[i].done) {
        continue;  // not sensed: the rest is stale
      }
      ASSERT_EQ(oa[i].pose.x, ob[i].pose.x) << "tick " << tick << " robot " << i;
      ASSERT_EQ(oa[i].scan.count, ob[i].scan.count);
      ASSERT_EQ(0, std::memcmp(oa[i].scan.range.data(), ob[i].scan.range.data(),
                               sizeof(double) * static_cast<std::size_t>(oa[i].scan.count)));
    }
    std::vector<std::optional<vpf::Command<double>>> cmds(a.robot_count());
    cmds[2] = vpf::Command<double>{0.2, tick % 20 < 10 ? 0.3 : -0.3};
    ASSERT_EQ(a.step(cmds), b.step(cmds));
  }
  EXPECT_TRUE(same(a.result(), b.result()));
}

TEST(RunTest, SteppingASimulationGivesTheSameResultAsRunSeed) {
  const Scenario s = busy();
  Simulation sim(s, 5);
  long ticks = 0;
  while (sim.step()) {
    ++ticks;
    EXPECT_NEAR(sim.time(), static_cast<double>(ticks - 1) * s.control_period, 1e-9);
  }
  EXPECT_TRUE(sim.finished());
  EXPECT_FALSE(sim.step());
  EXPECT_GT(ticks, 10);
  EXPECT_EQ(sim.world().robot_count(), 3);
  EXPECT_TRUE(same(sim.result(), run_seed(s, 5)));
  const SeedResult taken = sim.take_result();
  EXPECT_FALSE(taken.trajectory.empty());
  EXPECT_TRUE(sim.result().trajectory.empty());
}

TEST(RunTest, TrajectoryHasOneSamplePerTickAndRobot) {
  const Scenario s = busy();
  const SeedResult a = run_seed(s, 3);
  ASSERT_EQ(a.robots.size(), 3u);
  ASSERT_EQ(a.trajectory.size() % 3, 0u);
  const std::size_t ticks = a.trajectory.size() / 3;
  EXPECT_NEAR(static_cast<double>(ticks - 1) * s.control_period, a.trajectory.back().time_s, 1e-9);
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].robot, static_cast<int>(k % 3));
  }
  EXPECT_EQ(a.trajectory[1].target, 0);   // the follower follows R0
  EXPECT_EQ(a.trajectory[0].target, -1);  // a leader follows nobody
  RunOptions off;
  off.record_trajectory = false;
  const SeedResult b = run_seed(s, 3, off);
  EXPECT_TRUE(b.trajectory.empty());
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.time_s, b.time_s);
  // streamed: the same samples, in the same order, and none held in the result (vpfsim writes
  // them to disk as they come, so a long seed's memory stays flat; issue #16)
  RunOptions streamed;
  std::vector<TrajectorySample> got;
  streamed.on_sample = [&got](const TrajectorySample& t) {
    got.push_back(t);
  };
  const SeedResult c = run_seed(s, 3, streamed);
  EXPECT_TRUE(c.trajectory.empty());
  ASSERT_EQ(got.size(), a.trajectory.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].time_s, a.trajectory[k].time_s);
    EXPECT_EQ(got[k].x_m, a.trajectory[k].x_m);
    EXPECT_EQ(got[k].mode, a.trajectory[k].mode);
  }
  EXPECT_EQ(c.time_s, a.time_s);
}

// --trajectory-period (issue #21): every k-th tick and the last, recorded as such (in memory
// and streamed alike), the run itself unchanged
TEST(RunTest, RecordEveryKTicksKeepsTheFirstEveryKthAndTheLastTick) {
  const Scenario s = busy();
  const SeedResult all = run_seed(s, 3);
  ASSERT_FALSE(all.trajectory.empty());
  const long long last = all.trajectory.back().tick;
  for (const long long k : {1LL, 4LL, 7LL, last, last + 5}) {
    std::vector<TrajectorySample> want;
    for (const auto& t : all.trajectory) {
      if (t.tick % k == 0 || t.tick == last) {
        want.push_back(t);
      }
    }
    RunOptions held;
    held.record_every_ticks = k;
    const SeedResult a = run_seed(s, 3, held);
    RunOptions streamed = held;
    std::vector<TrajectorySample> got;
    streamed.on_sample = [&got](const TrajectorySample& t) {
      got.push_back(t);
    };
    const SeedResult b = run_seed(s, 3, streamed);
    for (const auto* samples :
         std::vector<const std::vector<TrajectorySample>*>{&a.trajectory, &got}) {
      ASSERT_EQ(samples->size(), want.size()) << "k " << k;
      for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ((*samples)[i].tick, want[i].tick) << "k " << k;
        EXPECT_EQ((*samples)[i].robot, want[i].robot) << "k " << k;
        EXPECT_EQ((*samples)[i].x_m, want[i].x_m) << "k " << k;
        EXPECT_EQ((*samples)[i].status, want[i].status) << "k " << k;
      }
    }
    // each robot's first row is tick 0 and its last the final tick
    EXPECT_EQ(a.trajectory.front().tick, 0);
    EXPECT_EQ(a.trajectory.back().tick, last);
    EXPECT_EQ(a.outcome, all.outcome);
    EXPECT_EQ(a.time_s, all.time_s);
    EXPECT_EQ(b.path_length_m, all.path_length_m);
  }
  ASSERT_NE(last % 4, 0) << "pick another k: the last tick is a multiple of 4";
}

TEST(RunTest, MemoryEstimateGrowsWithRobotsAndCoversTheControllers) {
  const Scenario one = busy();
  Scenario many = one;
  for (int k = 0; k < 97; ++k) {
    many.robots.push_back(one.robots.front());
  }
  const auto a = estimate_seed_memory_bytes(one);
  const auto b = estimate_seed_memory_bytes(many);
  EXPECT_GT(a, 16ULL << 20);  // a process with its libraries, whatever the scene
  // each robot costs at least its controller's state (21.6 kB; 31 kB a robot measured in all,
  // BM_SeedMemory, issue #21), and not the 235 kB it took while the step's scratch was its own
  EXPECT_GT(b - a, 97ULL * (16ULL << 10));
  EXPECT_LT(b - a, 97ULL * (64ULL << 10));
  EXPECT_LT(b - a, 97ULL * (1ULL << 20));
}

// How far from its goal a robot that arrived may truly be: eps_goal (0.05 m) plus four
// standard deviations of the default localisation's radial error (0.03 m per axis)
constexpr double kLocalisedArrival = 0.05 + 4 * 0.03 * 1.4142135623730951;

TEST(RunTest, SingleRobotInOpenSpaceIsDelivered) {
  Scenario s = base();
  s.robots.push_back(single("R0", 2, 2, 0, 8, 6));
  const SeedResult r = run_seed(s, 1);
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_EQ(r.robots[0].outcome, "success");
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.pallets_delivered, 1);
  EXPECT_EQ(r.collisions, 0);
  const double straight = std::hypot(6.0, 4.0);
  EXPECT_GT(r.robots[0].path_length_m, straight - 0.06);
  EXPECT_LT(r.robots[0].path_length_m, 1.5 * straight);
  EXPECT_LT(r.robots[0].time_s, s.termination.t_max);
  EXPECT_GT(r.robots[0].time_s, straight / 0.4);  // never faster than v_max
  const auto& last = r.trajectory.back();
  // delivered within eps_goal (0.05 m) of where its localisation puts it, whose error is
  // sigma 0.03 m per axis (the default model, issue #19)
  EXPECT_LT(std::hypot(last.x_m - 8, last.y_m - 6), kLocalisedArrival);
  EXPECT_GT(r.robots[0].min_clearance_static_m, 1.5);
  EXPECT_EQ(r.robots[0].min_clearance_robot_m, std::numeric_limits<double>::infinity());
}

TEST(RunTest, AgvFollowsItsRouteAndWaitsBehindABlockage) {
  Scenario s = base();
  RobotSpec a = single("agv", 1, 2, 0, 0, 0);
  a.has_goal = false;
  a.controller = "agv";
  a.route = {Vec2d(1, 2), Vec2d(6, 2), Vec2d(6, 6)};
  s.robots.push_back(a);
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "success");
  EXPECT_GT(r.robots[0].path_length_m, 8.5);
  EXPECT_EQ(r.pallets_delivered, 1);
  EXPECT_FALSE(r.robots[0].blocked);
  EXPECT_LT(r.robots[0].waiting_time_s, 2.0);  // turning on the spot at the corner at most
  // a box on the trace: the AGV never leaves its route; it waits (never "stuck") until t_max
  s.obstacles.push_back({"block", box(6, 4, 0.6, 0.3)});
  s.termination.stuck_time = 5;
  const SeedResult b = run_seed(s, 0);
  EXPECT_EQ(b.robots[0].outcome, "timeout");
  EXPECT_EQ(b.collisions, 0);
  EXPECT_TRUE(b.robots[0].blocked);
  EXPECT_EQ(b.robots_blocked, 1);
  EXPECT_EQ(b.pallets_delivered, 0);
  EXPECT_GT(b.robots[0].waiting_time_s, 40.0);  // from about 14 s to the end at 60 s
  EXPECT_DOUBLE_EQ(b.waiting_time_s, b.robots[0].waiting_time_s);
  const auto& last = b.trajectory.back();
  EXPECT_EQ(last.mode, "waiting");
  EXPECT_LT(last.y_m, 4 - 0.3 - 0.25);  // stopped short of the box, on its trace
  EXPECT_NEAR(last.x_m, 6, 0.1);
}

TEST(RunTest, AgvFollowersDriveTheirOwnRoutesOrToTheirSlot) {
  Scenario s = base();
  RobotSpec l = single("L", 1, 2, 0, 6, 2);
  l.role = RobotSpec::Role::kLeader;
  l.controller = "agv";
  l.route = {Vec2d(1, 2), Vec2d(6, 2)};
  s.robots.push_back(l);
  RobotSpec f1 = follower("F1", "L", 1, 7.5, 0, 1.0, kPiD);
  f1.controller = "agv";
  f1.params = vpf::default_params<double>();
  f1.route = {Vec2d(1, 7.5), Vec2d(4, 7.5), Vec2d(7, 6.5)};  // its own trace
  s.robots.push_back(f1);
  RobotSpec f2 = follower("F2", "L", 1, 5.5, 0, 1.5, kPiD / 2);  // no route: to its slot
  f2.controller = "agv";
  f2.params = vpf::default_params<double>();
  s.robots.push_back(f2);
  const SeedResult r = run_seed(s, 0);
  ASSERT_EQ(r.robots.size(), 3u);
  for (const auto& rb : r.robots) {
    EXPECT_EQ(rb.outcome, "success") << rb.name;
    EXPECT_EQ(rb.pallets_delivered, 1) << rb.name;
    EXPECT_FALSE(rb.blocked) << rb.name;
  }
  EXPECT_EQ(r.robots[1].role, "follower");
  EXPECT_EQ(r.collisions, 0);
  // F1 ends its own route; F2 ends where its slot is with L at the end of L's route, heading
  // along its last segment (+x): 1.5 m to the left of (6, 2)
  const auto end_of = [&](int robot) {
    Vec2d p(0, 0);
    for (const auto& t : r.trajectory) {
      if (t.robot == robot) {
        p = Vec2d(t.x_m, t.y_m);
      }
    }
    return p;
  };
  EXPECT_LT((end_of(1) - Vec2d(7, 6.5)).norm(), kLocalisedArrival);
  EXPECT_LT((end_of(2) - Vec2d(6, 3.5)).norm(), kLocalisedArrival);
  // an AGV follower has no leader in the run: no formation metrics, no target
  EXPECT_EQ(r.robots[1].formation_rms_l_m, 0.0);
  for (const auto& t : r.trajectory) {
    EXPECT_EQ(t.target, -1);
  }
}

TEST(RunTest, AFollowerRouteIsIgnoredUnlessTheControllerIsAgv) {
  Scenario s = base();
  s.termination.t_max = 20;
  RobotSpec l = single("L", 2, 4, 0, 8, 4);
  l.role = RobotSpec::Role::kLeader;
  s.robots.push_back(l);
  s.robots.push_back(follower("F", "L", 1, 4, 0, 1.0, kPiD));
  const SeedResult plain = run_seed(s, 3);
  s.robots[1].route = {Vec2d(1, 4), Vec2d(1, 8), Vec2d(5, 8)};
  const SeedResult routed = run_seed(s, 3);
  EXPECT_TRUE(same(plain, routed));
  bool followed = false;
  for (const auto& t : routed.trajectory) {
    followed = followed || (t.robot == 1 && t.mode == "follow" && t.target == 0);
  }
  EXPECT_TRUE(followed);
}

TEST(RunTest, AgvInDynamicObstacleStopsBeforeTheAppearingStationAndIsBlocked) {
  const Scenario s = load_scenario("dynamic_obstacle", {}, "agv");
  const SeedResult r = run_seed(s, 0);
  ASSERT_EQ(r.robots.size(), 2u);
  const RobotResult& r0 = r.robots[0];
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.min_clearance_m, 0.0);
  EXPECT_TRUE(r0.blocked);
  EXPECT_FALSE(r.robots[1].blocked);  // R1's lane to A_LL is clear
  // X1 (x in [9.4, 10.4]) stands on R0's trace from 5 s to 90 s: R0 waits west of it
  EXPECT_GT(r0.waiting_time_s, 80.0);
  int waiting_ticks = 0;
  for (const auto& t : r.trajectory) {
    if (t.robot == 0 && t.time_s > 6 && t.time_s < 90) {
      EXPECT_EQ(t.mode, "waiting") << t.time_s;
      EXPECT_LT(t.x_m + 0.25, 9.4) << t.time_s;
      EXPECT_EQ(t.v_mps, 0.0);
      ++waiting_ticks;
    }
  }
  EXPECT_GT(waiting_ticks, 800);
  // once X1 is removed it drives on and delivers, long after a VP robot would have
  EXPECT_EQ(r0.outcome, "success");
  EXPECT_GT(r0.time_s, 90.0);
  EXPECT_EQ(r.pallets_delivered, 2);
}

TEST(RunTest, EventsChangeTheWorldAndAnAppearingBoxNeverSpawnsOnARobot) {
  Scenario s = base();
  s.robots.push_back(single("A", 2, 3, 0, 10, 3));
  WorldEvent e;
  e.time_s = 1.0;
  e.kind = WorldEvent::Kind::kAppear;
  e.obstacle = "crate";
  e.shape = box(6, 4.6, 0.5, 0.5);  // 0.85 m of body clearance above the path
  s.events.push_back(e);
  const SeedResult with_box = run_seed(s, 0);
  EXPECT_NEAR(with_box.robots[0].min_clearance_static_m, 0.85, 0.05);
  s.events.clear();
  const SeedResult without = run_seed(s, 0);
  EXPECT_NEAR(without.robots[0].min_clearance_static_m, 1.75, 1e-6);  // walls only
  // a box scripted on the robot's start at t = 0 waits until the robot has left it
  e.time_s = 0;
  e.shape = box(2, 3, 0.3, 0.3);
  s.events.push_back(e);
  const SeedResult behind = run_seed(s, 0);
  EXPECT_EQ(behind.collisions, 0);
  EXPECT_EQ(behind.robots[0].outcome, "success");
  EXPECT_GE(behind.robots[0].min_clearance_static_m, 0.0);
  EXPECT_LT(behind.robots[0].min_clearance_static_m, 0.15);  // it did appear, right behind
}

TEST(RunTest, FastBlindRobotHitsAThinWallInsteadOfTunnelling) {
  Scenario s = base(40, 9);
  s.substeps = 1;  // too few: run_seed raises them to keep every sub-step within r/4
  s.control_period = 0.1;
  s.obstacles.push_back({"thin", Shape{}});
  s.obstacles.back().shape.kind = Shape::Kind::kSegment;
  s.obstacles.back().shape.points = {Vec2d(20, 2), Vec2d(20, 7)};
  RobotSpec r = single("fast", 2, 4.5, 0, 38, 4.5);
  r.params.v_max = 5.0;       // 0.5 m per control period, twice the body diameter
  r.sensor.range_max = 0.01;  // blind: it never sees the wall
  s.robots.push_back(r);
  const SeedResult out = run_seed(s, 0);
  EXPECT_EQ(out.robots[0].outcome, "collision");
  EXPECT_LT(out.robots[0].min_clearance_static_m, 0.0);
  EXPECT_GE(out.robots[0].min_clearance_static_m, -0.25 / 4 - 1e-9);    // caught within r/4
  EXPECT_LT(out.trajectory.back().x_m, 20.0 - 0.25 + 0.25 / 4 + 1e-9);  // stopped at contact
}

TEST(RunTest, ThousandRobotsWith360RayLasersStepWithoutError) {
  Scenario s = base(110, 110);
  s.termination.t_max = 0.3;
  for (int i = 0; i < 1000; ++i) {
    const double x = 3 + 3 * (i % 32), y = 3 + 3 * (i / 32);
    RobotSpec r = single("r" + std::to_string(i), x, y, 0.1 * i, 107 - x, 107 - y);
    r.sensor.noise_sigma = 0.02;
    s.robots.push_back(r);
  }
  const SeedResult out = run_seed(s, 0);
  ASSERT_EQ(out.robots.size(), 1000u);
  EXPECT_EQ(out.trajectory.size(), 3000u);
  EXPECT_EQ(out.collisions, 0);
  EXPECT_EQ(out.outcome, "timeout");
  for (const auto& p : out.trajectory) {
    ASSERT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.v_mps)) << p.robot;
    ASSERT_EQ(p.status, "ok") << p.robot;
  }
  // they all started moving: a drive with one period of latency and 1 m/s^2 covers at most
  // 0.03 m in these 0.3 s
  EXPECT_GT(out.path_length_m, 1000 * 0.01);
}

TEST(RunTest, OverlappingRobotsCollideAndAreStopped) {
  Scenario s = base();
  s.robots.push_back(single("A", 5, 4, 0, 10, 4));
  s.robots.push_back(single("B", 5.3, 4, 0, 10, 6));
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "collision");
  EXPECT_EQ(r.robots[1].outcome, "collision");
  EXPECT_EQ(r.outcome, "collision");
  EXPECT_GE(r.collisions, 2);
  EXPECT_NEAR(r.robots[0].min_clearance_robot_m, -0.2, 1e-9);  // penetration depth
  EXPECT_EQ(r.robots[0].path_length_m, 0.0);
  EXPECT_EQ(r.robots[0].time_s, 0.0);
}

TEST(RunTest, RobotInsideAWallCollides) {
  Scenario s = base();
  s.obstacles.push_back({"wall", box(5, 4, 0.5, 2)});
  s.robots.push_back(single("A", 4.6, 4, 0, 1, 1));
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "collision");
  EXPECT_NEAR(r.robots[0].min_clearance_static_m, -0.1 - 0.25, 1e-9);  // 0.1 inside the box
}

// method.md §5.3: leaving circulation by its time limit is a failure, and its own outcome.
// u_trap/vpf seed 0 circulates from 17 s to 41 s; a T_circ of 5 s ends the episode at 22 s.
TEST(RunTest, ACirculationThatTimesOutIsAFailureOfItsOwn) {
  const SeedResult ok = run_seed(load_scenario("u_trap"), 0);
  ASSERT_EQ(ok.outcome, "success");
  ASSERT_GE(ok.robots[0].circulation_episodes, 1);
  const SeedResult r =
      run_seed(load_scenario("u_trap", {{"controller.circulation_timeout", "5"}}), 0);
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_EQ(r.robots[0].outcome, "circulation_failed");
  EXPECT_EQ(r.outcome, "circulation_failed");
  EXPECT_LT(r.time_s, 25.0);  // stopped there, not at t_max
  EXPECT_EQ(r.collisions, 0);
}

// robots.csv's longest_still_s is method.md §5.3's stuck measure: stillness in any mode. The
// run's own stuck rule (20 s, circulation exempt) ends vpf-kt0 in front of the wall; the
// stillness it measured reaches that rule's 20 s.
TEST(RunTest, LongestStillnessIsMeasuredInEveryMode) {
  const SeedResult stuck = run_seed(load_scenario("wall", {}, "vpf-kt0"), 0);
  ASSERT_EQ(stuck.robots[0].outcome, "stuck");
  EXPECT_NEAR(stuck.robots[0].longest_still_s, 20.0, 0.11);
  const SeedResult free = run_seed(load_scenario("transfer_1"), 0);
  ASSERT_EQ(free.outcome, "success");
  for (const auto& rb : free.robots) {
    EXPECT_LT(rb.longest_still_s, 10.0) << rb.name;
    EXPECT_GE(rb.longest_still_s, 0.0) << rb.name;
  }
}

TEST(RunTest, FarGoalTimesOut) {
  Scenario s = base();
  s.termination.t_max = 2.0;
  s.robots.push_back(single("A", 1, 1, 0, 11, 8));
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "timeout");
  EXPECT_EQ(r.outcome, "timeout");
  EXPECT_NEAR(r.time_s, 2.0, 1e-9);
  EXPECT_EQ(r.trajectory.size(), 20u);
}

TEST(RunTest, PaperTerminationStopsAllAtTheFirstDelivery) {
  Scenario s = base();
  s.termination.mode = Termination::Mode::kPaper;
  s.robots.push_back(single("near", 1, 1, 0, 2, 1));
  s.robots.push_back(single("far", 1, 7, 0, 11, 7));
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "success");
  EXPECT_EQ(r.robots[1].outcome, "timeout");
  EXPECT_LT(r.time_s, 15.0);
  EXPECT_EQ(r.time_s, r.robots[0].time_s);
  s.termination.mode = Termination::Mode::kAll;
  const SeedResult all = run_seed(s, 0);
  EXPECT_EQ(all.outcome, "success");
  EXPECT_GT(all.time_s, r.time_s + 10);
}

TEST(RunTest, AContinuousMissionLoopsDockStationDockUntilTheEnd) {
  Scenario s = base();
  s.termination.mode = Termination::Mode::kContinuous;
  s.termination.t_max = 120;
  s.robots.push_back(single("loop", 2, 2, 0, 8, 2));  // 6 m legs: a few round trips
  s.robots.push_back(single("idle", 1, 7, 0, 0, 0));
  s.robots.back().has_goal = false;  // nothing to carry
  const SeedResult r = run_seed(s, 0);
  // the run lasts its duration: an arrival is not an end
  EXPECT_NEAR(r.time_s, 120.0, 1e-9);
  const RobotResult& loop = r.robots[0];
  EXPECT_EQ(loop.outcome, "success");
  EXPECT_NEAR(loop.time_s, 120.0, 1e-9);
  // 6 m at <= 0.4 m/s is >= 15 s a leg: at most 4 deliveries in 120 s, and it makes several
  EXPECT_GE(loop.pallets_delivered, 3);
  EXPECT_LE(loop.pallets_delivered, 4);
  EXPECT_EQ(r.pallets_delivered, loop.pallets_delivered);
  EXPECT_GT(loop.path_length_m, 6.0 * (2 * loop.pallets_delivered - 1) - 0.5);
  // it stood at its station and back at its dock in turn
  int at_station = 0, at_dock = 0;
  bool last_at_station = false;
  for (const auto& smp : r.trajectory) {
    if (smp.robot != 0 || smp.status != "delivered") {
      continue;
    }
    const bool station = std::hypot(smp.x_m - 8, smp.y_m - 2) < kLocalisedArrival;
    const bool dock = std::hypot(smp.x_m - 2, smp.y_m - 2) < kLocalisedArrival;  // its start
    EXPECT_TRUE(station || dock) << smp.time_s;
    // station first, then dock and station in turn
    EXPECT_TRUE(at_station + at_dock == 0 ? station : station != last_at_station) << smp.time_s;
    at_station += station ? 1 : 0;
    at_dock += dock ? 1 : 0;
    last_at_station = station;
  }
  EXPECT_EQ(at_station, loop.pallets_delivered);
  EXPECT_GE(at_dock, loop.pallets_delivered - 1);
  // a robot without a task succeeds at once, as in every mission, and carries nothing
  EXPECT_EQ(r.robots[1].outcome, "success");
  EXPECT_EQ(r.robots[1].pallets_delivered, 0);
  // a loop's robot that never arrives has delivered nothing: a timeout
  s.robots.resize(1);
  s.robots[0].goal = Vec2d(11.5, 7.5);
  s.termination.t_max = 5;
  const SeedResult none = run_seed(s, 0);
  EXPECT_EQ(none.robots[0].outcome, "timeout");
  EXPECT_EQ(none.pallets_delivered, 0);
}

TEST(RunTest, AContinuousMissionIsRefusedForFormationsAndRoutes) {
  const auto message = [](const std::string& scenario, const std::string& controller) {
    try {
      (void)load_scenario(scenario, {{"termination.mode", "\"continuous\""}}, controller);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("transfer_1", "").find("termination.mode"), std::string::npos);
  EXPECT_NE(message("transfer_1", "").find("is a follower"), std::string::npos);
  EXPECT_NE(message("wall", "agv").find("no return route for controller 'agv'"), std::string::npos);
  EXPECT_EQ(message("wall", "vpf"), "");
  // a goal at the dock would loop without moving
  try {
    (void)load_scenario(
        "wall", {{"termination.mode", "\"continuous\""}, {"robots[0].goal", "[1.05, 0.05]"}});
    ADD_FAILURE() << "a goal at the start was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("has its goal within"), std::string::npos) << e.what();
  }
}

TEST(RunTest, FollowerInItsSlotBehindADeliveredLeaderSucceeds) {
  Scenario s = base();
  RobotSpec l = single("L", 6, 4, 0, 6, 4);  // starts on its goal
  l.role = RobotSpec::Role::kLeader;
  s.robots.push_back(l);
  // controlled point (d = 0.2 ahead) exactly on the slot l_d = 1, psi_d = pi
  s.robots.push_back(follower("F", "L", 6 - 1.0 - 0.2, 4, 0, 1.0, kPiD));
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[0].outcome, "success");
  EXPECT_EQ(r.robots[1].outcome, "success");
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.pallets_delivered, 2);
  EXPECT_LT(r.robots[1].formation_max_l_m, 0.15);
}

TEST(RunTest, FollowerThatCannotSeeItsLeaderEndsStuck) {
  Scenario s = base();
  RobotSpec l = single("L", 6, 4, 0, 6, 4);
  l.role = RobotSpec::Role::kLeader;
  s.robots.push_back(l);
  RobotSpec f = follower("F", "L", 2, 7, 0, 1.0, kPiD);
  f.leader_sensor.max_range = 0.5;  // never visible
  s.robots.push_back(f);
  s.termination.stuck_time = 5;
  s.termination.t_max = 60;
  const SeedResult r = run_seed(s, 0);
  EXPECT_EQ(r.robots[1].outcome, "stuck");
  EXPECT_EQ(r.outcome, "stuck");
  EXPECT_LT(r.time_s, 60.0);
}

TEST(RunTest, ALostFollowerFreesItsSlotForTheOthers) {
  Scenario s = base();
  RobotSpec l = single("L", 6, 4.5, 0, 6, 4.5);  // delivered at once
  l.role = RobotSpec::Role::kLeader;
  s.robots.push_back(l);
  RobotSpec f1 = follower("F1", "L", 1, 8, 0, 1.2, 2.53);  // slot 0 (first priority)
  f1.leader_sensor.max_range = 0.5;                        // never sees L: stuck, then lost
  s.robots.push_back(f1);
  s.robots.push_back(
      follower("F2", "L", 6 - 1.2 * 0.8179 - 0.2, 4.5 + 1.2 * 0.5735, 0, 1.2, -2.53));
  s.termination.stuck_time = 3;
  s.termination.t_max = 12;
  const SeedResult r = run_seed(s, 0);
  ASSERT_EQ(r.robots[1].outcome, "stuck");
  const double lost_at = r.robots[1].time_s;
  // F2's reported formation error is against slot 1 before F1 is lost and slot 0 after
  const Pose2d pl{6, 4.5, 0};
  int before = 0, after = 0;
  for (const auto& p : r.trajectory) {
    if (p.robot != 2 || std::abs(p.time_s - lost_at) < 0.15) {
      continue;
    }
    const Vec2d pf =
        Vec2d(p.x_m, p.y_m) + 0.2 * Vec2d(std::cos(p.theta_rad), std::sin(p.theta_rad));
    const double psi = std::atan2(pf.y() - pl.y, pf.x() - pl.x);
    const double psi_d = p.time_s < lost_at ? -2.53 : 2.53;
    EXPECT_NEAR(p.formation_error_rad, vpf::wrap(psi_d - psi), 1e-9) << p.time_s;
    (p.time_s < lost_at ? before : after) += 1;
  }
  EXPECT_GT(before, 10);
  EXPECT_GT(after, 10);
}

TEST(RunTest, OccludedFollowerRetargetsTheRobotAheadAndReturns) {
  Scenario s = base(25, 10);
  RobotSpec l = single("L", 6, 5, 0, 22, 5);
  l.role = RobotSpec::Role::kLeader;
  s.robots.push_back(l);
  s.robots.push_back(follower("F1", "L", 4.8, 6.0, 0, 1.56, 2.45));
  s.robots.push_back(follower("F2", "L", 3.8, 5, 0, 2.0, kPiD));
  // a post between F2 and L; F1 stays visible from F2 and is ahead of it
  s.obstacles.push_back({"post", box(5.0, 5.0, 0.15, 0.15)});
  WorldEvent gone;
  gone.time_s = 1.0;
  gone.kind = WorldEvent::Kind::kDisappear;
  gone.obstacle = "post";
  s.events.push_back(gone);
  s.termination.t_max = 2.0;
  const SeedResult r = run_seed(s, 0);
  auto target_at = [&](double t) {
    for (const auto& p : r.trajectory) {
      if (p.robot == 2 && std::abs(p.time_s - t) < 1e-6) {
        return p.target;
      }
    }
    return -99;
  };
  EXPECT_EQ(target_at(0.0), 0);
  EXPECT_EQ(target_at(0.1), 0);  // hysteresis: a short occlusion is dead-reckoned
  EXPECT_EQ(target_at(0.3), 1);  // then the robot ahead (F1) is followed
  EXPECT_EQ(target_at(0.9), 1);
  EXPECT_EQ(target_at(1.5), 0);  // the leader is visible again: back to its own slot
  for (const auto& p : r.trajectory) {
    if (p.robot == 1) {
      EXPECT_EQ(p.target, 0);  // F1 always sees L
    }
  }
}

}  // namespace
}  // namespace vpf::sim

namespace vpf::sim {
namespace {

// The chain rule never takes a robot behind the follower (issue #20): in rooms_formation seed
// 1004 (vpf-memory, before it kept the standing-robot rule) F2 and F3 had each lost their own
// leader behind a wall, each took the other for the robot in front by its own stale leader
// estimate, and they circled each other for the rest of the run. No follower may follow, in any
// tick, one that follows it down the tree; seeds 1005 and 1012 chain often.
TEST(RunTest, AFollowerNeverChainsOntoARobotBehindIt) {
  const Scenario family = load_scenario("rooms_formation", {}, "vpf-memory");
  for (const std::uint64_t seed : {1005u, 1012u}) {
    SCOPED_TRACE(seed);
    const Scenario s = scenario_for_seed(family, seed);
    std::vector<int> leader(s.robots.size(), -1);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      for (std::size_t j = 0; j < s.robots.size(); ++j) {
        if (s.robots[j].name == s.robots[i].leader) {
          leader[i] = static_cast<int>(j);
        }
      }
    }
    auto behind = [&](int j, int i) {
      for (int k = leader[static_cast<std::size_t>(j)], hop = 0; k >= 0 && hop < 16;
           k = leader[static_cast<std::size_t>(k)], ++hop) {
        if (k == i) {
          return true;
        }
      }
      return false;
    };
    const SeedResult r = run_seed(family, seed);
    int chained = 0;
    for (const TrajectorySample& p : r.trajectory) {
      if (p.target >= 0 && p.target != leader[static_cast<std::size_t>(p.robot)]) {
        ++chained;
        ASSERT_FALSE(behind(p.target, p.robot))
            << "t=" << p.time_s << " robot " << p.robot << " follows " << p.target;
      }
    }
    EXPECT_GT(chained, 0) << "the seed no longer exercises the chain rule";
  }
}

}  // namespace
}  // namespace vpf::sim
