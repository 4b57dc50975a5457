// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Checks of a scenario that span several tables: discs and shapes inside the world and clear
/// of static geometry, tick count, start overlaps, goals under obstacles, the clutter route and
/// the number of sub-steps.

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "map/map_query.hpp"
#include "scenario/builder.hpp"
#include "scenario/clutter.hpp"
#include "scenario/params.hpp"
#include "world/shape_rules.hpp"

namespace vpf::sim::loader {

std::vector<NamedShape> Builder::statics() const {
  std::vector<NamedShape> out;
  for (const Station& s : sc.stations) {
    out.push_back({"station '" + s.name + "'", &s.shape});
  }
  for (const Obstacle& o : sc.obstacles) {
    out.push_back({"obstacle '" + o.name + "'", &o.shape});
  }
  return out;
}

void Builder::check_disc(const Item& it, Vec2d p, double radius, double margin,
                         const std::string& what, const std::vector<NamedShape>& shapes) const {
  const double need = radius + margin;
  const bool inside = p.x() - need >= sc.world_min.x() && p.x() + need <= sc.world_max.x() &&
                      p.y() - need >= sc.world_min.y() && p.y() + need <= sc.world_max.y();
  const std::string m = margin > 0 ? " (including the " + fmt(margin) + " m start jitter)" : "";
  it.require(inside, what + " (" + fmt(p.x()) + ", " + fmt(p.y()) + ") with radius " + fmt(radius) +
                         " is not inside the world [" + fmt(sc.world_min.x()) + ", " +
                         fmt(sc.world_max.x()) + "] x [" + fmt(sc.world_min.y()) + ", " +
                         fmt(sc.world_max.y()) + "]" + m);
  if (map_query) {
    const bool in = map_query->inside(p);
    const double d = in ? 0.0 : map_query->distance(p);
    it.require(!in && (need > 0 ? d >= need : d > 0),
               what + " (" + fmt(p.x()) + ", " + fmt(p.y()) + ") " +
                   (in ? "is inside an obstacle of the map" : "overlaps the map's walls") +
                   " (clearance " + fmt(d - radius) + " m)" + m);
  }
  for (const NamedShape& s : shapes) {
    const double d = shape_distance(*s.shape, p);
    it.require(need > 0 ? d >= need : d > 0, what + " (" + fmt(p.x()) + ", " + fmt(p.y()) + ") " +
                                                 (d <= 0 ? "is inside " : "overlaps ") + s.what +
                                                 " (clearance " + fmt(d - radius) + " m)" + m);
  }
}

Vec2d Builder::free_point(const Item& it, const std::string& name, std::uint64_t which,
                          double radius, double clearance,
                          const std::vector<std::pair<Vec2d, double>>& taken) const {
  Rng rng(which, robot_key(name.c_str()), Purpose::kPlacement);
  const double need = radius + clearance;
  const std::vector<NamedShape> shapes = statics();
  const Vec2d lo = sc.world_min + Vec2d(need, need);
  const Vec2d hi = sc.world_max - Vec2d(need, need);
  if (lo.x() < hi.x() && lo.y() < hi.y()) {
    for (int attempt = 0; attempt < 100000; ++attempt) {
      const Vec2d p(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()));
      if (map_query && map_query->clearance(p, need) < 0) {
        continue;
      }
      const bool clear_of_shapes = std::all_of(shapes.begin(), shapes.end(), [&](const auto& s) {
        return shape_distance(*s.shape, p) >= need;
      });
      const bool clear_of_robots = std::all_of(taken.begin(), taken.end(), [&](const auto& t) {
        return (t.first - p).norm() >= need + t.second;
      });
      if (clear_of_shapes && clear_of_robots) {
        return p;
      }
    }
  }
  it.fail("found no free point for a disc of radius " + fmt(radius) + " m with clearance " +
          fmt(clearance) + " m in 100,000 draws");
}

void Builder::check_in_world(const Item& it, const Shape& s) const {
  const auto [lo, hi] = scenario_geom::shape_bounds(s);
  const double tol = 1e-9;
  it.require(lo.x() >= sc.world_min.x() - tol && lo.y() >= sc.world_min.y() - tol &&
                 hi.x() <= sc.world_max.x() + tol && hi.y() <= sc.world_max.y() + tol,
             "shape reaches outside the world [" + fmt(sc.world_min.x()) + ", " +
                 fmt(sc.world_max.x()) + "] x [" + fmt(sc.world_min.y()) + ", " +
                 fmt(sc.world_max.y()) + "]");
}

void Builder::check_tick_count() const {
  const double ticks = ticks_per_seed(sc.termination.t_max, sc.control_period);
  if (ticks <= static_cast<double>(kMaxTicksPerSeed)) {
    return;
  }
  const std::string msg = "t_max / control_period = " + fmt(sc.termination.t_max) + " s / " +
                          fmt(sc.control_period) + " s is " + fmt(ticks) +
                          " control ticks per seed, more than the maximum " +
                          std::to_string(kMaxTicksPerSeed);
  if (run_period_item) {
    run_period_item->fail(msg);
  }
  if (t_max_item) {
    t_max_item->fail(msg);
  }
  throw ScenarioError(ctx.file + ":1:1: " + msg);
}

void Builder::check_robot_overlaps(const std::vector<RawRobot>& raw, double margin) const {
  // grid hashing so 1,000 robots stay cheap
  double rmax = 0;
  for (const RawRobot& r : raw) {
    rmax = std::max(rmax, r.spec.params.radius);
  }
  const double cell = std::max(2 * rmax + margin, 1e-3);
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  const auto key = [&](const Vec2d& p) {
    return std::make_pair(static_cast<long>(std::floor(p.x() / cell)),
                          static_cast<long>(std::floor(p.y() / cell)));
  };
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const Vec2d p = raw[i].spec.start.position();
    const auto [cx, cy] = key(p);
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        const auto g = grid.find({cx + dx, cy + dy});
        if (g == grid.end()) {
          continue;
        }
        for (std::size_t j : g->second) {
          const double d = (raw[j].spec.start.position() - p).norm();
          const double need = raw[i].spec.params.radius + raw[j].spec.params.radius + margin;
          if (d < need) {
            const RawRobot& r = raw[i];
            const Item at = start_blame(r);
            at.fail("robot '" + r.spec.name + "' starts " + "inside robot '" + raw[j].spec.name +
                    "' (centres " + fmt(d) + " m apart, radii sum " + fmt(need) + " m)");
          }
        }
      }
    }
    grid[{cx, cy}].push_back(i);
  }
}

void Builder::check_goals_clear(const Item& it, const Shape& shape, const std::string& what) const {
  for (const RobotSpec& r : sc.robots) {
    if (r.has_goal) {
      it.require(shape_distance(shape, r.goal) >= r.params.radius,
                 what + " covers the goal of robot '" + r.name + "'");
    }
  }
}

void Builder::check_clutter_route() const {
  if (!sc.clutter.enabled || !clutter_item) {
    return;
  }
  std::vector<Pose2d> starts;
  for (const RobotSpec& r : sc.robots) {
    starts.push_back(r.start);
  }
  if (!clutter_route_possible(sc, starts)) {
    (route_inflation_item ? *route_inflation_item : *clutter_item)
        .fail("no route for a disc of radius route_inflation = " + fmt(sc.clutter.route_inflation) +
              " m joins every start to its goal even without clutter, so every clutter draw "
              "would fail its route check (smaller route_inflation, or wider gaps)");
  }
}

void Builder::check_continuous_mission() const {
  if (sc.termination.mode != Termination::Mode::kContinuous || !mode_item) {
    return;
  }
  for (const RobotSpec& r : sc.robots) {
    mode_item->require(r.role != RobotSpec::Role::kFollower,
                       "a continuous mission loops single robots and leaders only, and robot '" +
                           r.name + "' is a follower (formations on a loop are not built)");
    mode_item->require(r.controller != "agv" && r.controller != "amr",
                       "a continuous mission has no return route for controller '" + r.controller +
                           "' (robot '" + r.name + "'); use a reactive one");
    // a goal its jittered start can lie within eps_goal of would deliver every other tick
    const double need = r.params.eps_goal + std::sqrt(2.0) * sc.randomization.start_xy;
    mode_item->require(!r.has_goal || (r.goal - r.start.position()).norm() > need,
                       "robot '" + r.name + "' has its goal within " + fmt(need) +
                           " m of its start (eps_goal and the start jitter): a loop between "
                           "them would deliver without moving");
  }
}

void Builder::choose_substeps() {
  int need = 1;
  std::string who;
  for (const RobotSpec& r : sc.robots) {
    const double n = std::ceil(r.params.v_max * sc.control_period / (r.params.radius / 4) - 1e-12);
    if (n > kMaxSubsteps) {  // read_robot() reports this at the robot's keys already
      throw ScenarioError(ctx.file + ":1:1: robots: robot '" + r.name + "' needs " + fmt(n) +
                          " sub-steps (v_max * control_period much larger than radius / 4)");
    }
    if (static_cast<int>(n) > need) {
      need = static_cast<int>(n);
      who = r.name;
    }
  }
  if (run_substeps_item) {
    run_substeps_item->require(
        sc.substeps >= need,
        std::to_string(sc.substeps) + " sub-steps let robot '" + who +
            "' move more than radius / 4 per sub-step; need >= " + std::to_string(need));
  } else {
    sc.substeps = std::max(kDefaultSubsteps, need);
  }
}

}  // namespace vpf::sim::loader
