// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Per-seed set-up of a run: controller parameters by name and start-pose randomization (the
/// procedural clutter and its route check are in scenario/clutter.hpp, included here), the
/// stepped Simulation and world events. Used by run_seed().

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vpf/neighbour_state.hpp>
#include <vpf/params.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "scenario/clutter.hpp"
#include "world/clearance.hpp"
#include "world/sensor.hpp"
#include "world/world.hpp"

namespace vpf::sim {

/// The controller parameters of `spec` with the switches its controller name implies
/// (loader::apply_controller_name, for followers too), the drive's figures (a_brake,
/// turn_accel, command_latency) from its [actuators], and control_period the scenario's T_c.
vpf::Params<double> resolve_params(const RobotSpec& spec, double control_period);

/// Start poses of this seed: start +/- start_xy (uniform) and +/- start_theta, or y uniform in
/// [y_lo, y_hi] for traps. A draw that would overlap static geometry or an earlier robot is
/// redrawn (up to 16 times, then the nominal start is used). Each robot has its own stream.
std::vector<Pose2d> randomized_starts(const Scenario& scenario, std::uint64_t seed);

/// What robot `robot`'s controller gets in one tick (Simulation::observe()): its pose as its
/// localisation gives it, its scan labelled as its sensor.labels says, and for a follower what
/// its leader sensor measured of the robot it follows this tick (`target`).
struct Observation {
  int robot = 0;
  bool done = false;                        ///< done robots are not sensed (the rest is stale)
  Pose2d pose;                              ///< localised pose [m, m, rad]
  Scan scan;                                ///< robot frame, REP-117 ranges
  vpf::LeaderObservation<double> leader{};  ///< followers only
  int target = -1;                          ///< followers: the robot followed (else -1)
  /// what its radio's table says of the robots around, in the frame of `pose` (kOrca only)
  std::vector<vpf::NeighbourState<double>> neighbours;
};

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

  /// Senses this tick for every robot, in scenario order, and returns what their controllers
  /// get; repeated calls before step() return the same. Empty once the run has ended.
  const std::vector<Observation>& observe();

  /// The tick observe() sensed (sensing first if it was not called), each robot driven by its
  /// command in `commands` (one per robot; nullopt: its own controller). An external command
  /// is clamped to the robot's v_min..v_max and +/-omega_max. Same outcome rules as step();
  /// step() is this with every command nullopt. Throws std::invalid_argument for a wrong count.
  bool step(const std::vector<std::optional<vpf::Command<double>>>& commands);

  /// Robots in the scenario.
  std::size_t robot_count() const;

  /// Each robot's outcome so far, in scenario order: its outcome once done, "running" before;
  /// once the run has ended, as result() reports them.
  std::vector<std::string> outcomes() const;

  /// The controller parameters robot `robot` runs with (after its controller name).
  vpf::Params<double> params(std::size_t robot) const;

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
