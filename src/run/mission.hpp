// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Per-seed set-up of a run: controller parameters by name, start-pose randomization and
/// procedural clutter with its route check (method.md §8b). Used by run_seed().

#include <cstdint>
#include <memory>
#include <vector>

#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"
#include "world/world.hpp"

namespace vpf::sim {

/// The controller parameters of `spec` with the switches its controller name implies:
/// "vpf" escape on; "vpf-reactive" escape off; "vpf-paper" paper_sum omega, escape off;
/// "vpf-kt0" k_t = 0, escape off; "apf" the APF law, escape off. Unknown names keep the
/// parameters as given. control_period is set to the scenario's T_c.
vpf::Params<double> resolve_params(const RobotSpec& spec, double control_period);

/// Start poses of this seed: start +/- start_xy (uniform) and +/- start_theta, or y uniform in
/// [y_lo, y_hi] for traps. A draw that would overlap static geometry or an earlier robot is
/// redrawn (up to 16 times, then the nominal start is used). Each robot has its own stream.
std::vector<Pose2d> randomized_starts(const Scenario& scenario, std::uint64_t seed);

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

/// One seed of a scenario stepped tick by tick; run_seed() is `while (sim.step()) {}` and
/// `sim.result()`. For benchmarks (stepping a large world) and tests. Single-threaded.
class Simulation {
 public:
  /// Sets the seed up (starts, clutter, world, controllers). Throws like run_seed().
  Simulation(const Scenario& scenario, std::uint64_t seed, const RunOptions& options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One control tick (sense, control, integrate). False once the run has ended.
  bool step();

  /// True once the run has ended (all robots done, paper stop, or t_max).
  bool finished() const;

  /// Simulated time at the start of the current tick (at the end: the run's time) [s].
  double time() const;

  /// The world as it is now.
  const World& world() const;

  /// Outcomes and metrics as of now (robots not done count as "timeout").
  SeedResult result() const;

  /// As result(), moving the recorded trajectory out (it is empty afterwards).
  SeedResult take_result();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Margin around robots an appearing or moving obstacle waits for [m].
inline constexpr double kAppearMargin = 0.05;

/// Applies a scripted world event. Appear and move wait (return false, change nothing) while
/// the new footprint is within `margin` of a robot; disappear (and events naming an unknown
/// obstacle) always apply. Returns true once the event is done with.
bool apply_event(World& world, const WorldEvent& event, double margin = kAppearMargin);

}  // namespace vpf::sim
