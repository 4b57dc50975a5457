// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Procedural clutter of a seed (method.md §8b) and its route check (private to src/): the
/// scenario's own geometry, the point each robot must reach, a grid flood fill, the generator.

#include <cstdint>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"

namespace vpf::sim {

/// The static geometry of a scenario as clearance shapes: the boundary walls (when on),
/// obstacles and stations, in that order.
std::vector<StaticGeom> scenario_geoms(const Scenario& s);

/// The point each robot must be able to reach: its goal, or for a follower its root leader's
/// goal; NaN when the robot has no goal.
std::vector<Vec2d> route_targets(const Scenario& scenario);

/// True when a grid flood fill (resolution `cell` [m]) over [lo, hi] through the cells whose
/// centre is at least `inflation` from every active shape joins a free cell within `snap`
/// of `a` to one within `snap` of `b`.
bool route_exists(const std::vector<StaticGeom>& geoms, const Vec2d& lo, const Vec2d& hi,
                  const std::vector<std::pair<Vec2d, Vec2d>>& pairs, double inflation,
                  double cell = 0.05, double snap = 0.3);

/// Cells of route_exists()'s grid over [lo, hi] (the cell grows to keep it <= 4e6).
double route_grid_cells(const Vec2d& lo, const Vec2d& hi, double cell = 0.05);

/// The route check of generate_clutter() on the scenario's own geometry, without clutter, from
/// `starts`. False means no clutter draw can ever pass it: clutter only removes free cells.
bool clutter_route_possible(const Scenario& scenario, const std::vector<Pose2d>& starts);

/// Most geometry queries generate_clutter() spends on one seed (placement tries times the
/// start, goal and static shapes each checks, plus route-grid cells per route check), then it
/// fails. Deterministic, so a seed fails the same way on every machine; about 10 s. Well above
/// what the shipped `clutter` needs (at most 200 attempts of 48,000 cells and a few hundred
/// tries).
inline constexpr double kClutterWorkBudget = 5e7;

/// Procedural clutter of this seed (method.md §8b): random axis-aligned boxes (70 %) and round
/// pillars (30 %, as the prototype generator) inside the
/// clutter area up to `density` of its area, none within keep_clear (body clearance) of a
/// start or goal and none overlapping the scenario's own geometry, resampled until
/// route_exists() with inflation route_inflation joins every start to its target. Empty when
/// clutter is disabled. Throws std::runtime_error at once when no route exists even without
/// clutter, and after max_attempts failures or kClutterWorkBudget queries.
std::vector<Obstacle> generate_clutter(const Scenario& scenario, const std::vector<Pose2d>& starts,
                                       std::uint64_t seed);

/// As above with another work budget (tests).
std::vector<Obstacle> generate_clutter(const Scenario& scenario, const std::vector<Pose2d>& starts,
                                       std::uint64_t seed, double work_budget);

}  // namespace vpf::sim
