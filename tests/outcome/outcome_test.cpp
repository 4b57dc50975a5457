// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Outcome regressions (issue #17): the README's "Does it work?" table as tests.
//
// Every cell of the table is a claim over seeds 0:100 of a shipped scenario with one
// controller. A run depends only on (scenario, seed, binary), so the claim also says what the
// first seeds must give: a cell of S/100 means that seeds 0, 1, 2 hold between S - 97 and S
// successes (3/3 for 100, 0/3 for 0, at least 2/3 for 99). The default suite checks that for
// every cell over seeds 0:3 (`Outcome.*`: 19 s of CPU for the 90 cells of vpf, its ablations
// and the six baselines, 10 s on 2 cores; the 120 s warehouse run below adds about 100 s on one
// core), plus zero collisions and the clearance floor below, and the ways the baselines fail
// that the README names. `OutcomeBars*` (ctest label `full`: full.outcome_bars) checks the
// 100-seed counts themselves; `vpfsim compare` over 0:100 of the whole table takes 5 to 6.5
// minutes on 2 cores.
//
// Tolerances:
// - success counts over 0:100: exact for the cells of 0 and of 100 (the striking claims), and
//   within kBarTolerance seeds for the others, whose borderline seeds may flip with another
//   libm or compiler (the golden tests' reason for tolerances, tests/golden);
// - clearance: every seed of every cell keeps kClearanceFloor. docs/compare.md's least
//   minimum over 100 seeds is 0.003 m (dish/vpf-reactive: the paper's law on a real robot's
//   drive and localisation, issue #19; vpf's least is 0.012 m); 2 mm leaves 1 mm for the
//   same libm effects (the collision check itself is exact);
// - medians the README quotes: +-kMedianTolerance (two control ticks).

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include <sys/wait.h>
#include <unistd.h>

namespace vpf::sim {
namespace {

constexpr double kClearanceFloor = 0.002;  // [m], see the top
constexpr int kBarTolerance = 2;           // seeds of 100, cells strictly between 0 and 100
constexpr double kMedianTolerance = 0.2;   // [s]
constexpr int kFastSeeds = 3;              // seeds 0:3 in the default suite

// One cell of the README's "Does it work?" table: successes of 100 seeds (0:100).
// The README also quotes some medians of the time of the successful seeds and the mean time a
// robot waited; NaN where it quotes none.
// The README's paragraph "How failures are counted" quotes, for some cells, the successes under
// method.md §5.3's stricter stuck rule (no robot still for 10 s in any mode); -1 where it
// quotes none.
struct Cell {
  const char* scenario;
  const char* controller;
  int successes;
  double median_s = std::nan("");
  double waiting_per_robot_s = std::nan("");
  int method_stuck_successes = -1;
};

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// ctest shows the cell, not its bytes
void PrintTo(const Cell& c, std::ostream* os) {
  *os << c.scenario << "/" << c.controller << " " << c.successes << "/100";
}

std::string name_of(const Cell& c) {
  std::string s = std::string(c.scenario) + "_" + c.controller;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

// The table, row by row (README.md, "Does it work?"; docs/compare.md has the details).
const std::vector<Cell>& readme_table() {
  static const std::vector<Cell> cells = {
      {"wall", "vpf", 100, 33.8},
      {"wall", "vpf-reactive", 100},
      {"wall", "vpf-paper", 0},
      {"wall", "vpf-kt0", 0},
      {"wall", "apf", 0},
      {"wall", "agv", 0},
      {"wall", "dwa", 1},
      {"wall", "vfh", 100, 30.6},
      {"wall", "amr", 100, 43.8},
      {"wall", "orca", 0},
      {"dish", "vpf", 100, 38.0},
      {"dish", "vpf-reactive", 100},
      {"dish", "vpf-paper", 0},
      {"dish", "vpf-kt0", 0},
      {"dish", "apf", 0},
      {"dish", "agv", 0},
      {"dish", "dwa", 0},
      {"dish", "vfh", 100, 31.9},
      {"dish", "amr", 100},
      {"dish", "orca", 0},
      {"u_trap", "vpf", 100, 53.3},
      {"u_trap", "vpf-reactive", 0},
      {"u_trap", "vpf-paper", 0},
      {"u_trap", "vpf-kt0", 0},
      {"u_trap", "apf", 0},
      {"u_trap", "agv", 0},
      {"u_trap", "dwa", 0},
      {"u_trap", "vfh", 0},
      {"u_trap", "amr", 100, 46.3},
      {"u_trap", "orca", 0},
      {"clutter", "vpf", 99, 28.7, kNan, 98},
      {"clutter", "vpf-reactive", 87},
      {"clutter", "vpf-paper", 74},
      {"clutter", "vpf-kt0", 58},
      {"clutter", "apf", 53},
      {"clutter", "agv", 6},
      {"clutter", "dwa", 65},
      {"clutter", "vfh", 91},
      {"clutter", "amr", 100, 42.2},
      {"clutter", "orca", 29},
      {"narrow_passage", "vpf", 100, 27.3, kNan, 90},
      {"narrow_passage", "vpf-reactive", 99},
      {"narrow_passage", "vpf-paper", 92},
      {"narrow_passage", "vpf-kt0", 99},
      {"narrow_passage", "apf", 98},
      {"narrow_passage", "agv", 0},
      {"narrow_passage", "dwa", 98},
      {"narrow_passage", "vfh", 4},
      {"narrow_passage", "amr", 98},
      {"narrow_passage", "orca", 100, 27.2},
      {"transfer_1", "vpf", 100, 21.4},
      {"transfer_1", "vpf-reactive", 100},
      {"transfer_1", "vpf-paper", 87},
      {"transfer_1", "vpf-kt0", 100},
      {"transfer_1", "apf", 51},
      {"transfer_1", "agv", 99, 21.6},
      {"transfer_1", "dwa", 99, 80.4},
      {"transfer_1", "vfh", 96},
      {"transfer_1", "amr", 99},
      {"transfer_1", "orca", 99, 40.4},
      {"transfer_2", "vpf", 100, 17.8},
      {"transfer_2", "vpf-reactive", 100},
      {"transfer_2", "vpf-paper", 95},
      {"transfer_2", "vpf-kt0", 100},
      {"transfer_2", "apf", 22},
      {"transfer_2", "agv", 95, 17.6},
      {"transfer_2", "dwa", 97},
      {"transfer_2", "vfh", 74},
      {"transfer_2", "amr", 97},
      {"transfer_2", "orca", 100, 31.2},
      {"transfer_3", "vpf", 100, 36.6, kNan, 76},
      {"transfer_3", "vpf-reactive", 100},
      {"transfer_3", "vpf-paper", 96},
      {"transfer_3", "vpf-kt0", 100},
      {"transfer_3", "apf", 65},
      {"transfer_3", "agv", 97, 16.9},
      {"transfer_3", "dwa", 100},
      {"transfer_3", "vfh", 52},
      {"transfer_3", "amr", 75},
      {"transfer_3", "orca", 99, 23.5},
      {"dynamic_obstacle", "vpf", 100, 17.7, 0.1},
      {"dynamic_obstacle", "vpf-reactive", 100},
      {"dynamic_obstacle", "vpf-paper", 98},
      {"dynamic_obstacle", "vpf-kt0", 100},
      {"dynamic_obstacle", "apf", 19},
      {"dynamic_obstacle", "agv", 97, 103.6, 45.9, 0},
      {"dynamic_obstacle", "dwa", 100, 67.6},
      {"dynamic_obstacle", "vfh", 99, 49.2},
      {"dynamic_obstacle", "amr", 100, 39.0},
      {"dynamic_obstacle", "orca", 100, 32.0},
      // the memory mode (README, "Memory mode"), not in docs/compare.md
      {"wall", "vpf-memory", 100, 27.6},
      {"dish", "vpf-memory", 100, 27.9},
      {"u_trap", "vpf-memory", 100, 27.8},
      {"clutter", "vpf-memory", 99},
      {"narrow_passage", "vpf-memory", 100, 27.3},
      {"transfer_1", "vpf-memory", 100},
      {"transfer_2", "vpf-memory", 100},
      {"transfer_3", "vpf-memory", 100},
      {"dynamic_obstacle", "vpf-memory", 100},
  };
  return cells;
}

// The ideal robot of the ablations (issue #19): the true pose, the simulator's labels and a
// drive that takes each command at once. The mechanism tests below name seeds measured on it.
const std::vector<std::pair<std::string, std::string>>& ideal_robot() {
  static const std::vector<std::pair<std::string, std::string>> o = {
      {"localisation.mode", "\"oracle\""},
      {"sensor.labels", "\"oracle\""},
      {"actuators.a_max", "0"},
      {"actuators.alpha_max", "0"},
      {"actuators.latency", "0"},
      {"leader_sensor.dropout", "0"}};
  return o;
}

// What the checks need of one seed; small enough to come back from a worker process as text.
struct Seed {
  std::uint64_t seed = 0;
  std::string outcome;
  double time_s = 0;
  int collisions = 0;
  double min_clearance_m = 0;
  int robots_blocked = 0;
  double waiting_time_s = 0;  // sum over robots
  int robots = 0;
  int still_10s = 0;  // 1: a robot stood still for 10 s while not done (method.md §5.3's stuck)
  int robots_succeeded = 0;
  int pallets_delivered = 0;
};

constexpr double kMethodStuckTime_s = 10.0;  // method.md §5.3

Seed summarize(const SeedResult& r) {
  Seed s;
  s.seed = r.seed;
  s.outcome = r.outcome;
  s.time_s = r.time_s;
  s.collisions = r.collisions;
  s.min_clearance_m = r.min_clearance_m;
  s.robots_blocked = r.robots_blocked;
  s.waiting_time_s = r.waiting_time_s;
  s.robots = static_cast<int>(r.robots.size());
  for (const RobotResult& b : r.robots) {
    s.still_10s = b.longest_still_s >= kMethodStuckTime_s - 1e-9 ? 1 : s.still_10s;
    s.robots_succeeded += b.outcome == "success" ? 1 : 0;
  }
  s.pallets_delivered = r.pallets_delivered;
  return s;
}

RunOptions no_trajectory() {
  RunOptions o;
  o.record_trajectory = false;
  return o;
}

// Runs seeds [first, last) of a scenario in `jobs` forked worker processes (the way vpfsim
// runs them: one address space per seed range, nothing shared) and returns them in seed order.
// A worker that dies leaves its seeds out: the caller's count check then fails.
std::vector<Seed> run_seeds(const Scenario& scenario, std::uint64_t first, std::uint64_t last,
                            int jobs) {
  std::vector<std::pair<pid_t, int>> workers;
  for (int j = 0; j < jobs; ++j) {
    int fd[2];
    if (::pipe(fd) != 0) {
      ADD_FAILURE() << "pipe failed";
      break;
    }
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(fd[0]);
      std::FILE* out = ::fdopen(fd[1], "w");
      for (std::uint64_t s = first + static_cast<std::uint64_t>(j); s < last;
           s += static_cast<std::uint64_t>(jobs)) {
        const Seed r = summarize(run_seed(scenario, s, no_trajectory()));
        std::fprintf(out, "%llu %s %.17g %d %.17g %d %.17g %d %d %d %d\n",
                     static_cast<unsigned long long>(r.seed), r.outcome.c_str(), r.time_s,
                     r.collisions, r.min_clearance_m, r.robots_blocked, r.waiting_time_s, r.robots,
                     r.still_10s, r.robots_succeeded, r.pallets_delivered);
      }
      std::fclose(out);
      ::_exit(0);
    }
    ::close(fd[1]);
    workers.emplace_back(pid, fd[0]);
  }
  std::vector<Seed> all;
  for (const auto& [pid, fd] : workers) {
    std::string text;
    char buf[4096];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) {
      text.append(buf, static_cast<std::size_t>(n));
    }
    ::close(fd);
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "worker " << pid << " died";
    std::istringstream in(text);
    unsigned long long seed = 0;
    Seed s;
    while (in >> seed >> s.outcome >> s.time_s >> s.collisions >> s.min_clearance_m >>
           s.robots_blocked >> s.waiting_time_s >> s.robots >> s.still_10s >> s.robots_succeeded >>
           s.pallets_delivered) {
      s.seed = seed;
      all.push_back(s);
    }
  }
  std::sort(all.begin(), all.end(), [](const Seed& a, const Seed& b) {
    return a.seed < b.seed;
  });
  return all;
}

int jobs() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// robots of one seed whose outcome is `outcome`
double robots_ending(const SeedResult& r, const char* outcome) {
  return static_cast<double>(
      std::count_if(r.robots.begin(), r.robots.end(), [outcome](const RobotResult& b) {
        return b.outcome == outcome;
      }));
}

int successes(const std::vector<Seed>& seeds) {
  return static_cast<int>(std::count_if(seeds.begin(), seeds.end(), [](const Seed& s) {
    return s.outcome == "success";
  }));
}

// successes under method.md §5.3's stuck rule: also no robot still for 10 s
int method_stuck_successes(const std::vector<Seed>& seeds) {
  return static_cast<int>(std::count_if(seeds.begin(), seeds.end(), [](const Seed& s) {
    return s.outcome == "success" && s.still_10s == 0;
  }));
}

// zero collisions and the clearance floor, seed by seed
::testing::AssertionResult safe(const std::vector<Seed>& seeds) {
  for (const Seed& s : seeds) {
    if (s.collisions != 0 || !(s.min_clearance_m >= kClearanceFloor)) {
      return ::testing::AssertionFailure()
             << "seed " << s.seed << ": " << s.collisions << " collisions, min clearance "
             << s.min_clearance_m << " m (floor " << kClearanceFloor << " m)";
    }
  }
  return ::testing::AssertionSuccess();
}

std::string outcomes(const std::vector<Seed>& seeds) {
  std::string o;
  for (const Seed& s : seeds) {
    o += " " + std::to_string(s.seed) + ":" + s.outcome;
  }
  return o;
}

// median as compare computes it: linear interpolation between order statistics
double median_success_time(const std::vector<Seed>& seeds) {
  std::vector<double> t;
  for (const Seed& s : seeds) {
    if (s.outcome == "success") {
      t.push_back(s.time_s);
    }
  }
  if (t.empty()) {
    return std::nan("");
  }
  std::sort(t.begin(), t.end());
  const double pos = 0.5 * static_cast<double>(t.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, t.size() - 1);
  return t[lo] + (pos - static_cast<double>(lo)) * (t[hi] - t[lo]);
}

// ---- the default suite: every cell over seeds 0:3 ----

class Outcome : public ::testing::TestWithParam<Cell> {};

std::vector<Seed> first_seeds(const Scenario& s) {
  std::vector<Seed> seeds;
  for (int k = 0; k < kFastSeeds; ++k) {
    seeds.push_back(summarize(run_seed(s, static_cast<std::uint64_t>(k), no_trajectory())));
  }
  return seeds;
}

// The first 3 of a table's 100 seeds fail at most 100 - S times and succeed at most S times:
// do `n` of them agree with S of 100?
::testing::AssertionResult agrees(int n, int of_100, const std::vector<Seed>& seeds) {
  if (n >= std::max(0, of_100 - (100 - kFastSeeds)) && n <= std::min(kFastSeeds, of_100)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << n << " of the first " << kFastSeeds << " seeds cannot be part of " << of_100
         << "/100:" << outcomes(seeds);
}

TEST_P(Outcome, FirstSeedsAgreeWithTheReadmeTable) {
  const Cell& c = GetParam();
  const std::vector<Seed> seeds = first_seeds(load_scenario(c.scenario, {}, c.controller));
  EXPECT_TRUE(agrees(successes(seeds), c.successes, seeds));
  if (c.method_stuck_successes >= 0) {
    EXPECT_TRUE(agrees(method_stuck_successes(seeds), c.method_stuck_successes, seeds));
  }
  EXPECT_TRUE(safe(seeds));
}

INSTANTIATE_TEST_SUITE_P(ReadmeTable, Outcome, ::testing::ValuesIn(readme_table()),
                         [](const ::testing::TestParamInfo<Cell>& i) {
                           return name_of(i.param);
                         });

// How the baselines fail, as the README says: in front of the wall, not somewhere else.
// The robot's last pose says where it ended (the trajectory's last sample).
struct End {
  std::string outcome;
  double x_m = 0, y_m = 0;
  double span_last_10s_m = 0;  // largest distance from the final position over the last 10 s
};

End run_single(const char* scenario, const char* controller, std::uint64_t seed) {
  const SeedResult r = run_seed(load_scenario(scenario, {}, controller), seed);
  End e;
  e.outcome = r.robots.at(0).outcome;
  const TrajectorySample& last = r.trajectory.back();
  e.x_m = last.x_m;
  e.y_m = last.y_m;
  for (const TrajectorySample& p : r.trajectory) {
    if (p.time_s >= last.time_s - 10) {
      e.span_last_10s_m = std::max(e.span_last_10s_m, std::hypot(p.x_m - e.x_m, p.y_m - e.y_m));
    }
  }
  return e;
}

// wall: the wall is x = 6, y in [-2, 2]; a body of radius 0.25 ends before x = 5.75
TEST(OutcomeHow, WithoutTheVortexTheRobotStallsInFrontOfTheWall) {
  for (const char* c : {"vpf-paper", "vpf-kt0", "apf"}) {
    const End e = run_single("wall", c, 0);
    EXPECT_NE(e.outcome, "success") << c;
    EXPECT_LT(e.x_m, 5.75) << c;
    EXPECT_GT(e.x_m, 4.0) << c << ": it drove up to the wall";
    EXPECT_LT(std::abs(e.y_m), 2.0) << c << ": it did not get round the end";
    // the VP ablations stand (the stuck rule: within 0.05 m of one point for 20 s); the APF
    // stands (71 of 100 seeds, seed 0 among them) or trembles in front of the wall (the laser
    // noise on a steep 1/c^2 repulsion, within half a metre), so that the stuck rule does not
    // fire and compare calls it a timeout (29 of 100)
    const bool apf = std::string(c) == "apf";
    EXPECT_LT(e.span_last_10s_m, apf ? 0.5 : 0.1) << c << ": it stalls";
    if (apf) {
      EXPECT_TRUE(e.outcome == "stuck" || e.outcome == "timeout") << e.outcome;
    } else {
      EXPECT_EQ(e.outcome, "stuck") << c;
    }
  }
}

// u_trap: the reactive law keeps moving inside the U (x in [3, 6], |y| < 1.5) until t_max, and
// so does VFH+, which has no trap escape either (seed 0: within x 4.41..4.82, |y| < 0.22 from
// 30 s on, 0.35 m of movement in the last 10 s)
TEST(OutcomeHow, ReactiveLawLoopsInsideTheDeepU) {
  for (const char* c : {"vpf-reactive", "vfh"}) {
    const End e = run_single("u_trap", c, 0);
    EXPECT_EQ(e.outcome, "timeout") << c;
    EXPECT_GT(e.x_m, 3.0) << c;
    EXPECT_LT(e.x_m, 6.0) << c;
    EXPECT_LT(std::abs(e.y_m), 1.5) << c;
    EXPECT_GT(e.span_last_10s_m, 0.1) << c << ": a limit cycle moves; a stall would be stuck";
  }
}

// wall: DWA (the paper's weights, heading first) drives up to the wall and along it a little
// way, turns away when a return comes within its margin ahead (the recovery of
// detail/dwa.hpp), and its heading term turns it back: it wanders in front of the wall until
// t_max and never gets round an end (seed 0: x within 4.89..5.67 and y within -1.35..0.65 from
// 60 s on; the wall spans |y| <= 2 at x = 6)
TEST(OutcomeHow, DwaWandersInFrontOfTheWall) {
  const End e = run_single("wall", "dwa", 0);
  EXPECT_EQ(e.outcome, "timeout");
  EXPECT_LT(e.x_m, 5.75) << "never past the wall";
  EXPECT_LT(std::abs(e.y_m), 2.0) << "never round an end";
  EXPECT_GT(e.span_last_10s_m, 0.05) << "it moves";
}

// dynamic_obstacle: vpf drives round the station that appears on the trace (17 s median);
// the AGV waits in front of it until it is removed at 90 s (blocked in every run)
TEST(OutcomeHow, FormationsDriveRoundTheAppearingStationAgvsWaitForIt) {
  const Scenario vp = load_scenario("dynamic_obstacle", {}, "vpf");
  const Scenario agv = load_scenario("dynamic_obstacle", {}, "agv");
  for (std::uint64_t seed = 0; seed < kFastSeeds; ++seed) {
    const Seed v = summarize(run_seed(vp, seed, no_trajectory()));
    EXPECT_EQ(v.outcome, "success");
    EXPECT_LT(v.time_s, 25.0) << "seed " << seed;
    EXPECT_EQ(v.robots_blocked, 0) << "seed " << seed;
    const Seed a = summarize(run_seed(agv, seed, no_trajectory()));
    EXPECT_EQ(a.outcome, "success");
    EXPECT_GT(a.time_s, 90.0) << "seed " << seed;
    EXPECT_GE(a.robots_blocked, 1) << "seed " << seed;
  }
}

// README, "How failures are counted": §4.5 parks a follower (a success) that stood still for
// 10 s near its slot behind its delivered leader, which §5.3's 10 s rule calls stuck. In
// transfer_3 seed 4 the right-wing follower R1 stops near its slot behind the delivered leader
// and parks so: it succeeds, still for exactly park_time.
TEST(OutcomeHow, AParkedFollowerIsStillForTenSecondsWhichSection53CallsStuck) {
  const SeedResult r = run_seed(load_scenario("transfer_3"), 4, no_trajectory());
  ASSERT_EQ(r.outcome, "success");
  const RobotResult& f = r.robots.at(1);
  ASSERT_EQ(f.name, "R1");
  EXPECT_EQ(f.outcome, "success");
  EXPECT_NEAR(f.longest_still_s, kMethodStuckTime_s, 1e-6);
}

// The blocking rule of src/run/run.cpp: wedge followers held still side by side at the 1 m gap
// fall in one behind the other. With the default vpf controller slot seeking hides it
// (narrow_passage 100/100 either way), but under the paper's reactive law the rule is what
// gets them through: switched off (mutation blocking_rule_off), vpf-reactive delivered 96/100,
// stuck on seeds 8, 12, 60 and 93 (and vpf-paper 88/100 against 99). Seeds 8 and 12 are the
// first two of those.
TEST(OutcomeHow, JammedWedgeFollowersFallInBehindEachOtherAtTheGap) {
  const Scenario s = load_scenario("narrow_passage", ideal_robot(), "vpf-reactive");
  for (const std::uint64_t seed : {8u, 12u}) {
    const Seed r = summarize(run_seed(s, seed, no_trajectory()));
    EXPECT_EQ(r.outcome, "success") << "seed " << seed;
    EXPECT_EQ(r.collisions, 0) << "seed " << seed;
  }
}

// The other-cluster push of the escape (controller.hpp, circulation): while following one
// cluster, closer ones on the other side push the robot off. Switched off (mutation
// other_cluster_push_off), clutter under vpf fell from 99 to 97/100: seeds 6, 7 and 28 timed
// out. Seeds 7 and 28 are delivered with it well before t_max (89 s and 99 s; seed 6 only at
// 239 s, too close to t_max to tell).
TEST(OutcomeHow, CirculationPushedOffTheOtherSideGetsOutOfTheClutter) {
  const Scenario s = load_scenario("clutter", ideal_robot(), "vpf");
  for (const std::uint64_t seed : {7u, 28u}) {
    const Seed r = summarize(run_seed(s, seed, no_trajectory()));
    EXPECT_EQ(r.outcome, "success") << "seed " << seed;
    EXPECT_EQ(r.collisions, 0) << "seed " << seed;
  }
}

// Sliding along contact (docs/method-extensions.md §5.4) leaves an escape's static geometry to
// the boundary following. Clutter seed 76 is where it matters: slid along the boxes, the escape
// ran into gaps narrower than the robot twice, stood in them for 30 and 35 s until the stall
// rule turned it back, and timed out at 240 s; sliding only outside escapes it delivers at 208 s.
// (The slide is the default: slide_clearance 0.1 m.)
TEST(OutcomeHow, AnEscapeDoesNotSlideIntoAGapNarrowerThanTheRobot) {
  const Seed r = summarize(run_seed(load_scenario("clutter", {}, "vpf"), 76, no_trajectory()));
  EXPECT_EQ(r.outcome, "success");
  EXPECT_LT(r.time_s, 225);
  EXPECT_EQ(r.collisions, 0);
}

// warehouse_1000, seed 0, cut at t_max = 120 s: the README's numbers (791 of 1,000 on seed 0
// at 900 s) take minutes (OutcomeBarsScale below); 120 s take under two minutes
// on one core, too short for deliveries (the first comes after 80 s) but long enough for the
// four flows to leave the docks and meet. Measured on the robot as it is (issue #19; with the
// slide, the arc and the traffic exit, the defaults since 2026-12-25): 36,676 m driven by the
// 1,000 robots (0.31 m/s each on average against v_max 0.4), no collision, clearance 0.024 m,
// nobody stuck, one delivery (36,595 m and 0.044 m before those defaults; 37,579 m on the ideal
// robot, before issue #19). A jam at the docks or where the flows first meet shows as robots
// that stand; the bound allows a quarter less driving than measured.
constexpr double kWarehouseShortPathM = 36676;

TEST(OutcomeScale, WarehouseFlowsLeaveTheDocksWithoutCollisions) {
  const Scenario s = load_scenario("warehouse_1000", {{"termination.t_max", "120"}});
  const SeedResult r = run_seed(s, 0, no_trajectory());
  ASSERT_EQ(r.robots.size(), 1000u);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance_m, kClearanceFloor);
  EXPECT_GE(r.path_length_m, 0.75 * kWarehouseShortPathM);
  for (const RobotResult& b : r.robots) {
    ASSERT_NE(b.outcome, "stuck") << b.name;
    ASSERT_NE(b.outcome, "collision") << b.name;
  }
}

// The same 120 s under the island sign rule in place of the scenario's "ccw"
// (docs/method-extensions.md §1.7, `--set 'controller.vortex_sign="island"'`): 36,749 m, no
// collision, clearance 0.053 m, nobody stuck, one delivery. The bounds are a quarter either way.
constexpr double kWarehouseShortPathIslandM = 36749;

TEST(OutcomeScale, WarehouseFlowsLeaveTheDocksUnderTheIslandRule) {
  const Scenario s = load_scenario(
      "warehouse_1000", {{"termination.t_max", "120"}, {"controller.vortex_sign", "\"island\""}});
  const SeedResult r = run_seed(s, 0, no_trajectory());
  ASSERT_EQ(r.robots.size(), 1000u);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance_m, kClearanceFloor);
  EXPECT_GE(r.path_length_m, 0.75 * kWarehouseShortPathIslandM);
  EXPECT_LE(r.path_length_m, 1.25 * kWarehouseShortPathIslandM);
  for (const RobotResult& b : r.robots) {
    ASSERT_NE(b.outcome, "stuck") << b.name;
    ASSERT_NE(b.outcome, "collision") << b.name;
  }
}

// data/scenarios/README.md, "Shipped scenarios" (issue #22): the floor-plan scenarios with the
// default parameters. plant_map (a traced map_server map, a column and two robots) and
// svg_plan (an SVG plan) deliver 100/100 over seeds 0:100 with zero collisions
// (OutcomeBarsMap below); the default suite checks the first seeds.
const char* const kMapScenarios[] = {"plant_map", "svg_plan"};

TEST(OutcomeMap, FloorPlanScenariosDeliverTheFirstSeedsSafely) {
  for (const char* name : kMapScenarios) {
    const std::vector<Seed> seeds = run_seeds(load_scenario(name), 0, kFastSeeds, jobs());
    ASSERT_EQ(seeds.size(), static_cast<std::size_t>(kFastSeeds)) << name;
    EXPECT_EQ(successes(seeds), kFastSeeds) << name << ": " << outcomes(seeds);
    EXPECT_TRUE(safe(seeds)) << name;
  }
}

// ---- `full`: the 100-seed bars ----

class OutcomeBars : public ::testing::TestWithParam<Cell> {};

TEST_P(OutcomeBars, HundredSeedsGiveTheReadmeCount) {
  const Cell& c = GetParam();
  const std::vector<Seed> seeds =
      run_seeds(load_scenario(c.scenario, {}, c.controller), 0, 100, jobs());
  ASSERT_EQ(seeds.size(), 100u);
  const int n = successes(seeds);
  if (c.successes == 0 || c.successes == 100) {
    EXPECT_EQ(n, c.successes) << outcomes(seeds);
  } else {
    EXPECT_NEAR(n, c.successes, kBarTolerance) << outcomes(seeds);
  }
  if (c.method_stuck_successes == 0) {
    EXPECT_EQ(method_stuck_successes(seeds), 0);
  } else if (c.method_stuck_successes > 0) {
    EXPECT_NEAR(method_stuck_successes(seeds), c.method_stuck_successes, kBarTolerance);
  }
  EXPECT_TRUE(safe(seeds));
  if (!std::isnan(c.median_s)) {
    // the README rounds 16.9 to "17 s" and 103.2 to "103 s": half a second on those
    const double rounding = c.median_s == std::round(c.median_s) ? 0.5 : 0.05;
    EXPECT_NEAR(median_success_time(seeds), c.median_s, rounding + kMedianTolerance);
  }
  if (!std::isnan(c.waiting_per_robot_s)) {
    double wait = 0;
    int robots = 0;
    for (const Seed& s : seeds) {
      wait += s.waiting_time_s;
      robots += s.robots;
    }
    EXPECT_NEAR(wait / robots, c.waiting_per_robot_s, 0.05 + kMedianTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(ReadmeTable, OutcomeBars, ::testing::ValuesIn(readme_table()),
                         [](const ::testing::TestParamInfo<Cell>& i) {
                           return name_of(i.param);
                         });

TEST(OutcomeBarsMap, FloorPlanScenariosDeliverAHundredSeeds) {
  for (const char* name : kMapScenarios) {
    const std::vector<Seed> seeds = run_seeds(load_scenario(name), 0, 100, jobs());
    ASSERT_EQ(seeds.size(), 100u) << name;
    EXPECT_EQ(successes(seeds), 100) << name << ": " << outcomes(seeds);
    EXPECT_TRUE(safe(seeds)) << name;
  }
}

// README, "Does it work?": the escape was tuned on clutter seeds 0:100; on seeds it was not
// tuned on it still fails about 2-3 % of the time (100:300: 195/200, 300:600: 291/300, the
// robot as it is by default; 198 and 293 before the slide became the default) with zero
// collisions. One collision in 300:600 is what the creep
// after a stall removed (commit 9efcc73, docs/method-extensions.md).
TEST(OutcomeBarsClutter, SeedsTheEscapeWasNotTunedOn) {
  const Scenario s = load_scenario("clutter", {}, "vpf");
  const std::vector<Seed> a = run_seeds(s, 100, 300, jobs());
  ASSERT_EQ(a.size(), 200u);
  EXPECT_NEAR(successes(a), 195, kBarTolerance) << outcomes(a);
  EXPECT_TRUE(safe(a));
  const std::vector<Seed> b = run_seeds(s, 300, 600, jobs());
  ASSERT_EQ(b.size(), 300u);
  EXPECT_NEAR(successes(b), 291, kBarTolerance) << outcomes(b);
  EXPECT_TRUE(safe(b));
}

// README, "Unseen layouts" (issue #20): vpf with the defaults on seeds 1000:1100 of each
// procedural family, seeds no rule was shaped on. Far below the 98/100: this is where
// the method still fails. The first seeds in the default suite, the bars under `full`.
struct FamilyCell {
  const char* scenario;
  const char* controller;
  int successes;  // of seeds 1000:1100
  // the README's "how it fails": seeds ending circulation_failed, stuck and timeout (-1: not
  // quoted), and the share of all robots that delivered [%] (NaN: not quoted)
  int circulation_failed = -1;
  int stuck = -1;
  int timeouts = -1;
  double robots_delivered_pct = std::nan("");
};

void PrintTo(const FamilyCell& c, std::ostream* os) {
  *os << c.scenario << "/" << c.controller << " " << c.successes << "/100 (seeds 1000:1100)";
}

std::string family_name(const ::testing::TestParamInfo<FamilyCell>& i) {
  std::string s = std::string(i.param.scenario) + "_" + i.param.controller;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

const std::vector<FamilyCell>& family_table() {
  static const std::vector<FamilyCell> cells = {
      {"rooms", "vpf", 72, 21, 0, 7},
      {"rooms", "vpf-reactive", 22},
      {"rooms", "dwa", 6},
      {"rooms", "vfh", 44},
      {"rooms", "orca", 1},
      {"rooms", "amr", 100},
      {"maze", "vpf", 89, 9, 0, 2},
      {"maze", "vpf-reactive", 33},
      {"maze", "dwa", 10},
      {"maze", "vfh", 25},
      {"maze", "orca", 10},
      {"maze", "amr", 100},
      {"corridor_traffic", "vpf", 45, 14, 2, 39, 80.4},
      {"corridor_traffic", "vpf-reactive", 20, -1, -1, -1, 74.1},
      {"dead_ends", "vpf", 96, 0, 0, 4},
      {"dead_ends", "vpf-reactive", 10},
      {"dead_ends", "dwa", 3},
      {"dead_ends", "vfh", 56},
      {"dead_ends", "orca", 0},
      {"dead_ends", "amr", 100},
      {"rooms_formation", "vpf", 49, 25, 13, 13},
      {"rooms_formation", "vpf-reactive", 51},
      {"maze_formation", "vpf", 63, 14, 6, 17},
      {"maze_formation", "vpf-reactive", 53},
      {"rooms", "vpf-memory", 97, 3, 0, 0},
      {"maze", "vpf-memory", 96, 2, 0, 2},
      {"corridor_traffic", "vpf-memory", 44, 6, 3, 47, 77.1},
      {"dead_ends", "vpf-memory", 94, 0, 0, 6},
      {"rooms_formation", "vpf-memory", 62, 3, 18, 17},
      {"maze_formation", "vpf-memory", 73, 6, 9, 12},
      {"people", "vpf", 100},
      {"people", "vpf-memory", 100},
      {"people", "vpf-reactive", 100},
      {"people", "dwa", 100},
      {"people", "vfh", 100},
      {"people", "orca", 100},
      {"people", "amr", 100},
  };
  return cells;
}

constexpr std::uint64_t kFamilySeeds = 1000;  // the families' reported seeds start here

class OutcomeFamilies : public ::testing::TestWithParam<FamilyCell> {};

TEST_P(OutcomeFamilies, FirstSeedsAgreeWithTheFamiliesTable) {
  const FamilyCell& c = GetParam();
  const std::vector<Seed> seeds = run_seeds(load_scenario(c.scenario, {}, c.controller),
                                            kFamilySeeds, kFamilySeeds + kFastSeeds, 1);
  ASSERT_EQ(seeds.size(), static_cast<std::size_t>(kFastSeeds));
  EXPECT_TRUE(agrees(successes(seeds), c.successes, seeds));
  EXPECT_TRUE(safe(seeds));
}

INSTANTIATE_TEST_SUITE_P(FamiliesTable, OutcomeFamilies, ::testing::ValuesIn(family_table()),
                         family_name);

class OutcomeBarsFamilies : public ::testing::TestWithParam<FamilyCell> {};

TEST_P(OutcomeBarsFamilies, HundredUnseenSeedsGiveTheFamiliesTableCount) {
  const FamilyCell& c = GetParam();
  const std::vector<Seed> seeds = run_seeds(load_scenario(c.scenario, {}, c.controller),
                                            kFamilySeeds, kFamilySeeds + 100, jobs());
  ASSERT_EQ(seeds.size(), 100u);
  EXPECT_NEAR(successes(seeds), c.successes, kBarTolerance) << outcomes(seeds);
  EXPECT_TRUE(safe(seeds));
  const auto ending = [&seeds](const char* outcome) {
    return static_cast<int>(std::count_if(seeds.begin(), seeds.end(), [outcome](const Seed& s) {
      return s.outcome == outcome;
    }));
  };
  if (c.circulation_failed >= 0) {
    EXPECT_NEAR(ending("circulation_failed"), c.circulation_failed, kBarTolerance);
    EXPECT_NEAR(ending("stuck"), c.stuck, kBarTolerance);
    EXPECT_NEAR(ending("timeout"), c.timeouts, kBarTolerance);
  }
  if (!std::isnan(c.robots_delivered_pct)) {
    int robots = 0;
    int delivered = 0;
    for (const Seed& s : seeds) {
      robots += s.robots;
      delivered += s.robots_succeeded;
    }
    EXPECT_NEAR(100.0 * delivered / robots, c.robots_delivered_pct, 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(FamiliesTable, OutcomeBarsFamilies, ::testing::ValuesIn(family_table()),
                         family_name);

// README, "Unseen layouts": the hall family (issue #20), vpf with the defaults on seeds
// 1000:1005, seeds nothing was shaped on. `hall`: one pallet a robot within 900 s; `hall_loop`:
// the same halls as a continuous mission of 1,200 s (deliveries). The tolerances, 1 % of the
// robots and of the pallets, are for another libm: a hall of 1,000 robots is chaotic.
struct HallSeed {
  std::uint64_t seed;
  int robots;
  int succeeded;  // robots that delivered (hall_loop: and were still working at the end)
  int pallets;    // pallets delivered
};

constexpr HallSeed kHallSeeds[] = {{1000, 176, 173, 173},
                                   {1001, 861, 853, 853},
                                   {1002, 654, 624, 624},
                                   {1003, 806, 801, 801},
                                   {1004, 975, 864, 864}};
constexpr HallSeed kHallLoopSeeds[] = {{1000, 176, 165, 852},
                                       {1001, 861, 841, 3465},
                                       {1002, 654, 650, 1097},
                                       {1003, 806, 800, 1322},
                                       {1004, 975, 970, 1404}};
// The same halls under the memory mode (README, "Memory mode"): vpf-memory, measured with the
// slide, the arc and the traffic exit off (before they became the defaults; not measured again
// with them yet), the defaults else.
constexpr HallSeed kHallMemorySeeds[] = {{1000, 176, 175, 175},
                                         {1001, 861, 859, 859},
                                         {1002, 654, 639, 639},
                                         {1003, 806, 797, 797},
                                         {1004, 975, 885, 885}};
// hall_loop seed 1000 cut at 300 s: the fast suite's prefix of the same run
constexpr HallSeed kHallLoopPrefix = {1000, 176, 175, 204};

void expect_hall(const Seed& got, const HallSeed& want) {
  SCOPED_TRACE(want.seed);
  EXPECT_EQ(got.robots, want.robots);
  EXPECT_NEAR(got.robots_succeeded, want.succeeded, std::max(2.0, 0.01 * want.robots));
  EXPECT_NEAR(got.pallets_delivered, want.pallets, std::max(2.0, 0.01 * want.pallets));
  EXPECT_EQ(got.collisions, 0);
  EXPECT_GE(got.min_clearance_m, kClearanceFloor);
}

TEST(OutcomeHall, TheSmallestReportedHallDeliversWhatTheReadmeSays) {
  const HallSeed& h = kHallSeeds[0];
  const std::vector<Seed> seeds = run_seeds(load_scenario("hall"), h.seed, h.seed + 1, 1);
  ASSERT_EQ(seeds.size(), 1u);
  expect_hall(seeds[0], h);
}

// the slide, the arc and the traffic exit off: the controller defaults before 2026-12-25
const std::vector<std::pair<std::string, std::string>>& former_defaults() {
  static const std::vector<std::pair<std::string, std::string>> o = {
      {"controller.slide_clearance", "0"},
      {"controller.safety_arc", "false"},
      {"controller.traffic_exit_time", "0"}};
  return o;
}

TEST(OutcomeHall, TheSmallestReportedHallDeliversWhatTheReadmeSaysUnderTheMemoryMode) {
  const HallSeed& h = kHallMemorySeeds[0];
  const std::vector<Seed> seeds =
      run_seeds(load_scenario("hall", former_defaults(), "vpf-memory"), h.seed, h.seed + 1, 1);
  ASSERT_EQ(seeds.size(), 1u);
  expect_hall(seeds[0], h);
}

TEST(OutcomeHall, TheSmallestReportedLoopDeliversWhatTheReadmeSaysInItsFirstFiveMinutes) {
  const std::vector<Seed> seeds =
      run_seeds(load_scenario("hall_loop", {{"termination.t_max", "300"}}), kHallLoopPrefix.seed,
                kHallLoopPrefix.seed + 1, 1);
  ASSERT_EQ(seeds.size(), 1u);
  expect_hall(seeds[0], kHallLoopPrefix);
  // a loop runs its whole duration, and a robot still working that delivered succeeded
  EXPECT_EQ(seeds[0].time_s, 300);
  EXPECT_GT(seeds[0].pallets_delivered, seeds[0].robots);
}

// the five report seeds of `scenario`, each against its row of `want`
void expect_halls(const Scenario& scenario, const HallSeed (&want)[5]) {
  const std::vector<Seed> seeds = run_seeds(scenario, want[0].seed, want[4].seed + 1, jobs());
  ASSERT_EQ(seeds.size(), std::size(want));
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    expect_hall(seeds[k], want[k]);
  }
}

TEST(OutcomeBarsHall, FiveUnseenHallsDeliverWhatTheReadmeSays) {
  expect_halls(load_scenario("hall"), kHallSeeds);
}

TEST(OutcomeBarsHall, FiveUnseenLoopsDeliverWhatTheReadmeSays) {
  const std::vector<Seed> seeds = run_seeds(load_scenario("hall_loop"), 1000, 1005, jobs());
  ASSERT_EQ(seeds.size(), std::size(kHallLoopSeeds));
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    expect_hall(seeds[k], kHallLoopSeeds[k]);
    EXPECT_EQ(seeds[k].time_s, 1200);
  }
}

TEST(OutcomeBarsHallMemory, FiveUnseenHallsDeliverWhatTheReadmeSaysUnderTheMemoryMode) {
  expect_halls(load_scenario("hall", former_defaults(), "vpf-memory"), kHallMemorySeeds);
}

// README, "Scan labels", and data/scenarios/README.md (`labels`): vpf with each of the scan
// labels over seeds 0:100, the rest of the robot as it is by default (issue #19).
// "neighbours" (its own classifier fed by the simulated radio) is the default and the README
// table's vpf column; "oracle" is the simulator's truth (an ablation); "none" is a plain laser
// and no radio: narrow_passage then collides (the braking of the safety layer takes a robot
// ahead for a wall), which the table reports, not a bar.
struct LabelCell {
  const char* scenario;
  const char* labels;
  int successes;   // of seeds 0:100, vpf
  int collisions;  // contacts over the 100 seeds
};

void PrintTo(const LabelCell& c, std::ostream* os) {
  *os << c.scenario << " labels=" << c.labels << " " << c.successes << "/100";
}

const std::vector<LabelCell>& label_table() {
  static const std::vector<LabelCell> cells = {
      {"wall", "none", 100, 0},
      {"wall", "neighbours", 100, 0},
      {"wall", "oracle", 100, 0},
      {"dish", "none", 100, 0},
      {"dish", "neighbours", 100, 0},
      {"dish", "oracle", 100, 0},
      {"u_trap", "none", 100, 0},
      {"u_trap", "neighbours", 100, 0},
      {"u_trap", "oracle", 100, 0},
      {"clutter", "none", 99, 0},
      {"clutter", "neighbours", 99, 0},
      {"clutter", "oracle", 99, 0},
      {"narrow_passage", "none", 95, 8},
      {"narrow_passage", "neighbours", 100, 0},
      {"narrow_passage", "oracle", 97, 0},
      {"transfer_1", "none", 100, 0},
      {"transfer_1", "neighbours", 100, 0},
      {"transfer_1", "oracle", 100, 0},
      {"transfer_2", "none", 100, 0},
      {"transfer_2", "neighbours", 100, 0},
      {"transfer_2", "oracle", 100, 0},
      {"transfer_3", "none", 100, 0},
      {"transfer_3", "neighbours", 100, 0},
      {"transfer_3", "oracle", 100, 0},
      {"dynamic_obstacle", "none", 100, 0},
      {"dynamic_obstacle", "neighbours", 100, 0},
      {"dynamic_obstacle", "oracle", 100, 0},
      {"plant_map", "none", 100, 0},
      {"plant_map", "neighbours", 100, 0},
      {"plant_map", "oracle", 98, 0},
      {"svg_plan", "none", 100, 0},
      {"svg_plan", "neighbours", 100, 0},
      {"svg_plan", "oracle", 100, 0},
  };
  return cells;
}

Scenario with_labels(const LabelCell& c) {
  return load_scenario(c.scenario, {{"sensor.labels", std::string("\"") + c.labels + "\""}}, "vpf");
}

std::string label_name(const ::testing::TestParamInfo<LabelCell>& i) {
  return std::string(i.param.scenario) + "_" + i.param.labels;
}

class OutcomeLabels : public ::testing::TestWithParam<LabelCell> {};

TEST_P(OutcomeLabels, FirstSeedsAgreeWithTheLabelsTable) {
  const LabelCell& c = GetParam();
  const std::vector<Seed> seeds = first_seeds(with_labels(c));
  EXPECT_TRUE(agrees(successes(seeds), c.successes, seeds));
  if (c.collisions == 0) {
    EXPECT_TRUE(safe(seeds));
  }
}

INSTANTIATE_TEST_SUITE_P(LabelsTable, OutcomeLabels, ::testing::ValuesIn(label_table()),
                         label_name);

class OutcomeBarsLabels : public ::testing::TestWithParam<LabelCell> {};

TEST_P(OutcomeBarsLabels, HundredSeedsGiveTheLabelsTableCount) {
  const LabelCell& c = GetParam();
  const std::vector<Seed> seeds = run_seeds(with_labels(c), 0, 100, jobs());
  ASSERT_EQ(seeds.size(), 100u);
  if (c.successes == 100) {
    EXPECT_EQ(successes(seeds), 100) << outcomes(seeds);
  } else {
    EXPECT_NEAR(successes(seeds), c.successes, kBarTolerance) << outcomes(seeds);
  }
  if (c.collisions == 0) {
    EXPECT_TRUE(safe(seeds));
  } else {
    int contacts = 0;
    for (const Seed& s : seeds) {
      contacts += s.collisions;
    }
    EXPECT_NEAR(contacts, c.collisions, 2 * kBarTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(LabelsTable, OutcomeBarsLabels, ::testing::ValuesIn(label_table()),
                         label_name);

// README.md, the sweep under "vpfsim" (docs/sweep_k_t.md): successes of seeds 0:50 against
// the vortex gain controller.k_t, for vpf and the reactive law without its trap escape.
struct SweepCell {
  const char* scenario;
  const char* controller;
  const char* k_t;
  int successes;  // of seeds 0:50
};

constexpr int kSweepSeeds = 50;

void PrintTo(const SweepCell& c, std::ostream* os) {
  *os << c.scenario << "/" << c.controller << " k_t=" << c.k_t << " " << c.successes << "/"
      << kSweepSeeds;
}

const std::vector<SweepCell>& sweep_table() {
  static const std::vector<SweepCell> cells = [] {
    const char* values[] = {"0", "0.05", "0.1", "0.2", "0.4", "0.8"};
    const int wall_vpf[] = {50, 50, 50, 50, 50, 50};
    const int wall_reactive[] = {0, 50, 50, 50, 50, 50};
    const int clutter_vpf[] = {49, 50, 48, 50, 49, 49};
    const int clutter_reactive[] = {31, 37, 39, 43, 46, 44};
    std::vector<SweepCell> v;
    for (int k = 0; k < 6; ++k) {
      v.push_back({"wall", "vpf", values[k], wall_vpf[k]});
      v.push_back({"wall", "vpf-reactive", values[k], wall_reactive[k]});
      v.push_back({"clutter", "vpf", values[k], clutter_vpf[k]});
      v.push_back({"clutter", "vpf-reactive", values[k], clutter_reactive[k]});
    }
    return v;
  }();
  return cells;
}

Scenario with_k_t(const SweepCell& c) {
  return load_scenario(c.scenario, {{"controller.k_t", c.k_t}}, c.controller);
}

std::string sweep_name(const ::testing::TestParamInfo<SweepCell>& i) {
  std::string s = std::string(i.param.scenario) + "_" + i.param.controller + "_kt_" + i.param.k_t;
  std::replace_if(
      s.begin(), s.end(),
      [](char ch) {
        return ch == '-' || ch == '.';
      },
      '_');
  return s;
}

class OutcomeSweep : public ::testing::TestWithParam<SweepCell> {};

TEST_P(OutcomeSweep, FirstSeedsAgreeWithTheSweepTable) {
  const SweepCell& c = GetParam();
  const std::vector<Seed> seeds = first_seeds(with_k_t(c));
  const int n = successes(seeds);
  // the first 3 of 50 seeds succeed at least S - 47 and at most S times
  EXPECT_GE(n, c.successes - (kSweepSeeds - kFastSeeds)) << outcomes(seeds);
  EXPECT_LE(n, std::min(kFastSeeds, c.successes)) << outcomes(seeds);
}

INSTANTIATE_TEST_SUITE_P(SweepTable, OutcomeSweep, ::testing::ValuesIn(sweep_table()), sweep_name);

class OutcomeBarsSweep : public ::testing::TestWithParam<SweepCell> {};

TEST_P(OutcomeBarsSweep, FiftySeedsGiveTheSweepTableCount) {
  const SweepCell& c = GetParam();
  const std::vector<Seed> seeds = run_seeds(with_k_t(c), 0, kSweepSeeds, jobs());
  ASSERT_EQ(seeds.size(), static_cast<std::size_t>(kSweepSeeds));
  if (c.successes == 0 || c.successes == kSweepSeeds) {
    EXPECT_EQ(successes(seeds), c.successes) << outcomes(seeds);
  } else {
    EXPECT_NEAR(successes(seeds), c.successes, kBarTolerance) << outcomes(seeds);
  }
}

INSTANTIATE_TEST_SUITE_P(SweepTable, OutcomeBarsSweep, ::testing::ValuesIn(sweep_table()),
                         sweep_name);

// data/scenarios/README.md, "Localisation and drive": vpf on the ideal robot of the ablation
// (the true pose, the simulator's labels, a drive that acts at once, a leader sensor that never
// misses) over seeds 0:100: what the robot model costs. Every cell is 100 but clutter, 99.
TEST(OutcomeBarsRobotModel, TheIdealRobotAblationGivesTheDocumentedCounts) {
  for (const char* sc : {"wall", "dish", "u_trap", "clutter", "narrow_passage", "transfer_1",
                         "transfer_2", "transfer_3", "dynamic_obstacle", "plant_map", "svg_plan"}) {
    const std::vector<Seed> seeds =
        run_seeds(load_scenario(sc, ideal_robot(), "vpf"), 0, 100, jobs());
    ASSERT_EQ(seeds.size(), 100u) << sc;
    const bool clutter = std::string(sc) == "clutter";
    EXPECT_NEAR(successes(seeds), clutter ? 99 : 100, clutter ? kBarTolerance : 0)
        << sc << outcomes(seeds);
    EXPECT_TRUE(safe(seeds)) << sc;
  }
}

// README, "At scale": seed 0 of warehouse_1000 delivers 972 of 1,000 within 900 s with zero
// collisions on the robot as it is (issue #19), 1 robot circulation_failed, 20 stuck
// (data/scenarios/README.md); about 8.5 minutes of one core. The tolerance, 1 % of the robots,
// is for another libm.
TEST(OutcomeBarsScale, WarehouseSeedZeroDeliversWhatTheReadmeSays) {
  const SeedResult r = run_seed(load_scenario("warehouse_1000"), 0, no_trajectory());
  ASSERT_EQ(r.robots.size(), 1000u);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GE(r.min_clearance_m, kClearanceFloor);
  EXPECT_NEAR(r.pallets_delivered, 972, 10);
  EXPECT_NEAR(robots_ending(r, "circulation_failed"), 1, 10);
  EXPECT_NEAR(robots_ending(r, "stuck"), 20, 10);
}

// data/scenarios/README.md, "warehouse_1000: what limits it" (issue #19): seed 0 with one part
// of the robot made ideal at a time, robots delivered of 1,000 and how many of the rest stand
// `stuck` (the knots in the field's centre) or time out of an escape, and the same with traffic
// never pausing trap detection. Each run is about 7 minutes of one core; two run at once. The
// tolerance is the one of the seed-0 bar above.
struct WarehouseAblation {
  const char* what;
  std::vector<std::pair<std::string, std::string>> set;
  int delivered;
  int stuck;
  int circulation_failed;
  int collisions = 0;
};

TEST(OutcomeBarsScaleAblations, WarehouseSeedZeroLosesWhatTheTableSaysToEachPartOfTheRobot) {
  const std::vector<WarehouseAblation> rows = {
      {"labels oracle", {{"sensor.labels", "\"oracle\""}}, 972, 7, 2},
      {"labels none", {{"sensor.labels", "\"none\""}}, 796, 2, 107},
      {"localisation oracle", {{"localisation.mode", "\"oracle\""}}, 960, 22, 2},
      {"ideal drive",
       {{"actuators.a_max", "0"}, {"actuators.alpha_max", "0"}, {"actuators.latency", "0"}},
       938,
       23,
       0},
      {"no latency", {{"actuators.latency", "0"}}, 986, 9, 1},
      {"no acceleration limits",
       {{"actuators.a_max", "0"}, {"actuators.alpha_max", "0"}},
       963,
       23,
       0},
      // not a part of the robot: traffic never pauses trap detection
      {"no traffic", {{"controller.traffic_clearance", "0.01"}}, 762, 4, 128}};
  std::vector<SeedResult> results(rows.size());
  const std::size_t at_once = 2;
  for (std::size_t first = 0; first < rows.size(); first += at_once) {
    std::vector<std::thread> runs;
    for (std::size_t i = first; i < std::min(rows.size(), first + at_once); ++i) {
      runs.emplace_back([&rows, &results, i] {
        results[i] = run_seed(load_scenario("warehouse_1000", rows[i].set), 0, no_trajectory());
      });
    }
    for (std::thread& t : runs) {
      t.join();
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SeedResult& r = results[i];
    EXPECT_EQ(r.collisions, rows[i].collisions) << rows[i].what;
    EXPECT_NEAR(r.pallets_delivered, rows[i].delivered, 10) << rows[i].what;
    EXPECT_NEAR(robots_ending(r, "stuck"), rows[i].stuck, 10) << rows[i].what;
    EXPECT_NEAR(robots_ending(r, "circulation_failed"), rows[i].circulation_failed, 10)
        << rows[i].what;
  }
}

// warehouse_1000's ten seeds with `--set` overrides, two seeds at a time (about 25 minutes on
// 2 cores)
std::array<SeedResult, 10> warehouse_ten_seeds(
    const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::array<SeedResult, 10> results;
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> runs;
  for (int w = 0; w < 2; ++w) {
    runs.emplace_back([&] {
      for (std::size_t i = next++; i < results.size(); i = next++) {
        results[i] = run_seed(load_scenario("warehouse_1000", overrides),
                              static_cast<std::uint64_t>(i), no_trajectory());
      }
    });
  }
  for (std::thread& t : runs) {
    t.join();
  }
  return results;
}

void expect_ten_seeds(const std::array<SeedResult, 10>& results,
                      const std::array<int, 10>& delivered) {
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].collisions, 0) << "seed " << i;
    EXPECT_NEAR(results[i].pallets_delivered, delivered[i], 10) << "seed " << i;
  }
}

// data/scenarios/README.md, "What each part of the robot costs" (issue #19): seed 0 understates
// what the labels are worth. With the simulator's labels the ten seeds deliver 9,517 of 10,000,
// each seed as below, against the radio's 9,293. The tolerance is the one of the seed-0 bar above.
TEST(OutcomeBarsScaleSeeds, WarehouseTenSeedsWithOracleLabelsDeliverWhatTheReadmeSays) {
  expect_ten_seeds(warehouse_ten_seeds({{"sensor.labels", "\"oracle\""}}),
                   {972, 953, 969, 927, 864, 984, 967, 974, 992, 915});
}

// README "At scale": the ten seeds with the defaults, on the robot as it is: 9,293 of 10,000,
// zero collisions, 10 robots circulation_failed (docs/method-extensions.md §4.6).
TEST(OutcomeBarsScaleSeedsDefault, WarehouseTenSeedsDeliverWhatTheReadmeSays) {
  const std::array<SeedResult, 10> results = warehouse_ten_seeds({});
  expect_ten_seeds(results, {972, 901, 996, 896, 867, 957, 900, 896, 934, 974});
  double circulation_failed = 0;
  for (const SeedResult& r : results) {
    circulation_failed += robots_ending(r, "circulation_failed");
  }
  EXPECT_NEAR(circulation_failed, 10, 10);
}

// README "At scale", docs/method-extensions.md §4.6: the same ten seeds with the traffic exit of
// an escape off (traffic_exit_time = 0, the default before it): 8,938 of 10,000, zero
// collisions; 309 robots circulation_failed.
TEST(OutcomeBarsScaleSeedsNoTrafficExit, WarehouseTenSeedsWithoutTheTrafficExitDeliverLess) {
  const std::array<SeedResult, 10> results =
      warehouse_ten_seeds({{"controller.traffic_exit_time", "0"}});
  expect_ten_seeds(results, {876, 850, 929, 897, 877, 938, 821, 942, 882, 926});
  double circulation_failed = 0;
  for (const SeedResult& r : results) {
    circulation_failed += robots_ending(r, "circulation_failed");
  }
  EXPECT_NEAR(circulation_failed, 309, 30);
}

// README "At scale", docs/method-extensions.md §1.7: the ten seeds with the island sign rule in
// place of the scenario's "ccw" traffic rule: 9,205 of 10,000, zero collisions.
TEST(OutcomeBarsScaleSeedsIsland, WarehouseTenSeedsUnderTheIslandRuleDeliverWhatTheReadmeSays) {
  expect_ten_seeds(warehouse_ten_seeds({{"controller.vortex_sign", "\"island\""}}),
                   {983, 894, 872, 860, 931, 910, 903, 969, 900, 983});
}

}  // namespace
}  // namespace vpf::sim
