// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "run/mission.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>

#include "scenario/params.hpp"
#include "shapes.hpp"

namespace vpf::sim {
namespace {

using test::box;
using test::segment;

constexpr double kPiD = 3.141592653589793;

/// The clutter arena of method.md §8b: [-1, 11] x [-5, 5], start (1, y0), goal (9, 0).
Scenario clutter_arena() {
  Scenario s;
  s.world_min = Vec2d(-1, -5);
  s.world_max = Vec2d(11, 5);
  RobotSpec r;
  r.name = "R0";
  r.start = Pose2d{1, 0.1, 0};
  r.has_goal = true;
  r.goal = Vec2d(9, 0);
  s.robots.push_back(r);
  s.clutter.enabled = true;
  s.clutter.area_min = Vec2d(-1, -5);
  s.clutter.area_max = Vec2d(11, 5);
  s.clutter.route_inflation = 0.3;
  return s;
}

TEST(MissionTest, ControllerNamesSetTheirSwitches) {
  RobotSpec r;
  r.controller = "vpf";
  r.params.escape = false;
  EXPECT_TRUE(resolve_params(r, 0.1).escape);
  r.controller = "vpf-reactive";
  EXPECT_FALSE(resolve_params(r, 0.1).escape);
  r.controller = "vpf-paper";
  EXPECT_EQ(resolve_params(r, 0.1).omega_mode, vpf::OmegaMode::kPaperSum);
  EXPECT_FALSE(resolve_params(r, 0.1).escape);
  r.controller = "vpf-kt0";
  EXPECT_EQ(resolve_params(r, 0.1).k_t, 0.0);
  EXPECT_GT(r.params.k_t, 0.0);
  r.controller = "apf";
  EXPECT_EQ(resolve_params(r, 0.2).method, vpf::Method::kApf);
  EXPECT_EQ(resolve_params(r, 0.2).control_period, 0.2);
}

// vpf-memory is vpf with a map: every robot, leader or follower, runs with vpf's parameters
// but `memory`, the standing-robot rule included (every other name but vpf turns it off); it
// used to lose the rule, while the run's recorded parameters said it kept it.
TEST(MissionTest, TheMemoryModeIsVpfWithAMap) {
  const Scenario memory = load_scenario("narrow_passage", {}, "vpf-memory");
  const Scenario vpf = load_scenario("narrow_passage", {}, "vpf");
  ASSERT_EQ(memory.robots.size(), 3u);
  for (std::size_t i = 0; i < memory.robots.size(); ++i) {
    const RobotSpec& r = memory.robots[i];
    SCOPED_TRACE(r.name);
    vpf::Params<double> p = resolve_params(r, 0.1);
    const vpf::Params<double> q = resolve_params(vpf.robots[i], 0.1);
    EXPECT_TRUE(p.memory);
    EXPECT_FALSE(q.memory);
    EXPECT_GT(p.stationary_time, 0.0);
    EXPECT_EQ(p.stationary_time, r.params.stationary_time);  // as recorded
    for (const loader::ParamField& f : loader::param_fields()) {
      EXPECT_EQ(p.*f.member, q.*f.member) << f.key;
    }
    EXPECT_EQ(p.method, q.method);
    EXPECT_EQ(p.escape, q.escape);
    EXPECT_EQ(p.gnron, q.gnron);
    EXPECT_EQ(p.gap_close, q.gap_close);
    EXPECT_EQ(p.obstacle_mode, q.obstacle_mode);
    EXPECT_EQ(p.vortex_sign, q.vortex_sign);
    EXPECT_EQ(p.omega_mode, q.omega_mode);
    EXPECT_EQ(p.speed_mode, q.speed_mode);
  }
  RobotSpec r = vpf.robots.back();
  r.controller = "vpf-reactive";  // the other names still turn the rule off
  EXPECT_EQ(resolve_params(r, 0.1).stationary_time, 0.0);
}

// A controller name's defaults (vpf-reactive and the baselines: no standing-robot rule; vpf-kt0:
// k_t = 0; vpf-paper: the paper's omega) give way to a key the scenario or a --set gives: the
// explicit setting used to be dropped without a word while the name's value ran. What ran is
// what the recorded parameters (the canonical text) say.
TEST(MissionTest, AKeyGivenExplicitlyWinsOverTheControllerNamesDefault) {
  struct Case {
    const char* name;
    const char* key;
    const char* value;
    double (*read)(const vpf::Params<double>&);
    double named;  // the name's default, without the key
    double given;
  };

  const std::vector<Case> cases = {{"vpf-reactive", "controller.stationary_time", "3",
                                    [](const vpf::Params<double>& p) {
                                      return p.stationary_time;
                                    },
                                    0.0, 3.0},
                                   {"dwa", "controller.stationary_time", "2.5",
                                    [](const vpf::Params<double>& p) {
                                      return p.stationary_time;
                                    },
                                    0.0, 2.5},
                                   {"vpf-kt0", "controller.k_t", "0.15",
                                    [](const vpf::Params<double>& p) {
                                      return p.k_t;
                                    },
                                    0.0, 0.15},
                                   {"vpf-paper", "controller.omega_mode", "\"resultant\"",
                                    [](const vpf::Params<double>& p) {
                                      return p.omega_mode == vpf::OmegaMode::kPaperSum ? 1.0 : 0.0;
                                    },
                                    1.0, 0.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.name) + " " + c.key);
    const Scenario named = load_scenario("wall", {}, c.name);
    const Scenario given = load_scenario("wall", {{c.key, c.value}}, c.name);
    ASSERT_EQ(given.robots.size(), 1u);
    EXPECT_EQ(c.read(resolve_params(named.robots[0], 0.1)), c.named);
    EXPECT_EQ(c.read(given.robots[0].params), c.given);                // as recorded
    EXPECT_EQ(c.read(resolve_params(given.robots[0], 0.1)), c.given);  // as run
  }
}

TEST(MissionTest, StartJitterStaysInItsBoundsAndTrapsDrawY) {
  Scenario s;
  s.world_min = Vec2d(-10, -10);
  s.world_max = Vec2d(10, 10);
  RobotSpec r;
  r.name = "a";
  r.start = Pose2d{0, 0, 0.5};
  s.robots.push_back(r);
  r.name = "b";
  r.start = Pose2d{3, 0, 0};
  s.robots.push_back(r);
  double max_dx = 0, max_dth = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto p = randomized_starts(s, seed);
    ASSERT_EQ(p.size(), 2u);
    EXPECT_LE(std::abs(p[0].x), 0.1);
    EXPECT_LE(std::abs(p[0].y), 0.1);
    EXPECT_LE(std::abs(p[0].theta - 0.5), 0.0873);
    max_dx = std::max(max_dx, std::abs(p[0].x));
    max_dth = std::max(max_dth, std::abs(p[0].theta - 0.5));
  }
  EXPECT_GT(max_dx, 0.09);  // the jitter is really applied
  EXPECT_GT(max_dth, 0.08);
  // robot b's draws do not depend on robot a (own stream): remove a, b stays the same
  Scenario only_b = s;
  only_b.robots.erase(only_b.robots.begin());
  EXPECT_EQ(randomized_starts(only_b, 5)[0].x, randomized_starts(s, 5)[1].x);
  s.randomization.start_y_range = true;
  s.randomization.y_lo = 0;
  s.randomization.y_hi = 0.1;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto p = randomized_starts(s, seed);
    EXPECT_GE(p[0].y, 0.0);
    EXPECT_LT(p[0].y, 0.1);
  }
}

TEST(MissionTest, JitterNeverPlacesARobotInsideAnObstacle) {
  Scenario s;
  s.world_min = Vec2d(-10, -10);
  s.world_max = Vec2d(10, 10);
  s.obstacles.push_back({"w", box(0.3, 0, 0.02, 2)});  // 0.03 m from the nominal body
  RobotSpec r;
  r.name = "a";
  r.start = Pose2d{0, 0, 0};
  s.robots.push_back(r);
  const StaticGeom g = make_geom(s.obstacles[0].shape);
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const auto p = randomized_starts(s, seed);
    EXPECT_GE(disc_clearance(g, p[0].position(), 0.25), 0.0) << seed;
  }
}

TEST(MissionTest, RouteCheckSeesGapsWiderThanTheInflatedRobot) {
  std::vector<StaticGeom> g;
  // a wall across the room at x = 5 with a gap of width w at y in [4.5, 4.5 + w]
  auto wall_with_gap = [&](double w) {
    g.clear();
    for (const auto& s :
         {segment(Vec2d(0, 0), Vec2d(10, 0)), segment(Vec2d(10, 0), Vec2d(10, 10)),
          segment(Vec2d(10, 10), Vec2d(0, 10)), segment(Vec2d(0, 10), Vec2d(0, 0)),
          segment(Vec2d(5, 0), Vec2d(5, 4.5)), segment(Vec2d(5, 4.5 + w), Vec2d(5, 10))}) {
      g.push_back(make_geom(s));
    }
  };
  const std::vector<std::pair<Vec2d, Vec2d>> pair = {{Vec2d(2, 2), Vec2d(8, 8)}};
  wall_with_gap(0.8);  // 0.8 > 2 * 0.3 + cell
  EXPECT_TRUE(route_exists(g, Vec2d(0, 0), Vec2d(10, 10), pair, 0.3));
  wall_with_gap(0.5);  // 0.5 < 2 * 0.3
  EXPECT_FALSE(route_exists(g, Vec2d(0, 0), Vec2d(10, 10), pair, 0.3));
  EXPECT_TRUE(route_exists(g, Vec2d(0, 0), Vec2d(10, 10), pair, 0.2));
  // same side of the wall: always joined
  EXPECT_TRUE(route_exists(g, Vec2d(0, 0), Vec2d(10, 10), {{Vec2d(2, 2), Vec2d(3, 8)}}, 0.3));
}

TEST(MissionTest, ClutterMeetsDensityKeepsClearAndLeavesARoute) {
  const Scenario s = clutter_arena();
  const auto starts = randomized_starts(s, 0);
  const double area = 12.0 * 10.0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto clutter = generate_clutter(s, starts, seed);
    ASSERT_FALSE(clutter.empty());
    double covered = 0;
    std::vector<StaticGeom> all;
    for (const auto& o : clutter) {
      const StaticGeom g = make_geom(o.shape);
      covered += o.shape.kind == Shape::Kind::kBox
                     ? 4 * o.shape.half_extents.x() * o.shape.half_extents.y()
                     : kPiD * o.shape.radius * o.shape.radius;
      if (o.shape.kind == Shape::Kind::kBox) {
        EXPECT_GE(o.shape.half_extents.minCoeff(), 0.2);
        EXPECT_LE(o.shape.half_extents.maxCoeff(), 0.5);
      } else {
        ASSERT_EQ(o.shape.kind, Shape::Kind::kCircle);
        EXPECT_GE(o.shape.radius, 0.15);
        EXPECT_LE(o.shape.radius, 0.4);
      }
      EXPECT_GE(disc_clearance(g, starts[0].position(), 0.25), s.clutter.keep_clear);
      EXPECT_GE(disc_clearance(g, Vec2d(9, 0), 0.25), s.clutter.keep_clear);
      EXPECT_GE(g.aabb_min.x(), -1.0 - 1e-9);
      EXPECT_LE(g.aabb_max.y(), 5.0 + 1e-9);
      all.push_back(g);
    }
    EXPECT_GE(covered, 0.12 * area);
    EXPECT_LT(covered, 0.12 * area + 1.0);  // one obstacle at most past the target
    for (const auto& seg :
         {segment(Vec2d(-1, -5), Vec2d(11, -5)), segment(Vec2d(11, -5), Vec2d(11, 5)),
          segment(Vec2d(11, 5), Vec2d(-1, 5)), segment(Vec2d(-1, 5), Vec2d(-1, -5))}) {
      all.push_back(make_geom(seg));
    }
    EXPECT_TRUE(
        route_exists(all, Vec2d(-1, -5), Vec2d(11, 5), {{starts[0].position(), Vec2d(9, 0)}}, 0.3));
    // deterministic per seed, different across seeds
    const auto again = generate_clutter(s, starts, seed);
    ASSERT_EQ(again.size(), clutter.size());
    EXPECT_EQ(again.front().shape.center, clutter.front().shape.center);
    EXPECT_NE(generate_clutter(s, starts, seed + 100).front().shape.center,
              clutter.front().shape.center);
  }
}

TEST(MissionTest, ClutterWithoutAnyRouteFailsLoudly) {
  Scenario s = clutter_arena();
  s.obstacles.push_back({"barrier", box(5, 0, 0.1, 5)});  // splits the arena
  s.clutter.density = 0.01;
  s.clutter.max_attempts = 3;
  EXPECT_THROW(generate_clutter(s, randomized_starts(s, 0), 0), std::runtime_error);
}

// issue #16: it used to retry max_attempts times (up to 100,000 of ~13 ms) before failing
TEST(MissionTest, ClutterWithoutARouteOnTheBareGeometryFailsAtOnce) {
  Scenario s = clutter_arena();
  const std::vector<Pose2d> starts = randomized_starts(s, 0);
  EXPECT_TRUE(clutter_route_possible(s, starts));
  s.obstacles.push_back({"barrier", box(5, 0, 0.1, 5)});  // splits the arena
  s.clutter.max_attempts = 1000;
  EXPECT_FALSE(clutter_route_possible(s, starts));
  try {
    (void)generate_clutter(s, starts, 0);
    ADD_FAILURE() << "clutter drawn in a split arena";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("even without clutter"), std::string::npos) << e.what();
  }
}

// a layout that is only unlucky (a 2 m corridor half filled with boxes up to 1.8 m) stops at
// the deterministic work budget, not after max_attempts
TEST(MissionTest, ClutterStopsAtItsWorkBudget) {
  Scenario s = clutter_arena();
  s.world_min = Vec2d(-1, -1);
  s.world_max = Vec2d(11, 1);
  s.robots[0].start = Pose2d{0, 0, 0};
  s.robots[0].goal = Vec2d(10, 0);
  s.clutter.area_min = s.world_min;
  s.clutter.area_max = s.world_max;
  s.clutter.density = 0.5;
  s.clutter.box_half_min = 0.5;
  s.clutter.box_half_max = 0.9;
  s.clutter.pillar_radius_min = 0.5;
  s.clutter.pillar_radius_max = 0.9;
  s.clutter.keep_clear = 0.3;
  s.clutter.max_attempts = 1000;
  const std::vector<Pose2d> starts = randomized_starts(s, 0);
  ASSERT_TRUE(clutter_route_possible(s, starts));
  const double per_attempt = route_grid_cells(s.world_min, s.world_max);
  EXPECT_EQ(per_attempt, 240.0 * 40.0);
  try {
    (void)generate_clutter(s, starts, 0, 20 * per_attempt);
    ADD_FAILURE() << "a route through a corridor half filled with large boxes";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(" attempts (the work budget"), std::string::npos) << what;
  }
}

TEST(MissionTest, ClutteredRunIsCollisionFreeAndNeverOverlapsAtStart) {
  Scenario s = clutter_arena();
  s.termination.t_max = 5;
  const SeedResult r = run_seed(s, 4);
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_GT(r.robots[0].min_clearance_static_m, 0.0);
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
}  // namespace vpf::sim
