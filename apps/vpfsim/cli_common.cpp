// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// What the subcommands share: run options, loading a scenario into a RunPlan, pictures.

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/csv.hpp>
#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/suggest.hpp>

#include "commands.hpp"
#include "deps.hpp"
#include "identity.hpp"
#include "seeds.hpp"
#include "slurm.hpp"

#include <sched.h>
#include <unistd.h>

#ifndef VPF_VERSION_STRING
#define VPF_VERSION_STRING "unknown"
#endif

namespace vpfsim::cli {

int fail(int code, const std::string& what) {
  std::fflush(stdout);
  std::cerr << "vpfsim: error: " << what << "\n";
  return code;
}

void add_run_args(CLI::App& app, RunArgs& a) {
  app.add_option("--scenario", a.scenario,
                 "Built-in scenario NAME (see `vpfsim list`) or PATH of a TOML scenario file")
      ->type_name("NAME|PATH");
  app.add_option("--seeds", a.seeds,
                 "Seeds to run: A:B is the half-open range A..B-1, also a single seed 7, a list "
                 "1,5,9, or a mixture such as 0:10,20 (default: the scenario's own range)")
      ->type_name("SPEC");
  app.add_option("--controller", a.controller,
                 "Controller of every robot: vpf (the method, with escape mode), vpf-reactive, "
                 "vpf-paper, vpf-kt0, apf, agv (every robot, followers too, drives its own "
                 "route and stops while anything is close ahead), dwa (dynamic window), vfh "
                 "(VFH+), amr (an A* path on the scenario's map, followed by dwa), orca "
                 "(reciprocal avoidance of the neighbours its radio heard), or vpf-memory (vpf "
                 "steering round what its own map of its scans has seen) (default: "
                 "each robot's from the scenario, normally vpf)")
      ->type_name("C");
  app.add_option("--set", a.sets,
                 "Override a scenario key, validated like the file: --set controller.k_t=0.3 "
                 "(repeatable; VALUE is a TOML value)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--no-trajectories", a.no_trajectories,
               "Do not write trajectories/ (summary.csv and robots.csv only; much faster I/O)");
  app.add_option("--trajectory-period", a.trajectory_period,
                 "Write the trajectory rows of every S seconds of simulated time only (S a whole "
                 "multiple of the scenario's run.control_period), and each robot's last row "
                 "(default: every control tick)")
      ->type_name("S");
  app.add_option("--compress", a.compress,
                 "zstd: write each trajectory as trajectories/seed_NNNNNN.csv.zst, one zstd frame "
                 "of the same bytes (level 1, deterministic); none (default): .csv")
      ->type_name("zstd|none");
}

std::vector<std::pair<std::string, std::string>> parse_sets(const std::vector<std::string>& sets) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) {
      throw vpfsim::UsageError("--set '" + s +
                               "': expected KEY=VALUE, e.g. --set controller.k_t=0.3");
    }
    out.emplace_back(std::string(vpfsim::trim(s.substr(0, eq))),
                     std::string(vpfsim::trim(s.substr(eq + 1))));
  }
  return out;
}

void check_controller(const std::string& c) {
  if (c.empty()) {
    return;
  }
  const auto names = vpf::sim::controller_names();
  std::string list;
  for (const auto& n : names) {
    if (n == c) {
      return;
    }
    list += (list.empty() ? "" : ", ") + n;
  }
  throw vpfsim::UsageError("--controller '" + c + "' is not one of: " + list +
                           vpf::sim::did_you_mean(c, names));
}

int default_jobs() {
  if (const char* c = std::getenv("SLURM_CPUS_PER_TASK"); c != nullptr) {
    if (const auto n = vpfsim::parse_int(c); n && *n > 0) {
      return *n;
    }
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    return std::max(1, CPU_COUNT(&set));
  }
  return std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)) > 0
             ? static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)))
             : 1;
}

std::string timestamp_dir_name() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

Loaded load(const RunArgs& a, const std::vector<std::string>& argv) {
  if (a.scenario.empty()) {
    throw vpfsim::UsageError("--scenario NAME|PATH is required (built-in names: vpfsim list)");
  }
  check_controller(a.controller);
  Loaded l;
  l.plan.overrides = parse_sets(a.sets);
  // seeds syntax before the (slower) scenario load, so typos fail fast
  std::optional<std::vector<std::uint64_t>> seeds;
  if (!a.seeds.empty()) {
    seeds = vpfsim::parse_seed_spec(a.seeds);
  }
  l.scenario = vpf::sim::load_scenario(a.scenario, l.plan.overrides, a.controller);
  auto& p = l.plan;
  p.scenario_arg = a.scenario;
  p.scenario_name = vpf::sim::scenario_name(l.scenario);
  p.scenario_source = l.scenario.source_path;
  p.canonical = vpf::sim::canonical_text(l.scenario);
  p.hash = vpfsim::fnv1a64(p.canonical);
  p.controller = a.controller;
  if (seeds) {
    p.all_seeds = *seeds;
    p.seeds_spec = a.seeds;
  } else {
    const auto [first, last] = vpf::sim::default_seeds(l.scenario);
    if (last <= first) {
      throw vpfsim::UsageError("the scenario's default seed range is empty; pass --seeds");
    }
    p.seeds_spec = vpfsim::format_int(first) + ":" + vpfsim::format_int(last);
    p.all_seeds = vpfsim::parse_seed_spec(p.seeds_spec);
  }
  for (const auto& r : l.scenario.robots) {
    using Role = vpf::sim::RobotSpec::Role;
    p.robots.push_back({r.name, r.role == Role::kLeader     ? "leader"
                                : r.role == Role::kFollower ? "follower"
                                                            : "single"});
  }
  p.control_period = l.scenario.control_period;
  p.trajectories = !a.no_trajectories;
  p.trajectory_every_ticks = vpfsim::trajectory_period_ticks(a.trajectory_period, p.control_period);
  p.trajectory_period_s = *vpf::sim::csv::parse_double(
      vpf::sim::csv::format_ticks(p.trajectory_every_ticks, p.control_period));
  p.compression = vpfsim::parse_compression(a.compress);
  if (a.no_trajectories && (!a.trajectory_period.empty() || !a.compress.empty())) {
    throw vpfsim::UsageError(
        std::string(a.trajectory_period.empty() ? "--compress" : "--trajectory-period") +
        " shapes trajectories/, which --no-trajectories turns off");
  }
  p.argv = argv;
  p.vpf_version = VPF_VERSION_STRING;
  p.binary = vpfsim::self_identity();
  p.dependencies = vpfsim::dependency_versions();
  return l;
}

std::string shell_words(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-+=/.,:%@") == std::string::npos;
    out += (out.empty() ? "" : " ") + (plain ? a : vpfsim::shell_quote(a));
  }
  return out;
}

/// DIR/pictures/seed_NNNNNN.svg of `seed`; a failure to draw is a warning, not an error.
void write_first_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed) {
  try {
    const vpfsim::RunPaths paths(dir);
    vpfsim::fs::create_directories(paths.pictures);
    vpfsim::atomic_write(paths.pictures / (vpfsim::seed_stem(seed) + ".svg"),
                         seed_picture(sc, dir, seed));
  } catch (const std::exception& e) {
    std::cerr << "vpfsim: warning: no picture: " << e.what() << "\n";
  }
}

std::string self_exe() {
  std::error_code ec;
  const path p = vpfsim::fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("vpfsim") : p.string();
}

}  // namespace vpfsim::cli
