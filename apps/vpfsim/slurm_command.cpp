// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim slurm`: print the submit script of a Slurm job array (slurm.hpp writes it).

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "commands.hpp"
#include "seeds.hpp"
#include "slurm.hpp"

#ifndef VPF_VERSION_STRING
#define VPF_VERSION_STRING "unknown"
#endif

namespace vpfsim::cli {

int slurm_command(const RunArgs& a, const SlurmArgs& s, const std::vector<std::string>& argv) {
  if (s.tasks == 0) {
    throw vpfsim::UsageError("slurm: --tasks N is required (N array tasks, 1..1000)");
  }
  if (s.cpus < 1) {
    throw vpfsim::UsageError("slurm: --cpus-per-task must be at least 1");
  }
  Loaded l = load(a, argv);
  const auto& p = l.plan;
  vpfsim::SlurmOptions o;
  o.exe = self_exe();
  // a built-in name resolves the same on the cluster (same binary); a path must be absolute
  std::error_code ec;
  const bool is_path =
      a.scenario.find('/') != std::string::npos || a.scenario.find('.') != std::string::npos;
  o.scenario = is_path ? vpfsim::fs::absolute(a.scenario, ec).string() : a.scenario;
  o.scenario_name = p.scenario_name;
  o.seeds_spec = p.seeds_spec;
  o.seed_count = p.all_seeds.size();
  o.controller = p.controller;
  o.overrides = p.overrides;
  o.trajectories = p.trajectories;
  o.trajectory_period = a.trajectory_period;
  o.compress = a.compress;
  o.tasks = s.tasks;
  if (o.tasks > p.all_seeds.size()) {
    std::cerr << "vpfsim: note: --tasks " << s.tasks << " is more than the " << p.all_seeds.size()
              << " seeds; using " << p.all_seeds.size() << " tasks\n";
    o.tasks = p.all_seeds.size();
  }
  const path out = s.out.empty()
                       ? path("runs") / p.scenario_name / (timestamp_dir_name() + "-slurm")
                       : path(s.out);
  o.out = vpfsim::fs::absolute(out, ec).lexically_normal().string();
  o.cpus_per_task = s.cpus;
  o.time_limit = s.time_limit;
  o.partition = s.partition;
  o.max_running = s.max_running;
  o.version = VPF_VERSION_STRING;
  std::cout << vpfsim::slurm_script(o) << std::flush;
  return kExitOk;
}

}  // namespace vpfsim::cli
