// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim merge DIR... --out DIR`: shard directories into one run (merge.hpp does the work).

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
#include "identity.hpp"
#include "merge.hpp"
#include "report.hpp"

namespace vpfsim::cli {

int merge_command(const std::vector<std::string>& dirs, const std::string& out, bool quiet,
                  const std::vector<std::string>& argv) {
  if (out.empty()) {
    throw vpfsim::UsageError("merge: --out DIR is required");
  }
  std::vector<path> inputs(dirs.begin(), dirs.end());
  const auto res = vpfsim::merge_runs(inputs, out, argv, vpfsim::self_identity());
  // the same picture a single-machine run draws (merged runs are whole runs)
  if (res.plan.trajectories && !res.plan.all_seeds.empty() && res.report.crashed == 0) {
    write_first_picture(scenario_of_run(out), out, res.plan.all_seeds.front());
  }
  if (!quiet) {
    vpfsim::TableInput t;
    t.title = res.plan.scenario_name + " (merged from " + std::to_string(inputs.size()) +
              " directories), seeds " + res.plan.seeds_spec;
    t.out_dir = out;
    t.trajectories = res.plan.trajectories;
    t.wall_s = res.report.wall_s;
    t.wall_note = "merge only";
    t.binary = res.plan.binary.describe();
    std::cout << vpfsim::render_table(t, res.report.records) << std::flush;
  }
  return res.report.crashed > 0 ? kExitCrashed : kExitOk;
}

}  // namespace vpfsim::cli
