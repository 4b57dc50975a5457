// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Procedural clutter of a seed (method.md §8b) and the route check that every draw must pass:
/// the scenario's geometry, route targets, the grid flood fill and the generator.
#include "scenario/clutter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/rng.hpp"
#include "world/occupancy.hpp"

namespace vpf::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Share of pillars among clutter obstacles (the §8b prototype generator: 30 % pillars).
constexpr double kPillarFraction = 0.3;

double shape_area(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return 4.0 * s.half_extents.x() * s.half_extents.y();
    case Shape::Kind::kCircle:
      return 3.141592653589793 * s.radius * s.radius;
    case Shape::Kind::kPolygon: {
      double a = 0;
      for (std::size_t i = 0; i < s.points.size(); ++i) {
        const Vec2d& p = s.points[i];
        const Vec2d& q = s.points[(i + 1) % s.points.size()];
        a += p.x() * q.y() - p.y() * q.x();
      }
      return 0.5 * std::abs(a);
    }
    case Shape::Kind::kSegment:
      return 0;
  }
  return 0;
}

/// The start-target pairs the clutter route check joins.
std::vector<std::pair<Vec2d, Vec2d>> route_pairs(const Scenario& scenario,
                                                 const std::vector<Pose2d>& starts) {
  const std::vector<Vec2d> targets = route_targets(scenario);
  std::vector<std::pair<Vec2d, Vec2d>> pairs;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const Vec2d s = i < starts.size() ? starts[i].position() : scenario.robots[i].start.position();
    if (std::isfinite(targets[i].x())) {
      pairs.emplace_back(s, targets[i]);
    }
  }
  return pairs;
}

}  // namespace

std::vector<StaticGeom> scenario_geoms(const Scenario& s) {
  std::vector<StaticGeom> g;
  if (s.boundary_walls) {
    const Vec2d lo = s.world_min;
    const Vec2d hi = s.world_max;
    const Vec2d c[4] = {lo, Vec2d(hi.x(), lo.y()), hi, Vec2d(lo.x(), hi.y())};
    for (int k = 0; k < 4; ++k) {
      Shape seg;
      seg.kind = Shape::Kind::kSegment;
      seg.points = {c[k], c[(k + 1) % 4]};
      g.push_back(make_geom(seg));
    }
  }
  for (const auto& o : s.obstacles) {
    g.push_back(make_geom(o.shape));
  }
  for (const auto& st : s.stations) {
    g.push_back(make_geom(st.shape));
  }
  return g;
}

double route_grid_cells(const Vec2d& lo, const Vec2d& hi, double cell) {
  const Vec2d span = hi - lo;
  const double h = grid_cell(span, cell);
  return std::max(1.0, std::ceil(span.x() / h)) * std::max(1.0, std::ceil(span.y() / h));
}

bool clutter_route_possible(const Scenario& scenario, const std::vector<Pose2d>& starts) {
  return route_exists(scenario_geoms(scenario), scenario.world_min, scenario.world_max,
                      route_pairs(scenario, starts), scenario.clutter.route_inflation);
}

std::vector<Vec2d> route_targets(const Scenario& scenario) {
  const std::size_t n = scenario.robots.size();
  std::vector<Vec2d> t(n, Vec2d(kNaN, kNaN));
  for (std::size_t i = 0; i < n; ++i) {
    // walk up the leader chain (the loader guarantees no cycle; bound it anyway)
    std::size_t k = i;
    for (std::size_t hop = 0; hop <= n; ++hop) {
      const auto& s = scenario.robots[k];
      if (s.role != RobotSpec::Role::kFollower) {
        if (s.has_goal) {
          t[i] = s.goal;
        }
        break;
      }
      std::size_t next = n;
      for (std::size_t j = 0; j < n; ++j) {
        if (scenario.robots[j].name == s.leader) {
          next = j;
          break;
        }
      }
      if (next == n) {
        break;
      }
      k = next;
    }
  }
  return t;
}

bool route_exists(const std::vector<StaticGeom>& geoms, const Vec2d& lo, const Vec2d& hi,
                  const std::vector<std::pair<Vec2d, Vec2d>>& pairs, double inflation, double cell,
                  double snap) {
  if (pairs.empty()) {
    return true;
  }
  const OccupancyGrid grid(geoms, lo, hi, inflation, cell);
  const int nx = grid.nx(), ny = grid.ny();
  const double h = grid.cell();
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  std::vector<int> label(n, -1);  // -2 blocked, -1 unvisited, >= 0 component
  auto centre = [&](int x, int y) {
    return grid.centre(x, y);
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (grid.blocked(k)) {
      label[k] = -2;
    }
  }
  // connected components (4-neighbour flood fill)
  int comp = 0;
  std::vector<int> stack;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] != -1) {
      continue;
    }
    label[s] = comp;
    stack.assign(1, static_cast<int>(s));
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c % nx;
      const int cy = c / nx;
      const int nb[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) {
          continue;
        }
        const auto k = static_cast<std::size_t>(q[1] * nx + q[0]);
        if (label[k] == -1) {
          label[k] = comp;
          stack.push_back(static_cast<int>(k));
        }
      }
    }
    ++comp;
  }
  // components reachable from a point: free cells within `snap`
  auto comps_near = [&](const Vec2d& p) {
    std::vector<int> cs;
    const int x0 = static_cast<int>(std::floor((p.x() - snap - lo.x()) / h));
    const int x1 = static_cast<int>(std::floor((p.x() + snap - lo.x()) / h));
    const int y0 = static_cast<int>(std::floor((p.y() - snap - lo.y()) / h));
    const int y1 = static_cast<int>(std::floor((p.y() + snap - lo.y()) / h));
    for (int y = std::max(0, y0); y <= std::min(ny - 1, y1); ++y) {
      for (int x = std::max(0, x0); x <= std::min(nx - 1, x1); ++x) {
        const int l = label[static_cast<std::size_t>(y * nx + x)];
        if (l >= 0 && (centre(x, y) - p).norm() <= snap &&
            std::find(cs.begin(), cs.end(), l) == cs.end()) {
          cs.push_back(l);
        }
      }
    }
    return cs;
  };
  for (const auto& [a, b] : pairs) {
    const auto ca = comps_near(a);
    const auto cb = comps_near(b);
    bool joined = false;
    for (int l : ca) {
      if (std::find(cb.begin(), cb.end(), l) != cb.end()) {
        joined = true;
        break;
      }
    }
    if (!joined) {
      return false;
    }
  }
  return true;
}

std::vector<Obstacle> generate_clutter(const Scenario& scenario, const std::vector<Pose2d>& starts,
                                       std::uint64_t seed) {
  return generate_clutter(scenario, starts, seed, kClutterWorkBudget);
}

std::vector<Obstacle> generate_clutter(const Scenario& scenario, const std::vector<Pose2d>& starts,
                                       std::uint64_t seed, double work_budget) {
  const ClutterSpec& cs = scenario.clutter;
  if (!cs.enabled) {
    return {};
  }
  const std::vector<StaticGeom> base = scenario_geoms(scenario);
  const std::vector<Vec2d> targets = route_targets(scenario);
  // keep-clear points (starts and goals) with the body radius of their robot
  std::vector<std::pair<Vec2d, double>> keep;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const double r = scenario.robots[i].params.radius;
    const Vec2d s = i < starts.size() ? starts[i].position() : scenario.robots[i].start.position();
    keep.emplace_back(s, r);
    if (std::isfinite(targets[i].x())) {
      keep.emplace_back(targets[i], r);
    }
  }
  const std::vector<std::pair<Vec2d, Vec2d>> pairs = route_pairs(scenario, starts);
  const Vec2d amin = cs.area_min;
  const Vec2d amax = cs.area_max;
  const double area = std::max(0.0, (amax.x() - amin.x()) * (amax.y() - amin.y()));
  const double target_area = cs.density * area;
  const Vec2d wlo = scenario.world_min;
  const Vec2d whi = scenario.world_max;
  // clutter only removes free cells: without a route on the bare geometry no draw can pass
  // (the loader checks this at the nominal starts; here it is this seed's starts)
  if (!route_exists(base, wlo, whi, pairs, cs.route_inflation)) {
    throw std::runtime_error(
        "clutter: no route for the inflated robot joins every start to its goal even without "
        "clutter (route_inflation too large for the gaps?); no draw can succeed");
  }
  // a deterministic work budget (kClutterWorkBudget), so an unlucky or impossible layout
  // fails within seconds, the same on every machine
  const double route_work = route_grid_cells(wlo, whi);
  const auto try_work = static_cast<double>(keep.size() + base.size() + 1);
  double work = 0;
  int attempts = 0;
  Rng rng(seed, kWorldStream, Purpose::kClutter);
  for (int attempt = 0; attempt < std::max(cs.max_attempts, 1) && work <= work_budget; ++attempt) {
    ++attempts;
    std::vector<Obstacle> out;
    std::vector<StaticGeom> all = base;
    double covered = 0;
    for (int tries = 0; covered < target_area && tries < 20000; ++tries) {
      work += try_work;
      Shape s;
      const bool box = rng.u01() >= kPillarFraction;
      double ext = 0;
      if (box) {
        s.kind = Shape::Kind::kBox;
        s.half_extents = Vec2d(rng.uniform(cs.box_half_min, cs.box_half_max),
                               rng.uniform(cs.box_half_min, cs.box_half_max));
        ext = std::max(s.half_extents.x(), s.half_extents.y());
        s.center = Vec2d(rng.uniform(amin.x() + s.half_extents.x(), amax.x() - s.half_extents.x()),
                         rng.uniform(amin.y() + s.half_extents.y(), amax.y() - s.half_extents.y()));
      } else {
        s.kind = Shape::Kind::kCircle;
        s.radius = rng.uniform(cs.pillar_radius_min, cs.pillar_radius_max);
        ext = s.radius;
        s.center = Vec2d(rng.uniform(amin.x() + s.radius, amax.x() - s.radius),
                         rng.uniform(amin.y() + s.radius, amax.y() - s.radius));
      }
      (void)ext;
      const StaticGeom g = make_geom(s);
      bool ok = g.aabb_min.x() > amin.x() - 1e-9 && g.aabb_max.x() < amax.x() + 1e-9 &&
                g.aabb_min.y() > amin.y() - 1e-9 && g.aabb_max.y() < amax.y() + 1e-9;
      for (const auto& [p, r] : keep) {
        if (!ok) {
          break;
        }
        ok = disc_clearance(g, p, r) >= cs.keep_clear;
      }
      // never overlap the scenario's own geometry (clutter may touch clutter)
      for (std::size_t k = 0; ok && k < base.size(); ++k) {
        const auto& b = base[k];
        ok = g.aabb_max.x() < b.aabb_min.x() || g.aabb_min.x() > b.aabb_max.x() ||
             g.aabb_max.y() < b.aabb_min.y() || g.aabb_min.y() > b.aabb_max.y();
      }
      if (!ok) {
        continue;
      }
      covered += shape_area(s);
      all.push_back(g);
      out.push_back({"clutter_" + std::to_string(out.size()), s});
    }
    work += route_work;
    if (route_exists(all, wlo, whi, pairs, cs.route_inflation)) {
      return out;
    }
  }
  throw std::runtime_error("clutter: no route joins every start to its goal after " +
                           std::to_string(attempts) + " attempts" +
                           (attempts < cs.max_attempts
                                ? " (the work budget of " +
                                      std::to_string(static_cast<long long>(work_budget)) +
                                      " geometry queries is spent; max_attempts is " +
                                      std::to_string(cs.max_attempts) + ")"
                                : std::string()));
}

}  // namespace vpf::sim
