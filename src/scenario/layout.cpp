// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Procedural layout families (issue #20): rooms, maze, corridor_traffic and dead_ends. A seed
/// draws walls (axis-aligned boxes), starts and goals inside the scenario's world; the draw is
/// repeated until a disc of `route_inflation` joins every start to its goal (route_exists) and
/// every robot stands clear of every wall. data/scenarios/README.md documents the parameters.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "scenario/clutter.hpp"
#include "world/clearance.hpp"

namespace vpf::sim {

namespace {

constexpr double kPi = 3.141592653589793;
/// A robot stands at least this far from every wall and every other robot when placed [m].
constexpr double kPlacementClearance = 0.15;
/// Wall pieces shorter than this are left out (a door next to a corner) [m].
constexpr double kShortestWall = 0.05;

/// One draw of a family: its walls and where each kept robot starts and goes; a hall also
/// draws its stations and the size of its world.
struct Draw {
  std::vector<Shape> walls;
  std::vector<RobotSpec> robots;
  std::vector<Station> stations;
  std::optional<Vec2d> world_max;
  std::vector<Pedestrian> pedestrians;
};

int draw_int(Rng& rng, const std::array<int, 2>& r) {
  const int lo = std::min(r[0], r[1]);
  const int hi = std::max(r[0], r[1]);
  return lo + static_cast<int>(rng.bounded(static_cast<std::uint64_t>(hi - lo + 1)));
}

double draw_real(Rng& rng, const std::array<double, 2>& r) {
  return rng.uniform(std::min(r[0], r[1]), std::max(r[0], r[1]));
}

/// An axis-aligned wall box from (x0, y0) to (x1, y1) with thickness t across its length.
void add_wall(std::vector<Shape>& walls, Vec2d a, Vec2d b, double t) {
  const bool vertical = std::abs(a.x() - b.x()) < 1e-12;
  const double len = vertical ? std::abs(b.y() - a.y()) : std::abs(b.x() - a.x());
  if (len < kShortestWall) {
    return;
  }
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.center = 0.5 * (a + b);
  s.half_extents = vertical ? Vec2d(0.5 * t, 0.5 * len) : Vec2d(0.5 * len, 0.5 * t);
  walls.push_back(s);
}

/// A solid axis-aligned block [lo, hi].
void add_block(std::vector<Shape>& walls, Vec2d lo, Vec2d hi) {
  if (hi.x() - lo.x() < kShortestWall || hi.y() - lo.y() < kShortestWall) {
    return;
  }
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.center = 0.5 * (lo + hi);
  s.half_extents = 0.5 * (hi - lo);
  walls.push_back(s);
}

/// The wall from a to b (axis-aligned) with door gaps [c - w/2, c + w/2] at offsets c from a.
void add_wall_with_doors(std::vector<Shape>& walls, Vec2d a, Vec2d b, double t,
                         std::vector<std::pair<double, double>> doors) {
  const Vec2d dir = (b - a).normalized();
  const double len = (b - a).norm();
  std::sort(doors.begin(), doors.end());
  double from = 0;
  for (const auto& [c, w] : doors) {
    add_wall(walls, a + from * dir, a + std::max(from, c - 0.5 * w) * dir, t);
    from = std::max(from, c + 0.5 * w);
  }
  add_wall(walls, a + from * dir, a + len * dir, t);
}

/// True when segments p1-p2 and q1-q2 cross.
bool segments_cross(Vec2d p1, Vec2d p2, Vec2d q1, Vec2d q2) {
  const auto cross = [](Vec2d u, Vec2d v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double d1 = cross(p2 - p1, q1 - p1);
  const double d2 = cross(p2 - p1, q2 - p1);
  const double d3 = cross(q2 - q1, p1 - q1);
  const double d4 = cross(q2 - q1, p2 - q1);
  return d1 * d2 < 0 && d3 * d4 < 0;
}

/// A uniform point of [lo, hi] at least `margin` inside (the centre when it is too small).
Vec2d point_in(Rng& rng, Vec2d lo, Vec2d hi, double margin) {
  const auto axis = [&](double a, double b) {
    return b - a > 2 * margin ? rng.uniform(a + margin, b - margin) : 0.5 * (a + b);
  };
  const double x = axis(lo.x(), hi.x());
  return Vec2d(x, axis(lo.y(), hi.y()));
}

/// Breadth-first distances over an adjacency list from `from` (-1: unreachable).
std::vector<int> bfs(const std::vector<std::vector<int>>& adj, int from) {
  std::vector<int> d(adj.size(), -1);
  std::vector<int> queue{from};
  d[static_cast<std::size_t>(from)] = 0;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const int c = queue[k];
    for (int nb : adj[static_cast<std::size_t>(c)]) {
      if (d[static_cast<std::size_t>(nb)] < 0) {
        d[static_cast<std::size_t>(nb)] = d[static_cast<std::size_t>(c)] + 1;
        queue.push_back(nb);
      }
    }
  }
  return d;
}

/// The file's first robot that is not a follower: the template a family copies (nullptr when
/// there is none; the loader requires one).
const RobotSpec* template_robot(const Scenario& sc) {
  const auto t = std::find_if(sc.robots.begin(), sc.robots.end(), [](const RobotSpec& r) {
    return r.role != RobotSpec::Role::kFollower;
  });
  return t == sc.robots.end() ? nullptr : &*t;
}

/// Fisher-Yates shuffle from `rng`.
template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t k = v.size(); k > 1; --k) {
    std::swap(v[k - 1], v[rng.bounded(k)]);
  }
}

/// Picks uniformly among the indices where `ok` holds; -1 when none does.
template <class Pred>
int pick(Rng& rng, int n, Pred ok) {
  std::vector<int> c;
  for (int i = 0; i < n; ++i) {
    if (ok(i)) {
      c.push_back(i);
    }
  }
  return c.empty() ? -1 : c[rng.bounded(c.size())];
}

/// The template's goal-seeking robot and the first k of its followers (chained or not), the
/// leader at (start, goal) and each follower in its slot behind its leader's start pose.
std::vector<RobotSpec> place_group(const Scenario& sc, int followers, const Pose2d& start,
                                   const Vec2d& goal) {
  std::vector<RobotSpec> out;
  for (const RobotSpec& r : sc.robots) {
    if (r.role != RobotSpec::Role::kFollower) {
      if (!out.empty()) {
        continue;  // one goal-seeking robot: the first
      }
      RobotSpec lead = r;
      lead.start = start;
      lead.goal = goal;
      lead.has_goal = true;
      lead.station.clear();
      out.push_back(lead);
      continue;
    }
    if (static_cast<int>(out.size()) > followers) {
      continue;
    }
    const auto l = std::find_if(out.begin(), out.end(), [&](const RobotSpec& o) {
      return o.name == r.leader;
    });
    if (l == out.end()) {
      continue;  // its leader was not kept
    }
    RobotSpec f = r;
    const Pose2d& lp = l->start;
    const double a = lp.theta + r.slot_bearing;
    f.start =
        Pose2d{lp.x + r.slot_range * std::cos(a), lp.y + r.slot_range * std::sin(a), lp.theta};
    out.push_back(f);
  }
  return out;
}

/// True when the segment a-b touches no shape (sampled at 2 cm: thinner than any wall drawn).
bool segment_clear(const std::vector<StaticGeom>& geoms, const Vec2d& a, const Vec2d& b) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.02)));
  for (int k = 0; k <= n; ++k) {
    const Vec2d p = a + (b - a) * (static_cast<double>(k) / n);
    for (const auto& g : geoms) {
      if (signed_distance(g, p) <= 0) {
        return false;
      }
    }
  }
  return true;
}

/// True when every robot stands kPlacementClearance clear of the walls, the world's walls and
/// the other robots, inside the world.
bool robots_fit(const Scenario& sc, const std::vector<StaticGeom>& geoms,
                const std::vector<RobotSpec>& robots) {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const Vec2d p = robots[i].start.position();
    const double r = robots[i].params.radius + kPlacementClearance;
    if (p.x() - r < sc.world_min.x() || p.x() + r > sc.world_max.x() ||
        p.y() - r < sc.world_min.y() || p.y() + r > sc.world_max.y()) {
      return false;
    }
    for (const auto& g : geoms) {
      if (disc_clearance(g, p, r) < 0) {
        return false;
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double need = r + robots[j].params.radius + kPlacementClearance;
      if ((robots[j].start.position() - p).norm() < need) {
        return false;
      }
    }
    // a follower sees its leader: no wall between them (it would start in another room)
    const auto leader = std::find_if(robots.begin(), robots.end(), [&](const RobotSpec& o) {
      return robots[i].role == RobotSpec::Role::kFollower && o.name == robots[i].leader;
    });
    if (leader != robots.end() && !segment_clear(geoms, leader->start.position(), p)) {
      return false;
    }
    if (robots[i].has_goal) {
      for (const auto& g : geoms) {
        if (disc_clearance(g, robots[i].goal, robots[i].params.radius + 0.05) < 0) {
          return false;
        }
      }
    }
  }
  return true;
}

double heading_to(Vec2d from, Vec2d to) {
  return std::atan2(to.y() - from.y(), to.x() - from.x());
}

// ---- rooms ----

std::optional<Draw> draw_rooms(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  int nx = draw_int(rng, L.rooms_x);
  const int ny = draw_int(rng, L.rooms_y);
  if (nx * ny < 2) {
    nx = 2;
  }
  const Vec2d lo = sc.world_min;
  const Vec2d hi = sc.world_max;
  // room boundaries, each inner one moved by up to 15 % of a room
  std::vector<double> xs(static_cast<std::size_t>(nx) + 1);
  std::vector<double> ys(static_cast<std::size_t>(ny) + 1);
  for (int i = 0; i <= nx; ++i) {
    const double step = (hi.x() - lo.x()) / nx;
    xs[static_cast<std::size_t>(i)] =
        lo.x() + i * step + (i > 0 && i < nx ? rng.uniform(-0.15, 0.15) * step : 0.0);
  }
  for (int j = 0; j <= ny; ++j) {
    const double step = (hi.y() - lo.y()) / ny;
    ys[static_cast<std::size_t>(j)] =
        lo.y() + j * step + (j > 0 && j < ny ? rng.uniform(-0.15, 0.15) * step : 0.0);
  }
  const int n = nx * ny;
  const auto id = [nx](int i, int j) {
    return j * nx + i;
  };
  // the walls between neighbouring rooms: (room a, room b)
  std::vector<std::pair<int, int>> pairs;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) {
        pairs.emplace_back(id(i, j), id(i + 1, j));
      }
      if (j + 1 < ny) {
        pairs.emplace_back(id(i, j), id(i, j + 1));
      }
    }
  }
  // a random spanning tree (Kruskal over shuffled walls), plus extra doors
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      a = parent[static_cast<std::size_t>(a)];
    }
    return a;
  };
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  shuffle(order, rng);
  std::vector<bool> door(pairs.size(), false);
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  for (std::size_t k : order) {
    const auto [a, b] = pairs[k];
    const bool joins = root(a) != root(b);
    if (joins) {
      parent[static_cast<std::size_t>(root(a))] = root(b);
    }
    if (joins || rng.u01() < L.extra_door) {
      door[k] = true;
      adj[static_cast<std::size_t>(a)].push_back(b);
      adj[static_cast<std::size_t>(b)].push_back(a);
    }
  }
  // start in a random room, goal in a room farthest from it through the doors
  const int start_room = static_cast<int>(rng.bounded(static_cast<std::uint64_t>(n)));
  const std::vector<int> d = bfs(adj, start_room);
  const int far = *std::max_element(d.begin(), d.end());
  const int goal_room = pick(rng, n, [&](int k) {
    return d[static_cast<std::size_t>(k)] == far;
  });
  const auto room_lo = [&](int k) {
    return Vec2d(xs[static_cast<std::size_t>(k % nx)], ys[static_cast<std::size_t>(k / nx)]);
  };
  const auto room_hi = [&](int k) {
    return Vec2d(xs[static_cast<std::size_t>(k % nx) + 1],
                 ys[static_cast<std::size_t>(k / nx) + 1]);
  };
  const double margin = 0.8 + 0.5 * L.wall_thickness;
  const Vec2d s = point_in(rng, room_lo(start_room), room_hi(start_room), margin);
  const Vec2d g = point_in(rng, room_lo(goal_room), room_hi(goal_room), margin);
  Draw out;
  const double t = L.wall_thickness;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    const bool along_y = b == a + 1;  // neighbours in x share a wall along y
    const Vec2d p0 =
        along_y ? Vec2d(room_hi(a).x(), room_lo(a).y()) : Vec2d(room_lo(a).x(), room_hi(a).y());
    const Vec2d p1 = room_hi(a);
    std::vector<std::pair<double, double>> doors;
    if (door[k]) {
      const double len = (p1 - p0).norm();
      const double w = std::min(draw_real(rng, L.door_width), len - 2 * t);
      // anywhere along the wall but not where the straight start-goal line crosses it
      double c = 0.5 * len;
      const Vec2d dir = (p1 - p0) / len;
      for (int tries = 0; tries < 20; ++tries) {
        c = rng.uniform(t + 0.5 * w, len - t - 0.5 * w);
        if (!segments_cross(s, g, p0 + (c - 0.5 * w - 0.3) * dir, p0 + (c + 0.5 * w + 0.3) * dir)) {
          break;
        }
      }
      doors.emplace_back(c, w);
    }
    add_wall_with_doors(out.walls, p0, p1, t, doors);
  }
  out.robots =
      place_group(sc, draw_int(rng, L.followers), Pose2d{s.x(), s.y(), heading_to(s, g)}, g);
  return out;
}

// ---- maze ----

std::optional<Draw> draw_maze(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  const Vec2d lo = sc.world_min;
  const Vec2d hi = sc.world_max;
  const double w = draw_real(rng, L.corridor_width) + L.wall_thickness;
  const int nx = std::max(2, static_cast<int>(std::floor((hi.x() - lo.x()) / w)));
  const int ny = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / w)));
  const double cx = (hi.x() - lo.x()) / nx;
  const double cy = (hi.y() - lo.y()) / ny;
  const int n = nx * ny;
  // open[k][0]: the wall to the east of cell k is open; open[k][1]: the wall to the north
  std::vector<std::array<bool, 2>> open(static_cast<std::size_t>(n), {false, false});
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  const auto link = [&](int a, int b) {
    const int lo_cell = std::min(a, b);
    open[static_cast<std::size_t>(lo_cell)][std::abs(a - b) == 1 ? 0 : 1] = true;
    adj[static_cast<std::size_t>(a)].push_back(b);
    adj[static_cast<std::size_t>(b)].push_back(a);
  };
  const auto neighbours = [&](int k) {
    std::vector<int> nb;
    const int i = k % nx;
    const int j = k / nx;
    if (i + 1 < nx) {
      nb.push_back(k + 1);
    }
    if (i > 0) {
      nb.push_back(k - 1);
    }
    if (j + 1 < ny) {
      nb.push_back(k + nx);
    }
    if (j > 0) {
      nb.push_back(k - nx);
    }
    return nb;
  };
  // a perfect maze: randomized depth-first search
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  std::vector<int> stack{static_cast<int>(rng.bounded(static_cast<std::uint64_t>(n)))};
  seen[static_cast<std::size_t>(stack.back())] = true;
  while (!stack.empty()) {
    std::vector<int> fresh;
    for (int nb : neighbours(stack.back())) {
      if (!seen[static_cast<std::size_t>(nb)]) {
        fresh.push_back(nb);
      }
    }
    if (fresh.empty()) {
      stack.pop_back();
      continue;
    }
    const int next = fresh[rng.bounded(fresh.size())];
    link(stack.back(), next);
    seen[static_cast<std::size_t>(next)] = true;
    stack.push_back(next);
  }
  // loops: open a share of the remaining inner walls
  for (int k = 0; k < n; ++k) {
    for (int nb : neighbours(k)) {
      if (nb > k && !open[static_cast<std::size_t>(k)][nb == k + 1 ? 0 : 1] &&
          rng.u01() < L.loops) {
        link(k, nb);
      }
    }
  }
  // the dead ends before the loops changed nothing that matters: degree after the loops
  const auto dead_end = [&](int k) {
    return adj[static_cast<std::size_t>(k)].size() == 1;
  };
  const int start_cell = static_cast<int>(rng.bounded(static_cast<std::uint64_t>(n)));
  const std::vector<int> d = bfs(adj, start_cell);
  const int far = *std::max_element(d.begin(), d.end());
  const int need = std::max(2, far / 2);
  const bool want_dead_end = rng.u01() < L.dead_end_goal;
  int goal_cell = pick(rng, n, [&](int k) {
    return k != start_cell && d[static_cast<std::size_t>(k)] >= need &&
           dead_end(k) == want_dead_end;
  });
  if (goal_cell < 0) {
    goal_cell = pick(rng, n, [&](int k) {
      return d[static_cast<std::size_t>(k)] >= need;
    });
  }
  const auto centre = [&](int k) {
    return Vec2d(lo.x() + (k % nx + 0.5) * cx, lo.y() + (k / nx + 0.5) * cy);
  };
  Draw out;
  const double t = L.wall_thickness;
  for (int k = 0; k < n; ++k) {
    const int i = k % nx;
    const int j = k / nx;
    const double x1 = lo.x() + (i + 1) * cx;
    const double y1 = lo.y() + (j + 1) * cy;
    // walls overlap at the corners by half a thickness, so corners are closed
    if (i + 1 < nx && !open[static_cast<std::size_t>(k)][0]) {
      add_wall(out.walls, Vec2d(x1, y1 - cy - 0.5 * t), Vec2d(x1, y1 + 0.5 * t), t);
    }
    if (j + 1 < ny && !open[static_cast<std::size_t>(k)][1]) {
      add_wall(out.walls, Vec2d(x1 - cx - 0.5 * t, y1), Vec2d(x1 + 0.5 * t, y1), t);
    }
  }
  // face an open neighbour, so a formation's followers stand in the corridor behind it
  const Vec2d s = centre(start_cell);
  const int first = adj[static_cast<std::size_t>(start_cell)].empty()
                        ? start_cell
                        : adj[static_cast<std::size_t>(start_cell)]
                             [rng.bounded(adj[static_cast<std::size_t>(start_cell)].size())];
  const double theta = first == start_cell ? 0.0 : heading_to(s, centre(first));
  out.robots =
      place_group(sc, draw_int(rng, L.followers), Pose2d{s.x(), s.y(), theta}, centre(goal_cell));
  return out;
}

// ---- corridor_traffic ----

std::optional<Draw> draw_corridor_traffic(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  const Vec2d lo = sc.world_min;
  const Vec2d hi = sc.world_max;
  const double w = draw_real(rng, L.corridor_width);
  const int bends = draw_int(rng, L.bends);
  const double x0 = lo.x() + L.bay_depth;
  const double x1 = hi.x() - L.bay_depth;
  const double ylo = lo.y() + 0.5 * w + 0.5;
  const double yhi = hi.y() - 0.5 * w - 0.5;
  if (x1 - x0 < 2 * w || yhi < ylo) {
    return std::nullopt;
  }
  // the centre line: horizontal legs at random heights joined by vertical legs, evenly in x
  std::vector<Vec2d> line;
  double y = rng.uniform(ylo, yhi);
  line.emplace_back(x0, y);
  const int legs = 2 * bends + 1;
  for (int k = 1; k < legs; k += 2) {
    const double xb = x0 + (x1 - x0) * (k + 1) / (legs + 1);
    line.emplace_back(xb, y);
    y = rng.uniform(ylo, yhi);
    line.emplace_back(xb, y);
  }
  line.emplace_back(x1, y);
  // the corridor as rectangles (each leg widened by w/2 on every side), the rest of the band solid
  std::vector<std::pair<Vec2d, Vec2d>> open;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2d a = line[k].cwiseMin(line[k + 1]) - Vec2d(0.5 * w, 0.5 * w);
    const Vec2d b = line[k].cwiseMax(line[k + 1]) + Vec2d(0.5 * w, 0.5 * w);
    open.emplace_back(a.cwiseMax(Vec2d(x0, lo.y())), b.cwiseMin(Vec2d(x1, hi.y())));
  }
  std::vector<double> cuts{x0, x1};
  for (const auto& [a, b] : open) {
    cuts.push_back(a.x());
    cuts.push_back(b.x());
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [](double p, double q) {
                           return std::abs(p - q) < 1e-9;
                         }),
             cuts.end());
  Draw out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double xa = cuts[k];
    const double xb = cuts[k + 1];
    const double mid = 0.5 * (xa + xb);
    std::vector<std::pair<double, double>> gaps;
    for (const auto& [a, b] : open) {
      if (a.x() <= mid && mid <= b.x()) {
        gaps.emplace_back(a.y(), b.y());
      }
    }
    std::sort(gaps.begin(), gaps.end());
    double from = lo.y();
    for (const auto& [ga, gb] : gaps) {
      if (ga > from) {
        add_block(out.walls, Vec2d(xa, from), Vec2d(xb, ga));
      }
      from = std::max(from, gb);
    }
    add_block(out.walls, Vec2d(xa, from), Vec2d(xb, hi.y()));
  }
  // robots: half start in the west bay and park in the east one, half the other way; a bay's
  // places are a grid, none in front of the corridor's mouth
  const RobotSpec* tmpl = template_robot(sc);
  if (tmpl == nullptr) {
    return std::nullopt;
  }
  const int n = draw_int(rng, L.robots);
  const double pitch = 2 * tmpl->params.radius + 0.35;
  const auto places = [&](double bx0, double bx1, double mouth_y) {
    std::vector<Vec2d> p;
    for (double px = bx0 + 0.5 * pitch; px + 0.5 * pitch <= bx1; px += pitch) {
      for (double py = lo.y() + 0.5 * pitch; py + 0.5 * pitch <= hi.y(); py += pitch) {
        const bool mouth = std::abs(px - (bx0 < x0 ? bx1 : bx0)) < pitch + 0.5 &&
                           std::abs(py - mouth_y) < 0.5 * w + pitch;
        if (!mouth) {
          p.emplace_back(px, py);
        }
      }
    }
    shuffle(p, rng);
    return p;
  };
  std::vector<Vec2d> west = places(lo.x(), x0, line.front().y());
  std::vector<Vec2d> east = places(x1, hi.x(), line.back().y());
  const int n_west = (n + 1) / 2;
  const int n_east = n - n_west;
  if (static_cast<int>(west.size()) < n || static_cast<int>(east.size()) < n) {
    return std::nullopt;
  }
  for (int k = 0; k < n; ++k) {
    RobotSpec r = *tmpl;
    r.name = "R" + std::to_string(k);
    r.station.clear();
    r.has_goal = true;
    const bool from_west = k < n_west;
    const Vec2d s =
        from_west ? west[static_cast<std::size_t>(k)] : east[static_cast<std::size_t>(k - n_west)];
    // parking places past the other robots' starts in the same bay
    r.goal = from_west ? east[static_cast<std::size_t>(n_east + k)]
                       : west[static_cast<std::size_t>(n_west + k - n_west)];
    r.start = Pose2d{s.x(), s.y(), from_west ? 0.0 : kPi};
    out.robots.push_back(r);
  }
  return out;
}

// ---- dead_ends ----

/// A U of width w (across y) and depth d (along x) centred at c, open toward -x (the start).
void add_u(std::vector<Shape>& walls, Vec2d c, double w, double d, double t) {
  add_wall(walls, Vec2d(c.x() + 0.5 * d, c.y() - 0.5 * w - 0.5 * t),
           Vec2d(c.x() + 0.5 * d, c.y() + 0.5 * w + 0.5 * t), t);
  add_wall(walls, Vec2d(c.x() - 0.5 * d, c.y() - 0.5 * w), Vec2d(c.x() + 0.5 * d, c.y() - 0.5 * w),
           t);
  add_wall(walls, Vec2d(c.x() - 0.5 * d, c.y() + 0.5 * w), Vec2d(c.x() + 0.5 * d, c.y() + 0.5 * w),
           t);
}

/// A square spiral of half size h and corridor `gap`, its mouth on the side facing -x.
void add_spiral(std::vector<Shape>& walls, Vec2d c, double h, double gap, double t) {
  // walk inward: east along the bottom, north, west along the top, south to one gap above the
  // start, then one gap smaller each turn
  std::vector<Vec2d> p{Vec2d(c.x() - h, c.y() - h)};
  double x0 = c.x() - h, x1 = c.x() + h, y0 = c.y() - h, y1 = c.y() + h;
  for (int turn = 0; turn < 8; ++turn) {
    Vec2d next = p.back();
    switch (turn % 4) {
      case 0:
        next = Vec2d(x1, y0);
        break;
      case 1:
        next = Vec2d(x1, y1);
        break;
      case 2:
        next = Vec2d(x0, y1);
        break;
      default:
        y0 += gap;
        next = Vec2d(x0, y0);
        x0 += gap;
        x1 -= gap;
        y1 -= gap;
        break;
    }
    if (x1 - x0 < gap || y1 - y0 < gap) {
      break;
    }
    p.push_back(next);
  }
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    // overlap the corners by half a thickness
    const Vec2d dir = (p[k + 1] - p[k]).normalized();
    add_wall(walls, p[k] - 0.5 * t * dir, p[k + 1] + 0.5 * t * dir, t);
  }
}

std::optional<Draw> draw_dead_ends(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  const Vec2d lo = sc.world_min;
  const Vec2d hi = sc.world_max;
  const double t = L.wall_thickness;
  const Vec2d s(lo.x() + 1.2,
                rng.uniform(lo.y() + 0.35 * (hi.y() - lo.y()), hi.y() - 0.35 * (hi.y() - lo.y())));
  const Vec2d g(hi.x() - 1.2,
                rng.uniform(lo.y() + 0.35 * (hi.y() - lo.y()), hi.y() - 0.35 * (hi.y() - lo.y())));
  const int k = draw_int(rng, L.pockets);
  Draw out;
  const double span = (g.x() - s.x()) - 3.0;
  for (int i = 0; i < k; ++i) {
    const double w = draw_real(rng, L.pocket_size);
    const double d = draw_real(rng, L.pocket_size);
    // on the straight line from start to goal, evenly spaced, a little off it
    const double x = s.x() + 1.5 + span * (i + 0.5) / k;
    const double y =
        s.y() + (g.y() - s.y()) * (x - s.x()) / (g.x() - s.x()) + rng.uniform(-0.3, 0.3) * w;
    const Vec2d c(x, y);
    switch (rng.bounded(3)) {
      case 0:
        add_u(out.walls, c, w, std::max(0.6, std::min(d, span / k - 0.8)), t);
        break;
      case 1: {
        // a U inside a U: the outer one at least 1.8 m wider, so both corridors pass a robot
        const double wo = w + 1.8;
        const double dd = std::max(1.5, std::min(d + 0.9, span / k - 0.8));
        add_u(out.walls, c, wo, dd, t);
        add_u(out.walls, Vec2d(c.x() - 0.45, c.y()), w, std::max(0.6, dd - 0.9), t);
        break;
      }
      default:
        add_spiral(out.walls, c, std::max(1.6, 0.5 * w + 0.6), 1.0, t);
        break;
    }
  }
  out.robots =
      place_group(sc, draw_int(rng, L.followers), Pose2d{s.x(), s.y(), heading_to(s, g)}, g);
  return out;
}

// ---- hall ----

/// Dock robots' spacing, as warehouse_1000's [m].
constexpr double kDockPitch = 1.5;
/// Between the world's wall and a dock, and between a dock and the station field [m].
constexpr double kWallMargin = 1.0, kDockGap = 3.0;

/// One dock: its robots' start poses, front row first (the row nearest the field leaves first).
struct Dock {
  char name;
  std::vector<Pose2d> poses;
};

/// `count` poses in rows of `across` places at kDockPitch, spanning [a0, a0 + across pitch) on
/// the axis along the wall, rows stepping from the front (`front`, nearest the field) back by
/// `back_step` (+-kDockPitch) on the other axis; `along_x`: the wall runs along x.
std::vector<Pose2d> dock_poses(int count, int across, double a0, double front, double back_step,
                               bool along_x, double heading) {
  std::vector<Pose2d> out;
  for (int k = 0; k < count; ++k) {
    const double a = a0 + kDockPitch * (0.5 + k % across);
    const double b = front + back_step * (k / across);
    out.push_back(along_x ? Pose2d{a, b, heading} : Pose2d{b, a, heading});
  }
  return out;
}

std::optional<Draw> draw_hall(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  const RobotSpec* tmpl = template_robot(sc);
  if (tmpl == nullptr) {
    return std::nullopt;
  }
  const int n = draw_int(rng, L.robots);
  const std::vector<const char*> flows = hall_flow_names(L.flows);
  const std::string flow = flows[rng.bounded(flows.size())];
  const double a = draw_real(rng, L.station_size);  // long side, along x
  const double b = 0.5 * a;
  const double aisle = draw_real(rng, L.aisle_width);
  const double px = a + aisle, py = b + aisle;
  const double standoff = tmpl->params.radius + 0.35;
  // stations for 1.25 delivery points a robot (8 a station) in the half a robot delivers to
  // (twice as many for one_way, where everyone delivers to the east half), more places for
  // the gaps
  const bool one_way = flow == "one_way";
  const int stations = one_way ? (n * 5 + 15) / 16 : (n * 5 + 31) / 32;
  const int places = static_cast<int>(std::ceil(stations / (1.0 - L.station_gaps))) + 1;  // >= 2
  // a field about 1.4 times as wide as deep
  const int rows = std::max(2, static_cast<int>(std::ceil(std::sqrt(places * px / (1.4 * py)))));
  const int cols = std::max(2, (places + rows - 1) / rows);
  const double field_w = cols * px, field_h = rows * py;
  // docks: four (west, east, south, north) or, for one_way, the west one holding everyone
  const int docks = one_way ? 1 : 4;
  std::array<int, 4> per_dock{};
  for (int k = 0; k < n; ++k) {
    ++per_dock[static_cast<std::size_t>(k % docks)];
  }
  const int across_we = std::max(1, static_cast<int>(std::floor(field_h / kDockPitch)));
  const int across_sn = std::max(1, static_cast<int>(std::floor(field_w / kDockPitch)));
  const auto depth = [&](int count, int across) {
    return count == 0 ? 0.0 : kDockPitch * ((count + across - 1) / across) + kDockGap;
  };
  const double west = depth(per_dock[0], across_we), east = depth(per_dock[1], across_we);
  const double south = depth(per_dock[2], across_sn), north = depth(per_dock[3], across_sn);
  const Vec2d lo = sc.world_min;
  const Vec2d f0 = lo + Vec2d(kWallMargin + west, kWallMargin + south);  // the field's corner
  const Vec2d f1 = f0 + Vec2d(field_w, field_h);
  Draw out;
  out.world_max = f1 + Vec2d(east + kWallMargin, north + kWallMargin);
  // stations: a jittered grid with gaps, 8 delivery points each (3 on a long face, 1 on a
  // short one), as in warehouse_1000; the jitter leaves two robots on facing points of an
  // aisle 0.2 m apart
  const double jitter =
      std::clamp(0.5 * (aisle - 2 * standoff - 2 * tmpl->params.radius - 0.2), 0.0, 0.1 * aisle);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (rng.uniform(0.0, 1.0) < L.station_gaps) {
        continue;
      }
      const Vec2d centre = f0 + Vec2d(px * (c + 0.5) + rng.uniform(-jitter, jitter),
                                      py * (r + 0.5) + rng.uniform(-jitter, jitter));
      Station s;
      s.name = "S" + std::to_string(r) + "_" + std::to_string(c);
      s.shape.kind = Shape::Kind::kBox;
      s.shape.center = centre;
      s.shape.half_extents = Vec2d(0.5 * a, 0.5 * b);
      for (const double dx : {-a / 3, 0.0, a / 3}) {
        s.delivery_points.push_back(centre + Vec2d(dx, -0.5 * b - standoff));
        s.delivery_points.push_back(centre + Vec2d(dx, 0.5 * b + standoff));
      }
      s.delivery_points.push_back(centre + Vec2d(-0.5 * a - standoff, 0));
      s.delivery_points.push_back(centre + Vec2d(0.5 * a + standoff, 0));
      out.stations.push_back(std::move(s));
    }
  }
  const Vec2d mid = 0.5 * (f0 + f1);
  std::vector<Dock> dock_list;
  dock_list.push_back(
      {'W', dock_poses(per_dock[0], across_we, f0.y(), f0.x() - kDockGap - 0.5 * kDockPitch,
                       -kDockPitch, false, 0.0)});
  dock_list.push_back(
      {'E', dock_poses(per_dock[1], across_we, f0.y(), f1.x() + kDockGap + 0.5 * kDockPitch,
                       kDockPitch, false, kPi)});
  dock_list.push_back(
      {'S', dock_poses(per_dock[2], across_sn, f0.x(), f0.y() - kDockGap - 0.5 * kDockPitch,
                       -kDockPitch, true, 0.5 * kPi)});
  dock_list.push_back(
      {'N', dock_poses(per_dock[3], across_sn, f0.x(), f1.y() + kDockGap + 0.5 * kDockPitch,
                       kDockPitch, true, -0.5 * kPi)});
  std::vector<std::vector<int>> free(out.stations.size());
  for (std::size_t s = 0; s < out.stations.size(); ++s) {
    free[s] = {0, 1, 2, 3, 4, 5, 6, 7};
  }
  for (const Dock& d : dock_list) {
    // the stations this dock delivers to: the far half (crossing), the east half (one_way),
    // or all (mixed); when those are full, any with a free point
    const auto wanted = [&](const Station& s) {
      const Vec2d c = s.shape.center;
      if (flow == "mixed") {
        return true;
      }
      switch (d.name) {
        case 'W':
          return c.x() > mid.x();
        case 'E':
          return c.x() < mid.x();
        case 'S':
          return c.y() > mid.y();
        default:
          return c.y() < mid.y();
      }
    };
    for (std::size_t k = 0; k < d.poses.size(); ++k) {
      const int ns = static_cast<int>(out.stations.size());
      int s = pick(rng, ns, [&](int i) {
        return !free[static_cast<std::size_t>(i)].empty() &&
               wanted(out.stations[static_cast<std::size_t>(i)]);
      });
      if (s < 0) {
        s = pick(rng, ns, [&](int i) {
          return !free[static_cast<std::size_t>(i)].empty();
        });
      }
      if (s < 0) {
        return std::nullopt;  // too many gaps for the robots: draw again
      }
      std::vector<int>& pts = free[static_cast<std::size_t>(s)];
      const std::size_t which = rng.bounded(pts.size());
      const int point = pts[which];
      pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(which));
      const Station& st = out.stations[static_cast<std::size_t>(s)];
      RobotSpec r = *tmpl;
      r.name = std::string(1, d.name) + std::to_string(k);
      r.start = d.poses[k];
      r.station = st.name;
      r.goal = st.delivery_points[static_cast<std::size_t>(point)];
      r.has_goal = true;
      out.robots.push_back(std::move(r));
    }
  }
  return out;
}

// ---- people ----

/// Robots' places across the hall from its walls: starts 1.0 m, goals 1.8 m in [m].
constexpr double kStartInset = 1.0, kGoalInset = 1.8;
/// Pedestrians start this far from the west and east walls, clear of the robots' places [m].
constexpr double kPeopleInset = 2.6;

std::optional<Draw> draw_people(const Scenario& sc, Rng& rng) {
  const LayoutSpec& L = sc.layout;
  const Vec2d lo = sc.world_min;
  const Vec2d hi = sc.world_max;
  const RobotSpec* tmpl = template_robot(sc);
  if (tmpl == nullptr) {
    return std::nullopt;
  }
  // robots: half from each side to the other, on distinct places of a 1 m grid along y
  const int n = draw_int(rng, L.robots);
  const int n_west = (n + 1) / 2;
  const int slots = static_cast<int>(std::floor((hi.y() - lo.y() - 2.0) / 1.0)) + 1;
  if (slots < n) {
    return std::nullopt;
  }
  const auto shuffled = [&] {
    std::vector<int> s(static_cast<std::size_t>(slots));
    std::iota(s.begin(), s.end(), 0);
    shuffle(s, rng);
    return s;
  };
  const std::vector<int> west_starts = shuffled(), east_starts = shuffled();
  const std::vector<int> west_goals = shuffled(), east_goals = shuffled();
  Draw out;
  for (int k = 0; k < n; ++k) {
    const bool from_west = k < n_west;
    const auto i = static_cast<std::size_t>(from_west ? k : k - n_west);
    const double ys = lo.y() + 1.0 + (from_west ? west_starts[i] : east_starts[i]);
    const double yg = lo.y() + 1.0 + (from_west ? east_goals[i] : west_goals[i]);
    RobotSpec r = *tmpl;
    r.name = "R" + std::to_string(k);
    r.station.clear();
    r.has_goal = true;
    r.start =
        from_west ? Pose2d{lo.x() + kStartInset, ys, 0.0} : Pose2d{hi.x() - kStartInset, ys, kPi};
    r.goal = from_west ? Vec2d(hi.x() - kGoalInset, yg) : Vec2d(lo.x() + kGoalInset, yg);
    out.robots.push_back(r);
  }
  // pedestrians: anywhere between the robots' places, clear of the file's obstacles and of
  // each other, each with its own heading and speed
  const std::vector<StaticGeom> geoms = scenario_geoms(sc);
  const int people = draw_int(rng, L.pedestrians);
  constexpr double kRadius = 0.25;
  for (int k = 0; k < people; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 100 && !placed; ++attempt) {
      const Vec2d p =
          point_in(rng, lo + Vec2d(kPeopleInset, 0), hi - Vec2d(kPeopleInset, 0), kRadius + 0.35);
      placed =
          std::all_of(geoms.begin(), geoms.end(),
                      [&](const StaticGeom& g) {
                        return disc_clearance(g, p, kRadius) >= 0.2;
                      }) &&
          std::all_of(out.pedestrians.begin(), out.pedestrians.end(), [&](const Pedestrian& o) {
            return (o.start - p).norm() >= o.radius + kRadius + 0.3;
          });
      if (placed) {
        Pedestrian q;
        q.name = "layout_person_" + std::to_string(k);
        q.start = p;
        q.heading = rng.uniform(-kPi, kPi);
        q.speed = draw_real(rng, L.walk_speed);
        q.radius = kRadius;
        out.pedestrians.push_back(q);
      }
    }
    if (!placed) {
      return std::nullopt;
    }
  }
  return out;
}

std::optional<Draw> draw_family(const Scenario& sc, Rng& rng) {
  switch (sc.layout.family) {
    case LayoutSpec::Family::kRooms:
      return draw_rooms(sc, rng);
    case LayoutSpec::Family::kMaze:
      return draw_maze(sc, rng);
    case LayoutSpec::Family::kCorridorTraffic:
      return draw_corridor_traffic(sc, rng);
    case LayoutSpec::Family::kDeadEnds:
      return draw_dead_ends(sc, rng);
    case LayoutSpec::Family::kHall:
      return draw_hall(sc, rng);
    case LayoutSpec::Family::kPeople:
      return draw_people(sc, rng);
    case LayoutSpec::Family::kNone:
      break;
  }
  return std::nullopt;
}

}  // namespace

Scenario scenario_for_seed(const Scenario& scenario, std::uint64_t seed) {
  if (scenario.layout.family == LayoutSpec::Family::kNone) {
    return scenario;
  }
  Rng rng(seed, kWorldStream, Purpose::kLayout);
  const std::vector<StaticGeom> base = scenario_geoms(scenario);
  for (int attempt = 0; attempt < std::max(1, scenario.layout.max_attempts); ++attempt) {
    std::optional<Draw> d = draw_family(scenario, rng);
    if (!d || d->robots.empty()) {
      continue;
    }
    Scenario out = scenario;
    for (std::size_t k = 0; k < d->walls.size(); ++k) {
      out.obstacles.push_back({"layout_" + std::to_string(k), d->walls[k]});
    }
    out.robots = std::move(d->robots);
    std::vector<StaticGeom> geoms = base;
    if (d->world_max) {  // a hall sizes its own world: the file's walls are not its walls
      out.world_max = *d->world_max;
      geoms = scenario_geoms(out);
    }
    for (const Shape& w : d->walls) {
      geoms.push_back(make_geom(w));
    }
    for (Station& s : d->stations) {
      geoms.push_back(make_geom(s.shape));
      out.stations.push_back(std::move(s));
    }
    for (const Pedestrian& q : d->pedestrians) {  // where each stands at the start
      Shape c;
      c.kind = Shape::Kind::kCircle;
      c.center = q.start;
      c.radius = q.radius;
      out.obstacles.push_back({q.name, c});
      geoms.push_back(make_geom(c));
    }
    out.pedestrians = std::move(d->pedestrians);
    if (!robots_fit(out, geoms, out.robots)) {
      continue;
    }
    std::vector<std::pair<Vec2d, Vec2d>> pairs;
    const std::vector<Vec2d> targets = route_targets(out);
    for (std::size_t i = 0; i < out.robots.size(); ++i) {
      if (std::isfinite(targets[i].x())) {
        pairs.emplace_back(out.robots[i].start.position(), targets[i]);
      }
    }
    if (route_exists(geoms, out.world_min, out.world_max, pairs, scenario.layout.route_inflation)) {
      return out;
    }
  }
  throw std::runtime_error(std::string("layout ") + to_string(scenario.layout.family) +
                           ": no draw of seed " + std::to_string(seed) +
                           " passed the route check in " +
                           std::to_string(scenario.layout.max_attempts) +
                           " attempts (a world too small for the family's sizes?)");
}

}  // namespace vpf::sim
