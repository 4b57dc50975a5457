// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The tables of a scenario document, one Builder member each: build() (the top level, in
/// reading order), run, world, termination, randomization, stations, obstacles, events, clutter.

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/builder.hpp"
#include "scenario/clutter.hpp"
#include "scenario/params.hpp"
#include "world/shape_rules.hpp"

namespace vpf::sim::loader {

void Builder::build() {
  Tab top(ctx, root, "");
  const bool description_ok = attempt([&] {
    const Item d = top.need("description");
    sc.description = d.string();
    d.require(!sc.description.empty() && sc.description.size() <= 200,
              "must be one line of 1 to 200 characters");
    d.require(std::none_of(sc.description.begin(), sc.description.end(),
                           [](char c) {
                             return static_cast<unsigned char>(c) < 0x20;
                           }),
              "must be one line (no control characters)");
  });
  // a table that depends on a failed one is not read: its errors would echo the first
  const bool run_ok = attempt([&] {
    read_run(top);
  });
  const bool world_ok = attempt([&] {
    read_world(top);
  });
  // before events (their times are checked against t_max)
  const bool termination_ok = attempt([&] {
    read_termination(top);
  });
  if (run_ok && termination_ok) {
    attempt([&] {
      check_tick_count();
    });
  }
  const bool randomization_ok = attempt([&] {
    read_randomization(top);
  });
  std::set<std::string> shape_names;
  bool all_read = description_ok && run_ok && world_ok && termination_ok && randomization_ok;
  // the map lies in the world; everything placed in the world may touch its walls
  const bool map_ok = world_ok && attempt([&] {
                        read_map(top);
                      });
  all_read = all_read && map_ok;
  if (world_ok && map_ok) {
    const bool stations_ok = attempt([&] {
      read_stations(top, shape_names);
    });
    const bool obstacles_ok = attempt([&] {
      read_obstacles(top, shape_names);
    });
    const bool statics_ok = stations_ok && obstacles_ok;
    const bool robots_ok = run_ok && attempt([&] {
                             read_robots(top);
                           });
    const bool events_ok = statics_ok && termination_ok && attempt([&] {
                             read_events(top, shape_names);
                           });
    const bool clutter_ok =
        statics_ok && attempt([&] {
          read_clutter(top);
          if (sc.clutter.enabled && clutter_item && sc.map.kind != MapSpec::Kind::kNone) {
            clutter_item->fail(
                "procedural clutter does not know the walls of [map] yet; "
                "remove one");
          }
        });
    if (clutter_ok && robots_ok) {
      attempt([&] {
        check_clutter_route();
      });
    }
    if (robots_ok && termination_ok) {
      attempt([&] {
        check_continuous_mission();
      });
    }
    const bool layout_ok = robots_ok && clutter_ok && attempt([&] {
                             read_layout(top);
                           });
    all_read = all_read && statics_ok && robots_ok && events_ok && clutter_ok && layout_ok;
  }
  all_read = attempt([&] {
               read_comms(top);
             }) &&
             all_read;
  // unknown top-level keys: only when every table took its keys (a skipped one did not)
  if (all_read) {
    attempt([&] {
      top.forbid("name", "the scenario's name is its file name; remove this key");
      top.finish();
    });
  }
  if (errors.size() == 1 && errors_not_shown == 0) {
    throw ScenarioError(errors.front());
  }
  if (!errors.empty()) {
    // in the order of the file (an editor's error list); a message without a line first
    const auto position = [&](const std::string& e) {
      std::pair<long, long> at{0, 0};
      if (e.rfind(ctx.file + ":", 0) == 0) {
        char* end = nullptr;
        at.first = std::strtol(e.c_str() + ctx.file.size() + 1, &end, 10);
        at.second = *end == ':' ? std::strtol(end + 1, nullptr, 10) : 0;
      }
      return at;
    };
    std::stable_sort(errors.begin(), errors.end(), [&](const std::string& a, const std::string& b) {
      return position(a) < position(b);
    });
    std::string all;
    for (const auto& e : errors) {
      all += e + "\n";
    }
    all += ctx.file + ": " + std::to_string(errors.size()) + " errors" +
           (errors_not_shown > 0
                ? " shown; reading stopped at the limit of " + std::to_string(kMaxErrors)
                : std::string());
    throw ScenarioError(all);
  }
}

void Builder::read_run(Tab& top) {
  auto it = top.get("run");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "run");
  if (auto p = t.get("control_period")) {
    sc.control_period = positive(*p);
    p->require(sc.control_period <= 1, "must be <= 1 s, got " + fmt(sc.control_period));
    run_period_item = p;
  }
  if (auto s = t.get("substeps")) {
    const std::int64_t n = s->integer();
    s->require(n >= 1 && n <= kMaxSubsteps,
               "must be in 1.." + std::to_string(kMaxSubsteps) + ", got " + std::to_string(n));
    sc.substeps = static_cast<int>(n);
    run_substeps_item = s;
  }
  if (auto s = t.get("seeds")) {
    const toml::array& a = s->array();
    s->require(a.size() == 2, "expected [first, last] (last excluded)");
    const std::int64_t first = s->at(0).integer();
    const std::int64_t last = s->at(1).integer();
    s->require(first >= 0 && last > first, "needs 0 <= first < last, got [" +
                                               std::to_string(first) + ", " + std::to_string(last) +
                                               "]");
    // the runner's limit, checked here so the message points at this key, not at a --seeds
    // that was never given
    s->require(static_cast<std::uint64_t>(last - first) <= kMaxSeedsPerRun,
               "the range holds " + std::to_string(last - first) + " seeds, more than the " +
                   "maximum " + std::to_string(kMaxSeedsPerRun));
    sc.seeds_first = static_cast<std::uint64_t>(first);
    sc.seeds_last = static_cast<std::uint64_t>(last);
  }
  t.finish({{"dt", "use control_period [s]"}});
}

void Builder::read_world(Tab& top) {
  const Item w = top.need("world");
  Tab t(ctx, w.table(), "world");
  sc.world_min = t.need("min").vec2();
  const Item hi = t.need("max");
  sc.world_max = hi.vec2();
  hi.require(sc.world_max.x() > sc.world_min.x() && sc.world_max.y() > sc.world_min.y(),
             "world max must exceed min in x and y");
  sc.boundary_walls = t.boolean("boundary_walls", true);
  if (sc.boundary_walls) {
    const std::string problem = world_bounds_problem(sc.world_min, sc.world_max);
    hi.require(problem.empty(), problem);
  }
  t.finish();
}

void Builder::read_termination(Tab& top) {
  auto it = top.get("termination");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "termination");
  if (auto m = t.get("mode")) {
    constexpr Termination::Mode kModes[] = {Termination::Mode::kAll, Termination::Mode::kPaper,
                                            Termination::Mode::kContinuous};
    sc.termination.mode = kModes[m->choice({"all", "paper", "continuous"})];
    mode_item = m;
  }
  if (auto m = t.get("t_max")) {
    sc.termination.t_max = positive(*m);
    t_max_item = m;
  }
  if (auto m = t.get("stuck_time")) {
    sc.termination.stuck_time = positive(*m);
  }
  if (auto m = t.get("stuck_distance")) {
    sc.termination.stuck_distance = non_negative(*m);
  }
  if (auto m = t.get("park_time")) {
    sc.termination.park_time = positive(*m);
  }
  t.finish();
}

void Builder::read_randomization(Tab& top) {
  auto it = top.get("randomization");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "randomization");
  if (auto m = t.get("start_xy")) {
    sc.randomization.start_xy = non_negative(*m);
    m->require(sc.randomization.start_xy <= 1, "must be <= 1 m");
  }
  if (auto m = t.get("start_theta_deg")) {
    const double x = non_negative(*m);
    m->require(x <= 180, "must be <= 180 degrees");
    sc.randomization.start_theta = x * kDegToRad;
  }
  if (auto m = t.get("start_y_range")) {
    const Vec2d r = m->vec2();
    m->require(r.x() <= r.y(), "expected [y_lo, y_hi] with y_lo <= y_hi");
    sc.randomization.start_y_range = true;
    sc.randomization.y_lo = r.x();
    sc.randomization.y_hi = r.y();
  }
  t.finish({{"start_theta", "angles are given in degrees: use start_theta_deg"}});
}

std::string Builder::shape_name(const Item& n, std::set<std::string>& names) const {
  const std::string name = n.name();
  n.require(
      name.rfind("__", 0) != 0 && name.rfind("clutter_", 0) != 0 && name.rfind("layout_", 0) != 0,
      "names starting with \"__\", \"clutter_\" or \"layout_\" are reserved for the "
      "simulator");
  n.require(names.insert(name).second, "duplicate name '" + name + "'");
  return name;
}

void Builder::read_stations(Tab& top, std::set<std::string>& names) {
  each_table(top, "stations", [&](std::size_t, Tab& t, const Item& e) {
    Station s;
    s.name = shape_name(t.need("name"), names);
    s.shape = read_shape(t);
    check_in_world(e, s.shape);
    if (auto dp = t.get("delivery_points")) {
      const std::size_t k = dp->array().size();
      for (std::size_t j = 0; j < k; ++j) {
        s.delivery_points.push_back(dp->at(j).vec2());
      }
    }
    sc.stations.push_back(std::move(s));
  });
}

void Builder::read_obstacles(Tab& top, std::set<std::string>& names) {
  each_table(top, "obstacles", [&](std::size_t i, Tab& t, const Item& e) {
    Obstacle o;
    if (auto n = t.get("name")) {
      o.name = shape_name(*n, names);
    } else {
      o.name = "obstacle" + std::to_string(i);
      e.require(names.insert(o.name).second, "duplicate name '" + o.name + "' (give a name)");
    }
    o.shape = read_shape(t);
    check_in_world(e, o.shape);
    sc.obstacles.push_back(std::move(o));
  });
}

void Builder::read_events(Tab& top, std::set<std::string>& names) {
  struct Pending {
    WorldEvent e;
    Item item;               // the `obstacle` key
    std::optional<Item> to;  // move: the `to` key
  };

  std::vector<Pending> evs;
  each_table(top, "events", [&](std::size_t, Tab& t, const Item& e) {
    WorldEvent ev;
    const Item ti = t.need("time");
    ev.time_s = non_negative(ti);
    ti.require(ev.time_s <= sc.termination.t_max,
               "event at " + fmt(ev.time_s) + " s is after termination.t_max (" +
                   fmt(sc.termination.t_max) + " s) and would never happen");
    const std::size_t k = t.need("kind").choice({"appear", "move", "disappear"});
    ev.kind = k == 0   ? WorldEvent::Kind::kAppear
              : k == 1 ? WorldEvent::Kind::kMove
                       : WorldEvent::Kind::kDisappear;
    const Item o = t.need("obstacle");
    ev.obstacle = o.name();
    std::optional<Item> to;
    if (ev.kind == WorldEvent::Kind::kAppear) {
      o.require(names.count(ev.obstacle) == 0,
                "'" + ev.obstacle + "' already exists; an appearing obstacle needs a new name");
      (void)shape_name(o, names);
      ev.shape = read_shape(t);
      check_in_world(e, ev.shape);
      check_goals_clear(e, ev.shape, "the appearing obstacle");
    } else if (ev.kind == WorldEvent::Kind::kMove) {
      to = t.need("to");
      ev.to = to->vec2();
    }
    evs.push_back({std::move(ev), o, to});
  });
  std::stable_sort(evs.begin(), evs.end(), [](const Pending& a, const Pending& b) {
    return a.e.time_s < b.e.time_s;
  });
  // an obstacle exists from the start (static) or from its appear event until it disappears
  std::map<std::string, Shape> present;
  for (const Obstacle& o : sc.obstacles) {
    present.emplace(o.name, o.shape);
  }
  for (const Station& s : sc.stations) {
    present.emplace(s.name, s.shape);
  }
  for (Pending& p : evs) {
    if (p.e.kind == WorldEvent::Kind::kAppear) {
      present.emplace(p.e.obstacle, p.e.shape);
    } else {
      const auto it = present.find(p.e.obstacle);
      p.item.require(it != present.end(), "no obstacle or station named '" + p.e.obstacle +
                                              "' exists at t = " + fmt(p.e.time_s) + " s");
      if (p.e.kind == WorldEvent::Kind::kDisappear) {
        present.erase(it);
      } else {
        // the shape keeps its orientation; its centre (polygon, segment: the mean of the
        // points) goes to `to`
        it->second = scenario_geom::moved(it->second, p.e.to);
        check_in_world(*p.to, it->second);
        check_goals_clear(*p.to, it->second, "the moved obstacle");
      }
    }
    sc.events.push_back(std::move(p.e));
  }
}

void Builder::read_clutter(Tab& top) {
  auto it = top.get("clutter");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "clutter");
  ClutterSpec& c = sc.clutter;
  c.enabled = t.boolean("enabled", true);
  c.area_min = sc.world_min;
  c.area_max = sc.world_max;
  if (auto a = t.get("area_min")) {
    c.area_min = a->vec2();
  }
  std::optional<Item> amax = t.get("area_max");
  if (amax) {
    c.area_max = amax->vec2();
  }
  const Item blame = amax ? *amax : *it;
  blame.require(c.area_max.x() > c.area_min.x() && c.area_max.y() > c.area_min.y(),
                "clutter area max must exceed min in x and y");
  blame.require(c.area_min.x() >= sc.world_min.x() && c.area_min.y() >= sc.world_min.y() &&
                    c.area_max.x() <= sc.world_max.x() && c.area_max.y() <= sc.world_max.y(),
                "the clutter area must lie inside the world");
  if (auto d = t.get("density")) {
    c.density = non_negative(*d);
    d->require(c.density <= 0.5, "must be in [0, 0.5], got " + fmt(c.density));
  }
  if (auto d = t.get("box_half_min")) {
    c.box_half_min = positive(*d);
    // every clutter box must be one the world builds (shape_rules.hpp)
    d->require(c.box_half_min > kMinShapeSize, "must be > " + fmt(kMinShapeSize) +
                                                   " m (the smallest box half size the "
                                                   "world builds), got " +
                                                   fmt(c.box_half_min));
  }
  std::optional<Item> bmax = t.get("box_half_max");
  if (bmax) {
    c.box_half_max = positive(*bmax);
  }
  (bmax ? *bmax : *it)
      .require(c.box_half_min <= c.box_half_max, "box_half_min must not exceed box_half_max");
  if (auto d = t.get("pillar_radius_min")) {
    c.pillar_radius_min = positive(*d);
    d->require(c.pillar_radius_min > kMinShapeSize,
               "must be > " + fmt(kMinShapeSize) +
                   " m (the smallest circle radius the world builds), got " +
                   fmt(c.pillar_radius_min));
  }
  std::optional<Item> pmax = t.get("pillar_radius_max");
  if (pmax) {
    c.pillar_radius_max = positive(*pmax);
  }
  (pmax ? *pmax : *it)
      .require(c.pillar_radius_min <= c.pillar_radius_max,
               "pillar_radius_min must not exceed pillar_radius_max");
  if (auto d = t.get("keep_clear")) {
    c.keep_clear = non_negative(*d);
  }
  if (auto d = t.get("route_inflation")) {
    c.route_inflation = positive(*d);
  }
  if (auto d = t.get("max_attempts")) {
    const std::int64_t n = d->integer();
    d->require(
        n >= 1 && n <= kMaxClutterAttempts,
        "must be in 1.." + std::to_string(kMaxClutterAttempts) + ", got " + std::to_string(n));
    c.max_attempts = static_cast<int>(n);
  }
  t.finish();
  clutter_item = it;
  route_inflation_item = t.get("route_inflation");
}

namespace {

/// [lo, hi] of integers in [min, max], lo <= hi.
std::array<int, 2> int_range(const Item& it, int min, int max) {
  const toml::array& a = it.array();
  it.require(a.size() == 2, "expected [lo, hi], got an array of " + std::to_string(a.size()));
  std::array<int, 2> r{};
  for (std::size_t k = 0; k < 2; ++k) {
    const std::int64_t v = it.at(k).integer();
    it.at(k).require(v >= min && v <= max, "must be in " + std::to_string(min) + ".." +
                                               std::to_string(max) + ", got " + std::to_string(v));
    r[k] = static_cast<int>(v);
  }
  it.require(r[0] <= r[1], "lo must not exceed hi");
  return r;
}

/// [lo, hi] of numbers in [min, max], lo <= hi.
std::array<double, 2> real_range(const Item& it, double min, double max) {
  const toml::array& a = it.array();
  it.require(a.size() == 2, "expected [lo, hi], got an array of " + std::to_string(a.size()));
  std::array<double, 2> r{};
  for (std::size_t k = 0; k < 2; ++k) {
    r[k] = it.at(k).number();
    it.at(k).require(r[k] >= min && r[k] <= max,
                     "must be in [" + fmt(min) + ", " + fmt(max) + "], got " + fmt(r[k]));
  }
  it.require(r[0] <= r[1], "lo must not exceed hi");
  return r;
}

}  // namespace

void Builder::read_layout(Tab& top) {
  auto it = top.get("layout");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "layout");
  LayoutSpec& L = sc.layout;
  using F = LayoutSpec::Family;
  const F families[] = {F::kRooms,    F::kMaze, F::kCorridorTraffic,
                        F::kDeadEnds, F::kHall, F::kPeople};
  L.family = families[t.need("family").choice(
      {"rooms", "maze", "corridor_traffic", "dead_ends", "hall", "people"})];
  if (auto d = t.get("wall_thickness")) {
    L.wall_thickness = positive(*d);
    d->require(L.wall_thickness >= 0.02 && L.wall_thickness <= 1,
               "must be in [0.02, 1] m, got " + fmt(L.wall_thickness));
  }
  if (auto d = t.get("route_inflation")) {
    L.route_inflation = positive(*d);
  }
  if (auto d = t.get("max_attempts")) {
    const std::int64_t n = d->integer();
    d->require(
        n >= 1 && n <= kMaxClutterAttempts,
        "must be in 1.." + std::to_string(kMaxClutterAttempts) + ", got " + std::to_string(n));
    L.max_attempts = static_cast<int>(n);
  }
  const auto chance = [](const Item& d) {
    const double p = d.number();
    d.require(p >= 0 && p <= 1, "must be in [0, 1], got " + fmt(p));
    return p;
  };
  const int followers =
      static_cast<int>(std::count_if(sc.robots.begin(), sc.robots.end(), [](const RobotSpec& r) {
        return r.role == RobotSpec::Role::kFollower;
      }));
  const bool goal_seeker = std::any_of(sc.robots.begin(), sc.robots.end(), [](const RobotSpec& r) {
    return r.role != RobotSpec::Role::kFollower;
  });
  it->require(goal_seeker,
              "a layout family needs a robot that is not a follower as its template ([[robots]])");
  switch (L.family) {
    case F::kRooms:
      if (auto d = t.get("rooms_x")) {
        L.rooms_x = int_range(*d, 1, 20);
      }
      if (auto d = t.get("rooms_y")) {
        L.rooms_y = int_range(*d, 1, 20);
      }
      if (auto d = t.get("door_width")) {
        L.door_width = real_range(*d, 0.3, 10);
      }
      if (auto d = t.get("extra_door")) {
        L.extra_door = chance(*d);
      }
      break;
    case F::kMaze:
      if (auto d = t.get("corridor_width")) {
        L.corridor_width = real_range(*d, 0.3, 20);
      }
      if (auto d = t.get("dead_end_goal")) {
        L.dead_end_goal = chance(*d);
      }
      if (auto d = t.get("loops")) {
        L.loops = chance(*d);
      }
      break;
    case F::kCorridorTraffic:
      if (auto d = t.get("corridor_width")) {
        L.corridor_width = real_range(*d, 0.3, 20);
      }
      if (auto d = t.get("robots")) {
        L.robots = int_range(*d, 1, 200);
      }
      if (auto d = t.get("bends")) {
        L.bends = int_range(*d, 0, 10);
      }
      if (auto d = t.get("bay_depth")) {
        L.bay_depth = positive(*d);
        d->require(2 * L.bay_depth < sc.world_max.x() - sc.world_min.x(),
                   "two bays must leave room for the corridor in the world");
      }
      break;
    case F::kDeadEnds:
      if (auto d = t.get("pockets")) {
        L.pockets = int_range(*d, 0, 10);
      }
      if (auto d = t.get("pocket_size")) {
        L.pocket_size = real_range(*d, 0.5, 20);
      }
      break;
    case F::kHall:
      L.robots = {100, 1000};
      if (auto d = t.get("robots")) {
        L.robots = int_range(*d, 1, 4000);
      }
      if (auto d = t.get("flows")) {
        const toml::array& a = d->array();
        d->require(!a.empty(), "expected a list of flows, got an empty array");
        L.flows = 0;
        constexpr std::uint8_t kFlows[] = {LayoutSpec::kCrossing, LayoutSpec::kOneWay,
                                           LayoutSpec::kMixed};
        for (std::size_t k = 0; k < a.size(); ++k) {
          L.flows |= kFlows[d->at(k).choice({"crossing", "one_way", "mixed"})];
        }
      }
      if (auto d = t.get("station_size")) {
        L.station_size = real_range(*d, 0.5, 20);
      }
      if (auto d = t.get("aisle_width")) {
        // two robots standing at facing delivery points (0.6 m off each face) must fit
        L.aisle_width = real_range(*d, 2.0, 20);
      }
      if (auto d = t.get("station_gaps")) {
        L.station_gaps = chance(*d);
        d->require(L.station_gaps <= 0.5, "must be at most 0.5, got " + fmt(L.station_gaps));
      }
      break;
    case F::kPeople:
      L.robots = {1, 6};
      if (auto d = t.get("robots")) {
        L.robots = int_range(*d, 1, 40);
      }
      if (auto d = t.get("pedestrians")) {
        L.pedestrians = int_range(*d, 0, 100);
      }
      if (auto d = t.get("walk_speed")) {
        L.walk_speed = real_range(*d, 0, 3);
      }
      if (auto d = t.get("turn_time")) {
        L.turn_time = positive(*d);
      }
      if (auto d = t.get("turn_deg")) {
        L.turn_deg = non_negative(*d);
        d->require(L.turn_deg <= 180, "must be in [0, 180] deg, got " + fmt(L.turn_deg));
      }
      break;
    case F::kNone:
      break;
  }
  if (L.family != F::kCorridorTraffic && L.family != F::kHall && L.family != F::kPeople) {
    if (auto d = t.get("followers")) {
      L.followers = int_range(*d, 0, followers);
    }
  }
  t.finish();
  if (sc.clutter.enabled && clutter_item) {
    it->fail("a layout family draws its own walls; remove [clutter] or [layout]");
  }
  if (sc.map.kind != MapSpec::Kind::kNone) {
    it->fail("a layout family draws its own walls; remove [map] or [layout]");
  }
}

void Builder::read_comms(Tab& top) {
  auto it = top.get("comms");
  if (!it) {
    return;
  }
  Tab t(ctx, it->table(), "comms");
  CommsSpec& c = sc.comms;
  // a key with its lower bound (> 0 or >= 0) and an upper one in its unit
  const auto bounded = [&](const char* key, double (*lower)(const Item&), double max,
                           const char* unit, double& out) {
    auto m = t.get(key);
    if (m) {
      out = lower(*m);
      m->require(out <= max, "must be <= " + fmt(max) + " " + unit + ", got " + fmt(out));
    }
    return m.has_value();
  };
  bounded("rate_hz", positive, 1000, "Hz", c.rate_hz);
  bounded("latency_s", non_negative, 10, "s", c.latency_s);
  bounded("position_sigma_m", non_negative, 10, "m", c.position_sigma);
  bounded("range_m", positive, 1000, "m", c.range);
  bounded("stale_s", positive, 60, "s", c.stale_s);
  double heading_deg = 0;
  if (bounded("heading_sigma_deg", non_negative, 180, "degrees", heading_deg)) {
    c.heading_sigma = heading_deg * kDegToRad;
  }
  if (auto m = t.get("loss")) {
    c.loss = non_negative(*m);
    m->require(c.loss <= 1, "must be in [0, 1], got " + fmt(c.loss));
  }
  t.finish({{"heading_sigma", "angles are given in degrees: use heading_sigma_deg"}});
}

}  // namespace vpf::sim::loader
