// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Procedural layout families (issue #20, src/scenario/layout.cpp): every seed's layout keeps
// the family's promises (robots clear of the walls, a route for the inflated robot from every
// start to its goal, the family's own shape rules), is the same for the same seed, and differs
// between seeds; a run of a family scenario uses the seed's layout.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"
#include "run/people.hpp"
#include "scenario/clutter.hpp"
#include "world/clearance.hpp"

namespace vpf {
namespace {

using sim::LayoutSpec;
using sim::Scenario;
using sim::Vec2d;

constexpr std::uint64_t kSeeds = 40;

std::vector<sim::StaticGeom> geoms_of(const Scenario& s) {
  return sim::scenario_geoms(s);
}

/// Smallest clearance of the straight segment a-b to the walls "layout_N" (sampled at 2 cm).
double segment_clearance(const Scenario& s, const Vec2d& a, const Vec2d& b) {
  double best = 1e9;
  for (const auto& o : s.obstacles) {
    if (o.name.rfind("layout_", 0) != 0) {
      continue;
    }
    const sim::StaticGeom g = sim::make_geom(o.shape);
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.02));
    for (int k = 0; k <= n; ++k) {
      best = std::min(best, sim::signed_distance(g, a + (b - a) * (double(k) / n)));
    }
  }
  return best;
}

/// The invariants every family promises, on seeds 0..kSeeds.
void expect_layout_invariants(const std::string& name,
                              const std::vector<std::pair<std::string, std::string>>& sets = {}) {
  SCOPED_TRACE(name);
  const Scenario base = sim::load_scenario(name, sets);
  ASSERT_NE(base.layout.family, LayoutSpec::Family::kNone);
  std::set<std::string> distinct;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    SCOPED_TRACE(seed);
    const Scenario s = sim::scenario_for_seed(base, seed);
    ASSERT_FALSE(s.robots.empty());
    EXPECT_GT(s.obstacles.size() + s.stations.size(), base.obstacles.size() + base.stations.size());
    const auto geoms = geoms_of(s);
    std::vector<std::pair<Vec2d, Vec2d>> pairs;
    const std::vector<Vec2d> targets = sim::route_targets(s);
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const auto& r = s.robots[i];
      for (const auto& g : geoms) {
        EXPECT_GE(sim::disc_clearance(g, r.start.position(), r.params.radius), 0.1) << r.name;
        if (r.has_goal) {
          EXPECT_GE(sim::disc_clearance(g, r.goal, r.params.radius), 0.0) << r.name;
        }
      }
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE((s.robots[j].start.position() - r.start.position()).norm(),
                  r.params.radius + s.robots[j].params.radius + 0.1);
      }
      if (std::isfinite(targets[i].x())) {
        pairs.emplace_back(r.start.position(), targets[i]);
      }
    }
    EXPECT_TRUE(
        sim::route_exists(geoms, s.world_min, s.world_max, pairs, base.layout.route_inflation));
    // the same seed draws the same layout
    const Scenario again = sim::scenario_for_seed(base, seed);
    ASSERT_EQ(again.obstacles.size(), s.obstacles.size());
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      EXPECT_EQ(again.obstacles[k].shape.center, s.obstacles[k].shape.center);
      EXPECT_EQ(again.obstacles[k].shape.half_extents, s.obstacles[k].shape.half_extents);
    }
    std::string key;
    for (const auto& o : s.obstacles) {
      key += std::to_string(o.shape.center.x()) + "," + std::to_string(o.shape.center.y()) + ";";
    }
    for (const auto& o : s.stations) {
      key += std::to_string(o.shape.center.x()) + "," + std::to_string(o.shape.center.y()) + ";";
    }
    distinct.insert(key + std::to_string(s.robots.front().start.x));
  }
  EXPECT_EQ(distinct.size(), kSeeds) << "every seed draws its own layout";
}

TEST(LayoutTest, EveryFamilyKeepsItsInvariantsOnEverySeed) {
  for (const char* name :
       {"rooms", "maze", "corridor_traffic", "dead_ends", "rooms_formation", "maze_formation"}) {
    expect_layout_invariants(name);
  }
  // halls of up to 120 robots (the route check of 40 halls of 1,000 would take a minute)
  expect_layout_invariants("hall", {{"layout.robots", "[10, 120]"}});
  expect_layout_invariants("people");
}

TEST(LayoutTest, PeopleWalkWithoutSteppingIntoAnythingAndTheLaserSeesThem) {
  const Scenario base = sim::load_scenario("people");
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = sim::scenario_for_seed(base, seed);
    counts.insert(s.pedestrians.size());
    EXPECT_GE(s.pedestrians.size(), 4u);
    EXPECT_LE(s.pedestrians.size(), 12u);
    for (const auto& q : s.pedestrians) {
      EXPECT_GE(q.speed, 0.8);
      EXPECT_LE(q.speed, 1.4);
      // each is the obstacle of its name
      EXPECT_EQ(std::count_if(s.obstacles.begin(), s.obstacles.end(),
                              [&](const sim::Obstacle& o) {
                                return o.name == q.name && o.shape.center == q.start;
                              }),
                1);
    }
  }
  EXPECT_GE(counts.size(), 6u) << "the number of pedestrians is drawn per seed";

  // seed 3 stepped: every pedestrian walks, never within the margin of a wall, a robot or
  // another pedestrian (robots may close in after the pedestrians' step: half a tick of
  // v_max), and the robots' lasers return from them
  const Scenario s = sim::scenario_for_seed(base, 3);
  sim::Simulation sim(base, 3);
  Scenario walls = s;
  walls.obstacles.erase(std::remove_if(walls.obstacles.begin(), walls.obstacles.end(),
                                       [](const sim::Obstacle& o) {
                                         return o.name.rfind("layout_person_", 0) == 0;
                                       }),
                        walls.obstacles.end());
  const auto wall_geoms = geoms_of(walls);
  std::vector<double> walked(s.pedestrians.size(), 0.0);
  std::vector<Vec2d> last;
  for (const auto& q : s.pedestrians) {
    last.push_back(q.start);
  }
  int returns_from_people = 0;
  for (int tick = 0; tick < 300 && !sim.finished(); ++tick) {
    const auto& obs = sim.observe();
    const sim::World& w = sim.world();
    for (std::size_t k = 0; k < s.pedestrians.size(); ++k) {
      const sim::Shape* shape = w.obstacle_shape(s.pedestrians[k].name);
      ASSERT_NE(shape, nullptr);
      const Vec2d p = shape->center;
      const double r = shape->radius;
      walked[k] += (p - last[k]).norm();
      EXPECT_LE((p - last[k]).norm(), s.pedestrians[k].speed * 0.1 + 1e-9);
      last[k] = p;
      for (const auto& g : wall_geoms) {
        EXPECT_GE(sim::disc_clearance(g, p, r), sim::kPedestrianMargin - 1e-9) << tick;
      }
      for (std::size_t j = 0; j < k; ++j) {
        EXPECT_GE((w.obstacle_shape(s.pedestrians[j].name)->center - p).norm(),
                  2 * r + sim::kPedestrianMargin - 1e-9);
      }
      for (int i = 0; i < w.robot_count(); ++i) {
        EXPECT_GT((w.robot_pose(i).position() - p).norm(), r + w.robot_radius(i)) << tick;
      }
    }
    for (const auto& o : obs) {
      if (o.done) {
        continue;
      }
      const sim::Pose2d& pose = w.robot_pose(o.robot);
      for (int k = 0; k < o.scan.count; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if (!(o.scan.range[ku] < o.scan.range_max)) {
          continue;
        }
        const double a = pose.theta + o.scan.angle[ku];
        const Vec2d hit = pose.position() + o.scan.range[ku] * Vec2d(std::cos(a), std::sin(a));
        for (const auto& q : s.pedestrians) {
          const double d = (w.obstacle_shape(q.name)->center - hit).norm() - q.radius;
          returns_from_people += std::abs(d) < 0.15 ? 1 : 0;  // noise and localisation
        }
      }
    }
    sim.step();
  }
  for (std::size_t k = 0; k < walked.size(); ++k) {
    EXPECT_GT(walked[k], 2.0) << s.pedestrians[k].name << " walks";
  }
  EXPECT_GT(returns_from_people, 100);
}

TEST(LayoutTest, AHallGivesEveryRobotItsOwnDeliveryPointInTheDrawnFlow) {
  const Scenario base = sim::load_scenario("hall", {{"layout.robots", "[40, 400]"}});
  std::set<std::string> flows;
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    SCOPED_TRACE(seed);
    const Scenario s = sim::scenario_for_seed(base, seed);
    const std::size_t n = s.robots.size();
    ASSERT_GE(n, 40u);
    ASSERT_LE(n, 400u);
    counts.insert(n);
    // the hall is sized for its fleet: the world holds every station and every robot
    double field_x0 = 1e9, field_x1 = -1e9, field_y0 = 1e9, field_y1 = -1e9;
    for (const auto& st : s.stations) {
      EXPECT_EQ(st.delivery_points.size(), 8u);
      field_x0 = std::min(field_x0, st.shape.center.x());
      field_x1 = std::max(field_x1, st.shape.center.x());
      field_y0 = std::min(field_y0, st.shape.center.y());
      field_y1 = std::max(field_y1, st.shape.center.y());
    }
    const Vec2d mid(0.5 * (field_x0 + field_x1), 0.5 * (field_y0 + field_y1));
    std::set<std::pair<double, double>> points;
    std::set<std::string> names;
    int west = 0, far = 0;  // robots from the west dock; robots delivering to their far half
    for (const auto& r : s.robots) {
      EXPECT_TRUE(names.insert(r.name).second);
      ASSERT_TRUE(r.has_goal);
      const auto st = std::find_if(s.stations.begin(), s.stations.end(), [&](const auto& x) {
        return x.name == r.station;
      });
      ASSERT_NE(st, s.stations.end()) << r.name;
      EXPECT_NE(std::find(st->delivery_points.begin(), st->delivery_points.end(), r.goal),
                st->delivery_points.end())
          << r.name << ": its goal is a delivery point of its station";
      EXPECT_TRUE(points.insert({r.goal.x(), r.goal.y()}).second) << r.name << " shares a point";
      EXPECT_GT(r.start.x, s.world_min.x());
      EXPECT_LT(r.start.x, s.world_max.x());
      EXPECT_GT(r.start.y, s.world_min.y());
      EXPECT_LT(r.start.y, s.world_max.y());
      // docks are outside the station field
      EXPECT_TRUE(r.start.x < field_x0 || r.start.x > field_x1 || r.start.y < field_y0 ||
                  r.start.y > field_y1)
          << r.name;
      west += r.name[0] == 'W' ? 1 : 0;
      switch (r.name[0]) {
        case 'W':
          far += r.goal.x() > mid.x() ? 1 : 0;
          break;
        case 'E':
          far += r.goal.x() < mid.x() ? 1 : 0;
          break;
        case 'S':
          far += r.goal.y() > mid.y() ? 1 : 0;
          break;
        default:
          ASSERT_EQ(r.name[0], 'N') << r.name;
          far += r.goal.y() < mid.y() ? 1 : 0;
          break;
      }
    }
    // the field's middle by its stations is not quite the generator's: a few points off
    const double far_share = static_cast<double>(far) / static_cast<double>(n);
    if (static_cast<std::size_t>(west) == n) {
      flows.insert("one_way");  // one dock: everyone from the west, to the east half
      EXPECT_GE(far_share, 0.85);
    } else if (far_share > 0.85) {
      flows.insert("crossing");  // every dock to its far half
      EXPECT_GE(static_cast<std::size_t>(west), n / 4);
    } else {
      flows.insert("mixed");  // a station anywhere: about half in the far half
      EXPECT_GT(far_share, 0.3);
      EXPECT_LT(far_share, 0.7);
    }
  }
  EXPECT_EQ(flows.size(), 3u) << "crossing, one_way and mixed all occur";
  EXPECT_GE(counts.size(), 20u) << "the robot count is drawn per seed";
}

TEST(LayoutTest, AFixedLayoutIsItsOwnScenarioOfEverySeed) {
  const Scenario s = sim::load_scenario("u_trap");
  const Scenario t = sim::scenario_for_seed(s, 7);
  EXPECT_EQ(t.obstacles.size(), s.obstacles.size());
  EXPECT_EQ(t.robots.front().start.x, s.robots.front().start.x);
  EXPECT_EQ(t.canonical, s.canonical);
}

TEST(LayoutTest, RoomsHideTheDoorsFromTheStraightLineToTheGoal) {
  const Scenario base = sim::load_scenario("rooms");
  int blocked = 0;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = sim::scenario_for_seed(base, seed);
    const auto& r = s.robots.front();
    blocked += segment_clearance(s, r.start.position(), r.goal) < 0 ? 1 : 0;
  }
  // start and goal are in different rooms, and no door is where their line crosses a wall
  EXPECT_GE(blocked, static_cast<int>(kSeeds) - 2);
}

TEST(LayoutTest, DeadEndsStandOnTheStraightLineToTheGoal) {
  const Scenario base = sim::load_scenario("dead_ends");
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = sim::scenario_for_seed(base, seed);
    const auto& r = s.robots.front();
    EXPECT_LT(segment_clearance(s, r.start.position(), r.goal), 0.0) << seed;
  }
}

TEST(LayoutTest, CorridorTrafficRunsBothWaysWithTheDrawnNumberOfRobots) {
  const Scenario base = sim::load_scenario("corridor_traffic");
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const Scenario s = sim::scenario_for_seed(base, seed);
    const std::size_t n = s.robots.size();
    EXPECT_GE(n, static_cast<std::size_t>(base.layout.robots[0]));
    EXPECT_LE(n, static_cast<std::size_t>(base.layout.robots[1]));
    counts.insert(n);
    std::size_t eastward = 0;
    std::set<std::string> names;
    const double mid = 0.5 * (s.world_min.x() + s.world_max.x());
    for (const auto& r : s.robots) {
      EXPECT_TRUE(names.insert(r.name).second);
      EXPECT_TRUE(r.has_goal);
      // every robot crosses from one bay to the other
      EXPECT_LT((r.start.x - mid) * (r.goal.x() - mid), 0.0) << r.name;
      eastward += r.start.x < mid ? 1 : 0;
    }
    EXPECT_EQ(eastward, (n + 1) / 2);
  }
  EXPECT_GE(counts.size(), 6u) << "the robot count is drawn per seed";
}

TEST(LayoutTest, FormationsKeepTheDrawnNumberOfFollowersInTheirSlots) {
  for (const char* name : {"rooms_formation", "maze_formation"}) {
    SCOPED_TRACE(name);
    const Scenario base = sim::load_scenario(name);
    std::set<std::size_t> counts;
    for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
      const Scenario s = sim::scenario_for_seed(base, seed);
      const std::size_t followers = s.robots.size() - 1;
      EXPECT_GE(followers, static_cast<std::size_t>(base.layout.followers[0]));
      EXPECT_LE(followers, static_cast<std::size_t>(base.layout.followers[1]));
      counts.insert(followers);
      for (std::size_t i = 1; i < s.robots.size(); ++i) {
        const auto& f = s.robots[i];
        const auto& l = s.robots[i - 1];  // the column: each follows the robot ahead
        ASSERT_EQ(f.leader, l.name);
        const Vec2d slot =
            l.start.position() + f.slot_range * Vec2d(std::cos(l.start.theta + f.slot_bearing),
                                                      std::sin(l.start.theta + f.slot_bearing));
        EXPECT_NEAR((f.start.position() - slot).norm(), 0.0, 1e-9);
        // no wall between a follower and its leader: both start in the same room or corridor
        EXPECT_GE(segment_clearance(s, l.start.position(), f.start.position()), 0.0)
            << seed << " " << f.name;
      }
    }
    EXPECT_EQ(counts.size(), 3u) << "2, 3 and 4 followers all occur";
  }
}

TEST(LayoutTest, ARunUsesTheSeedsOwnLayout) {
  const Scenario base = sim::load_scenario("corridor_traffic", {{"termination.t_max", "2"}});
  for (std::uint64_t seed : {3u, 4u}) {
    const sim::SeedResult r = sim::run_seed(base, seed);
    EXPECT_EQ(r.robots.size(), sim::scenario_for_seed(base, seed).robots.size());
  }
  const sim::Simulation sim(base, 5);
  const Scenario s = sim::scenario_for_seed(base, 5);
  EXPECT_EQ(sim.robot_count(), s.robots.size());
}

}  // namespace
}  // namespace vpf
