// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The document reader of the scenario loader (private to src/scenario/).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "scenario/tables.hpp"
#include "scenario/toml_access.hpp"

namespace vpf::sim::map {
class MapQuery;
}  // namespace vpf::sim::map

namespace vpf::sim::loader {

/// Reads a whole document into a Scenario, table by table, with every cross-field check. Its
/// members are defined in document.cpp (the tables), robots.cpp (robots and their
/// references) and checks.cpp (checks that span several tables).
struct Builder {
  const Ctx& ctx;
  const toml::table& root;
  const std::string& controller_arg;
  Scenario sc;

  Builder(const Ctx& c, const toml::table& r, const std::string& arg)
      : ctx(c), root(r), controller_arg(arg) {}

  std::vector<NamedShape> statics() const;

  /// Fails when a disc of `radius` at `p` (+ margin) leaves the world or touches static geometry.
  void check_disc(const Item& it, Vec2d p, double radius, double margin, const std::string& what,
                  const std::vector<NamedShape>& shapes) const;

  void check_in_world(const Item& it, const Shape& s) const;

  /// A point drawn uniformly in the world where a disc of radius + clearance touches no
  /// static shape, no wall of the map and none of `taken` (centre, radius); deterministic:
  /// the stream of robot `name` and `which` (0 start, 1 goal). Fails at `it` after 100,000
  /// draws.
  Vec2d free_point(const Item& it, const std::string& name, std::uint64_t which, double radius,
                   double clearance, const std::vector<std::pair<Vec2d, double>>& taken) const;

  /// Reads the document. Every table is read even when an earlier one failed, unless it
  /// depends on one that failed (its errors would be echoes of the first): all the errors of
  /// a file at once, up to kMaxErrors, each "file:line:col: key: message" on its own line.
  void build();

  /// Most errors one load reports; the rest are counted, not shown.
  static constexpr std::size_t kMaxErrors = 20;
  std::vector<std::string> errors;
  std::size_t errors_not_shown = 0;

  /// Thrown by a reader whose errors attempt() already recorded one by one (the robots).
  struct Recorded {};

  /// Runs `read`; a ScenarioError it throws is recorded. False when it failed (or when the
  /// error limit was reached before it ran: nothing more is read then).
  template <class F>
  bool attempt(F&& read) {
    if (errors.size() >= kMaxErrors) {
      ++errors_not_shown;
      return false;
    }
    try {
      read();
      return true;
    } catch (const ScenarioError& e) {
      errors.emplace_back(e.what());
      return false;
    } catch (const Recorded&) {
      return false;
    }
  }

  std::optional<Item> run_period_item;
  std::optional<Item> run_substeps_item;

  void read_run(Tab& top);

  void read_world(Tab& top);

  /// The floor plan of [map] (issue #22; map_table.cpp): read, traced, hashed.
  void read_map(Tab& top);

  std::shared_ptr<const map::MapQuery> map_query;  ///< free-space queries on sc.map

  void read_termination(Tab& top);

  std::optional<Item> t_max_item;
  std::optional<Item> mode_item;  ///< [termination] mode, when the file sets it

  /// ticks_per_seed() <= kMaxTicksPerSeed, blamed on the period if the file sets it (a tiny
  /// period is the usual cause), else on t_max.
  void check_tick_count() const;

  void read_randomization(Tab& top);

  /// Iterates an array of tables at `key` (an absent key is an empty list).
  template <class F>
  void each_table(Tab& top, const char* key, F&& f) {
    auto it = top.get(key);
    if (!it) {
      return;
    }
    const toml::array& a = it->array();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Item e = it->at(i);
      Tab t(ctx, e.table(), e.path);
      f(i, t, e);
      t.finish();
    }
  }

  /// A station/obstacle name: unique, and not one the world uses for its own shapes.
  std::string shape_name(const Item& n, std::set<std::string>& names) const;

  void read_stations(Tab& top, std::set<std::string>& names);

  void read_obstacles(Tab& top, std::set<std::string>& names);

  // defaults for all robots, read once
  std::optional<Item> def_controller, def_follower_controller, def_sensor, def_leader_sensor;
  std::optional<Item> def_localisation, def_actuators, def_amr;

  void read_robots(Tab& top);

  RawRobot read_robot(const Item& e, std::size_t i, const std::optional<std::string>& def_name);

  void resolve_robots(std::vector<RawRobot>& raw);

  /// The item a problem with a start pose points at: an overridden start.x/start.y if any (so
  /// the message names the --set KEY), else the start table, else the follower's leader key.
  Item start_blame(const RawRobot& r) const;

  void check_robot_overlaps(const std::vector<RawRobot>& raw, double margin) const;

  void check_goals_clear(const Item& it, const Shape& shape, const std::string& what) const;

  void read_events(Tab& top, std::set<std::string>& names);

  void read_clutter(Tab& top);

  /// A procedural layout family (issue #20): [layout] family = "rooms" | "maze" | ...
  void read_layout(Tab& top);

  std::optional<Item> clutter_item;
  std::optional<Item> route_inflation_item;

  /// With clutter: a route on the bare geometry at the nominal starts, else every draw fails.
  /// A continuous mission (issue #20) loops goal seekers of the VP, APF, DWA, VFH and ORCA
  /// laws only: a follower's pallet and an AGV's or AMR's route have no return leg yet.
  void check_continuous_mission() const;
  void check_clutter_route() const;

  /// The robot-to-robot radio (issue #19).
  void read_comms(Tab& top);

  /// Sub-steps: v_max * T_c / substeps <= radius / 4 for every robot (issue #4).
  void choose_substeps();
};

}  // namespace vpf::sim::loader
