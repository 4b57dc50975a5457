// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The mapped AMR of issue #23: its grid map, its shortest path around a known wall, its
// replanning around an obstacle that is not in the map, and the whole controller "amr" past
// the trap walls that stop DWA alone.

#include "run/amr.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "shapes.hpp"
#include "world/clearance.hpp"
#include "world/occupancy.hpp"

namespace vpf::sim {
namespace {

double path_length(const std::vector<Vec2d>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    l += (p[i] - p[i - 1]).norm();
  }
  return l;
}

// the least clearance of the polyline to the shape, sampled every centimetre
double path_clearance(const std::vector<Vec2d>& p, const StaticGeom& g) {
  double c = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double l = (p[i] - p[i - 1]).norm();
    for (double s = 0; s <= l; s += 0.01) {
      c = std::min(c, signed_distance(g, p[i - 1] + (p[i] - p[i - 1]) * (s / l)));
    }
  }
  return c;
}

TEST(AmrTest, TheGridBlocksTheCellsWithinTheInflationOfAShape) {
  const std::vector<StaticGeom> geoms = {make_geom(test::box(2, 2, 0.5, 0.5))};
  const OccupancyGrid g(geoms, Vec2d(0, 0), Vec2d(4, 4), 0.3, 0.1);
  ASSERT_EQ(g.nx(), 40);
  ASSERT_EQ(g.ny(), 40);
  int blocked = 0;
  for (int y = 0; y < g.ny(); ++y) {
    for (int x = 0; x < g.nx(); ++x) {
      const bool near = signed_distance(geoms[0], g.centre(x, y)) < 0.3;
      EXPECT_EQ(g.blocked(g.index(x, y)), near) << x << " " << y;
      blocked += near ? 1 : 0;
    }
  }
  EXPECT_GT(blocked, 100);
}

TEST(AmrTest, TheShortestPathGoesAroundAKnownWallAtItsInflation) {
  // a wall across the straight line from (0, 0) to (6, 0), open above and below
  const std::vector<StaticGeom> geoms = {make_geom(test::segment(Vec2d(3, -1), Vec2d(3, 1.5)))};
  const OccupancyGrid g(geoms, Vec2d(-1, -3), Vec2d(7, 3), 0.4, 0.05);
  const std::vector<Vec2d> p = shortest_path(g, Vec2d(0, 0), Vec2d(6, 0), 0.3);
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p.front(), Vec2d(0, 0));
  EXPECT_EQ(p.back(), Vec2d(6, 0));
  EXPECT_GE(path_clearance(p, geoms[0]), 0.4 - 0.05);  // within a cell of the inflation
  // around the nearer end (y = -1), about as short as the taut string past it
  const double taut = 2 * std::hypot(3.0, 1.4);
  EXPECT_GT(path_length(p), taut - 0.1);
  EXPECT_LT(path_length(p), taut + 0.3);
  for (const Vec2d& q : p) {
    EXPECT_LT(q.y(), 0.5);  // not the far way round
  }
  // without the wall: the straight line
  const OccupancyGrid open({}, Vec2d(-1, -3), Vec2d(7, 3), 0.4, 0.05);
  EXPECT_EQ(shortest_path(open, Vec2d(0, 0), Vec2d(6, 0), 0.3).size(), 2u);
  // walled in: no path
  const std::vector<StaticGeom> box = {make_geom(test::segment(Vec2d(-1, 2), Vec2d(7, 2))),
                                       make_geom(test::segment(Vec2d(-1, -2), Vec2d(7, -2))),
                                       make_geom(test::segment(Vec2d(3, -2), Vec2d(3, 2)))};
  const OccupancyGrid shut(box, Vec2d(-1, -3), Vec2d(7, 3), 0.4, 0.05);
  EXPECT_TRUE(shortest_path(shut, Vec2d(0, 0), Vec2d(6, 0), 0.3).empty());
}

TEST(AmrTest, TheNavigatorReplansAroundWhatItSeesWhenItMakesNoProgress) {
  AmrMaps maps({}, Vec2d(-1, -3), Vec2d(9, 3));  // an empty map: the straight line
  AmrNavigator nav(maps, {0.35}, Vec2d(0, 0), Vec2d(8, 0));
  ASSERT_EQ(nav.path().size(), 2u);
  // the robot stands at x = 2 in front of a crate the map does not have (returns at x = 2.6)
  Scan scan;
  scan.full_circle = true;
  scan.range_max = 5;
  for (int k = 0; k < 180; ++k) {
    const double a = -vpf::kPi<double> + (k + 0.5) * 2 * vpf::kPi<double> / 180;
    const double r =
        std::abs(a) < 0.4 ? 0.6 / std::cos(a) : std::numeric_limits<double>::infinity();
    (void)scan.push_back(a, r, std::isfinite(r) ? vpf::HitClass::kStatic : vpf::HitClass::kNone);
  }
  const Pose2d pose{2, 0, 0};
  Vec2d w = nav.waypoint(pose, 0.0, scan);
  EXPECT_NEAR(w.y(), 0.0, 1e-12);  // along the straight line
  for (double t = 0.1; t < AmrSpec{}.replan_time - 0.05; t += 0.1) {
    w = nav.waypoint(pose, t, scan);
  }
  EXPECT_EQ(nav.replans(), 0);
  w = nav.waypoint(pose, AmrSpec{}.replan_time + 0.01, scan);
  EXPECT_EQ(nav.replans(), 1);
  ASSERT_GE(nav.path().size(), 3u);  // around the crate now
  EXPECT_GT(std::abs(w.y()), 0.05);
  const StaticGeom crate = make_geom(test::segment(Vec2d(2.6, -0.26), Vec2d(2.6, 0.26)));
  EXPECT_GE(path_clearance(nav.path(), crate), 0.35 - 0.05);
}

TEST(AmrTest, ItsKeysAreReadPerRobotAndChangeWhenItReplans) {
  // [amr] at the top level for every robot; canonical only for the robots it plans for
  const Scenario s =
      load_scenario("wall", {{"amr.replan_time", "2.5"}, {"amr.lookahead", "0.8"}}, "amr");
  EXPECT_EQ(s.robots.at(0).amr.replan_time, 2.5);
  EXPECT_EQ(s.robots.at(0).amr.lookahead, 0.8);
  EXPECT_EQ(s.robots.at(0).amr.margin, AmrSpec{}.margin);
  EXPECT_NE(
      canonical_text(s).find("[robots.amr]\nmargin = 0.1\nlookahead = 0.8\nreplan_time = 2.5\n"),
      std::string::npos);
  EXPECT_EQ(canonical_text(load_scenario("wall")).find("[robots.amr]"), std::string::npos);
  // the navigator replans after replan_time without progress, not after the default
  AmrMaps maps({}, Vec2d(-1, -3), Vec2d(9, 3));
  AmrSpec spec;
  spec.replan_time = 2.0;
  AmrNavigator nav(maps, {0.35}, Vec2d(0, 0), Vec2d(8, 0), spec);
  Scan scan;
  scan.full_circle = true;
  scan.range_max = 5;
  (void)scan.push_back(0.0, 0.6, vpf::HitClass::kStatic);
  const Pose2d pose{2, 0, 0};
  for (double t = 0; t < 1.95; t += 0.1) {
    (void)nav.waypoint(pose, t, scan);
  }
  EXPECT_EQ(nav.replans(), 0);
  (void)nav.waypoint(pose, 2.01, scan);
  EXPECT_EQ(nav.replans(), 1);
}

TEST(AmrTest, TheMappedAmrPassesTheTrapWallsThatStopTheDwaAlone) {
  // wall and u_trap: a goal behind a wall across its line. DWA alone stands in front of it
  // (the local minimum of a local planner); on the map's path the same DWA gets there
  for (const char* name : {"wall", "u_trap"}) {
    SCOPED_TRACE(name);
    const SeedResult dwa = run_seed(load_scenario(name, {}, "dwa"), 0);
    EXPECT_NE(dwa.outcome, "success");
    const SeedResult amr = run_seed(load_scenario(name, {}, "amr"), 0);
    EXPECT_EQ(amr.outcome, "success");
    EXPECT_EQ(amr.collisions, 0);
  }
}

}  // namespace
}  // namespace vpf::sim
