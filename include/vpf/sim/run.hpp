// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The simulator's entry points: load a scenario, run one seed, report what happened.
/// Host code (exceptions, standard containers). vpfsim, the tests and the benchmarks all go
/// through these functions; scenario setup lives only in src/scenario/.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vpf::sim {

/// The header of robots.csv, one column per RobotResult field. A public contract (issues
/// #5/#6): columns are only ever appended (waiting_time_s, blocked: issue #8; longest_still_s:
/// issue #17). vpfsim writes
/// it; the renderer reads it back for pictures.
inline constexpr std::string_view kRobotsCsvHeader =
    "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
    "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,formation_rms_psi_rad,"
    "formation_max_psi_rad,circulation_episodes,pallets_delivered,waiting_time_s,blocked,"
    "longest_still_s";

/// A bad scenario file or override. what() is "file:line:col: message" (key named in message).
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scenario;      // defined in vpf/sim/scenario.hpp
class ControllerTap;  // defined in vpf/sim/controller_tap.hpp

/// One built-in scenario, as `vpfsim list` shows it.
struct ScenarioInfo {
  std::string name;         ///< what --scenario takes
  std::string description;  ///< one line
  std::string path;         ///< the TOML file
};

/// Controllers selectable with --controller (method.md §2, §6.1; issue #6).
/// "vpf" (escape on), "vpf-reactive", "vpf-paper", "vpf-kt0", "apf", "agv" (the route follower
/// of vpf/agv.hpp; issue #8), "dwa" and "vfh" (the local planners of issue #23), "amr" (a path
/// planned on the plant's map, followed by the DWA; src/run/amr.hpp), "orca" (reciprocal
/// avoidance of the neighbours in the robot's radio table), "vpf-memory" (vpf with the memory
/// mode of method.md §2.9: vpf/local_map.hpp; issue #20).
std::vector<std::string> controller_names();

/// Built-in scenarios, sorted by name.
std::vector<ScenarioInfo> list_scenarios();

/// Loads NAME (a file in the scenario directory) or PATH, applies `overrides` ("a.b.c", "value"
/// strings, parsed as TOML values and validated exactly like the file) and an optional controller
/// name ("" keeps the scenario's). Throws ScenarioError naming file:line:col and the key.
Scenario load_scenario(const std::string& name_or_path,
                       const std::vector<std::pair<std::string, std::string>>& overrides = {},
                       const std::string& controller = "");

/// Like load_scenario, for scenario text already in memory; `file` names it in messages and
/// its stem is the scenario name (fuzzing, tests, scenarios embedded in a run directory).
Scenario load_scenario_text(const std::string& text, const std::string& file,
                            const std::vector<std::pair<std::string, std::string>>& overrides = {},
                            const std::string& controller = "");

/// What a run records per control tick and robot (trajectories/seed_NNNNNN.csv).
struct TrajectorySample {
  double time_s = 0;
  int robot = 0;
  double x_m = 0, y_m = 0, theta_rad = 0;
  double v_mps = 0, omega_radps = 0;  ///< commanded
  std::string mode;                   ///< controller mode: free|avoid|circulate|follow|done|...
  std::string status;                 ///< core Status name: ok|delivered|non_finite_input|...
  double clearance_m = 0;             ///< nearest body-to-anything clearance this tick
  double formation_error_m = 0;       ///< l - l_d for followers, 0 otherwise
  double formation_error_rad = 0;     ///< wrap(psi_d - psi) for followers, 0 otherwise
  int target = -1;         ///< follower: robot it follows this tick (its leader, or the robot ahead
                           ///< while the leader is occluded); -1 for other robots
  std::uint64_t seed = 0;  ///< the seed of the run
  std::string name;        ///< the robot's name (as in robots.csv)
  long long tick = -1;     ///< control tick (time_s = tick x control_period); -1 when unknown
};

/// Metrics of one robot over one seed (robots.csv; method.md §5.3, issue #5).
struct RobotResult {
  int robot = 0;
  std::string name;
  std::string role;     ///< single|leader|follower
  std::string outcome;  ///< success|stuck|collision|timeout|circulation_failed|crashed
  double time_s = 0;    ///< time at which it stopped (or the end of the run)
  double path_length_m = 0;
  double min_clearance_static_m = 0;
  double min_clearance_robot_m = 0;
  int collisions = 0;
  double formation_rms_l_m = 0, formation_max_l_m = 0;
  double formation_rms_psi_rad = 0, formation_max_psi_rad = 0;
  int circulation_episodes = 0;
  int pallets_delivered = 0;
  double waiting_time_s = 0;  ///< time not done with commanded |v| < 0.02 m/s (AGV: safety stop)
  bool blocked = false;       ///< one stop lasted stuck_time, or it ended stopped and not done
  /// The longest time it stayed within stuck_distance of one point while not done, in any mode
  /// (circulating, an AGV's safety stop): method.md §5.3 calls >= 10 s stuck (issue #17).
  double longest_still_s = 0;
};

/// Everything one seed produced. Depends only on (scenario, seed, options): byte-identical
/// when written by the same binary.
struct SeedResult {
  std::uint64_t seed = 0;
  std::string outcome;  ///< success only when every robot's is
  double time_s = 0;    ///< simulated time at the end of the run
  int collisions = 0;
  double min_clearance_m = 0;  ///< over robots, static and robot-robot
  double path_length_m = 0;    ///< sum over robots
  int pallets_delivered = 0;
  double waiting_time_s = 0;  ///< sum over robots
  int robots_blocked = 0;
  std::vector<RobotResult> robots;
  std::vector<TrajectorySample> trajectory;  ///< empty unless RunOptions::record_trajectory
                                             ///< (every record_every_ticks-th tick)
};

/// Receives each trajectory sample as the run produces it (RunOptions::on_sample).
using SampleSink = std::function<void(const TrajectorySample&)>;

/// Options of one run that are not part of the scenario.
struct RunOptions {
  bool record_trajectory = true;  ///< keep the samples in SeedResult::trajectory
  /// Record only every k-th control tick (tick % k == 0), plus each robot's last row (the
  /// final tick, whatever its number): 1 records every tick. Applies to SeedResult::trajectory
  /// and to on_sample alike, so a subsampled trajectory is never held in full (issue #21).
  /// Must be >= 1.
  long long record_every_ticks = 1;
  /// When set, every sample goes here instead (and SeedResult::trajectory stays empty): vpfsim
  /// streams a long seed's trajectory to disk rather than holding it for the whole seed.
  SampleSink on_sample;
  /// When set, sees (and may drive) robot controller_tap_robot's controller every tick
  /// (vpf/sim/controller_tap.hpp; issue #24). Not owned; it outlives the run.
  ControllerTap* controller_tap = nullptr;
  int controller_tap_robot = -1;
  /// Threads inside the seed (issue #21): the sense and control phases of each control period
  /// and the radio's reception run on this many threads (1: the caller's only). The results
  /// are byte-identical for every value.
  int threads = 1;
};

/// A conservative estimate of the memory (address space) one seed of `scenario` needs, so that
/// a run that cannot fit is refused before it starts rather than killed by the OOM killer or
/// ended by bad_alloc in every worker (issue #16). Trajectories stream to disk and add nothing.
std::uint64_t estimate_seed_memory_bytes(const Scenario& scenario);

/// Runs one seed to its end. Throws only for programmer errors; robot failures are data.
SeedResult run_seed(const Scenario& scenario, std::uint64_t seed, const RunOptions& options = {});

/// The scenario in canonical TOML after overrides (for manifest.json and its hash).
std::string canonical_text(const Scenario& scenario);

/// The scenario's name and its default seed range [first, last).
std::string scenario_name(const Scenario& scenario);
std::pair<std::uint64_t, std::uint64_t> default_seeds(const Scenario& scenario);

}  // namespace vpf::sim
