// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// `vpfsim slurm`: a bash driver that writes two batch scripts into DIR/logs and submits a Slurm
/// job array (one task per shard, each running `vpfsim ... --resume` on its part of the seeds with
/// --shard taken from the array environment) and a merge job that depends on it (afterok), writing
/// the merged run into DIR.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "seeds.hpp"

namespace vpfsim {

/// Slurm's default MaxArraySize is 1001: task ids 0..1000. We stay at <= 1000 tasks.
inline constexpr std::uint64_t kMaxArrayTasks = 1000;

struct SlurmOptions {
  std::string exe;       ///< absolute path of vpfsim
  std::string scenario;  ///< what the tasks pass to --scenario
  std::string scenario_name;
  std::string seeds_spec;
  std::size_t seed_count = 0;
  std::string controller;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool trajectories = true;
  std::string trajectory_period;  ///< --trajectory-period as given ("" = every tick)
  std::string compress;           ///< --compress as given ("" = none)
  std::uint64_t tasks = 1;
  std::string out;  ///< absolute campaign directory
  int cpus_per_task = 1;
  std::string time_limit;         ///< sbatch --time, "" for the partition default
  std::string partition;          ///< "" for the default partition
  std::uint64_t max_running = 0;  ///< %M throttle of the array, 0 = none
  std::string version;
};

/// Single-quotes `s` for bash.
inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

/// `s` with every byte that is not printable ASCII replaced by '?': for comment lines, where
/// a newline in a scenario name would otherwise start a command.
inline std::string printable(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c < ' ' || c > '~') {
      c = '?';
    }
  }
  return out;
}

/// A heredoc delimiter that no line of `body` equals (a quoted value may hold newlines).
inline std::string heredoc_delimiter(const std::string& base, const std::string& body) {
  std::string d = base;
  for (int n = 1; ("\n" + body).find("\n" + d + "\n") != std::string::npos; ++n) {
    d = base + "_" + std::to_string(n);
  }
  return d;
}

/// The driver script. Throws UsageError when tasks is 0 or above kMaxArrayTasks.
///
/// Quoting (issue #16): no value is ever interpolated by a shell that should not see it. The
/// batch scripts are quoted heredocs (`<<'EOF'`), so the login node expands nothing inside
/// them; every value in them and on the sbatch command lines is single-quoted for the shell
/// that runs it (shell_quote). Slurm's own `%` patterns in --output are escaped as `%%`.
inline std::string slurm_script(const SlurmOptions& o) {
  if (o.tasks == 0 || o.tasks > kMaxArrayTasks) {
    throw UsageError("--tasks must be in 1.." + std::to_string(kMaxArrayTasks) +
                     " (Slurm's default MaxArraySize is 1001); each task runs several seeds, so "
                     "use fewer tasks for larger campaigns");
  }
  std::string args = "--scenario ";
  args.append(shell_quote(o.scenario)).append(" --seeds ").append(shell_quote(o.seeds_spec));
  if (!o.controller.empty()) {
    args += " --controller " + shell_quote(o.controller);
  }
  for (const auto& [k, v] : o.overrides) {
    args += " --set " + shell_quote(k + "=" + v);
  }
  if (!o.trajectories) {
    args += " --no-trajectories";
  }
  if (!o.trajectory_period.empty()) {
    args += " --trajectory-period " + shell_quote(o.trajectory_period);
  }
  if (!o.compress.empty()) {
    args += " --compress " + shell_quote(o.compress);
  }
  const std::string values = "VPFSIM=" + shell_quote(o.exe) + "\nOUT=" + shell_quote(o.out) + "\n";
  // Slurm expands %a, %j, ... in --output; a literal % in the directory is %%
  std::string out_pattern;
  for (const char c : o.out) {
    out_pattern += c == '%' ? std::string("%%") : std::string(1, c);
  }
  std::string sbatch = "sbatch --parsable --job-name=" + shell_quote("vpfsim-" + o.scenario_name);
  if (!o.partition.empty()) {
    sbatch += " --partition=" + shell_quote(o.partition);
  }
  if (!o.time_limit.empty()) {
    sbatch += " --time=" + shell_quote(o.time_limit);
  }
  std::string array = "0-" + std::to_string(o.tasks - 1);
  if (o.max_running > 0) {
    array += "%" + std::to_string(o.max_running);
  }

  std::string task;
  task += "#!/bin/bash\n";
  task += "#SBATCH --array=" + array + "\n";
  task += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  task += "set -eu\n";
  task += values;
  task += "K=$(printf %04d \"$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))\")\n";
  task += "rc=0\n";
  task += "\"$VPFSIM\" " + args +
          " --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --out \"$OUT/shards/$K\" --resume --quiet || "
          "rc=$?\n";
  task += "# 3: some seeds crashed; they are recorded as crashed and the merge reports them\n";
  task += "if [ \"$rc\" -eq 3 ]; then exit 0; fi\n";
  task += "exit \"$rc\"\n";
  std::string merge;
  merge += "#!/bin/bash\n";
  merge += "#SBATCH --cpus-per-task=1\n";
  merge += values;
  merge += "exec \"$VPFSIM\" merge \"$OUT\"/shards/* --out \"$OUT\"\n";
  const std::string task_end = heredoc_delimiter("VPFSIM_TASK", task);
  const std::string merge_end = heredoc_delimiter("VPFSIM_MERGE", merge);

  std::string s;
  s += "#!/bin/bash\n";
  s += "# Generated by vpfsim " + printable(o.version) + ": scenario " +
       printable(o.scenario_name) + ", seeds " + printable(o.seeds_spec) + " (" +
       std::to_string(o.seed_count) + "), " + std::to_string(o.tasks) + " array tasks.\n";
  s += "# Run it on the cluster's login node:  bash THIS_FILE\n";
  s += "# Each task runs its strided share of the seeds (--shard from SLURM_ARRAY_TASK_ID) with\n";
  s +=
      "# --resume, so resubmitting after a failure only redoes missing seeds. The merge job runs\n";
  s += "# after all tasks succeeded and writes summary.csv, robots.csv, trajectories/ and\n";
  s += "# manifest.json into the campaign directory.\n";
  s += "set -euo pipefail\n";
  s += values;
  s += "mkdir -p -- \"$OUT/shards\" \"$OUT/logs\"\n";
  // the batch scripts go to files first (kept beside the logs: what was submitted), so no
  // heredoc sits inside a command substitution
  s += "cat > \"$OUT/logs/shard.sbatch\" <<'" + task_end + "'\n";
  s += task;
  s += task_end + "\n";
  s += "cat > \"$OUT/logs/merge.sbatch\" <<'" + merge_end + "'\n";
  s += merge;
  s += merge_end + "\n";
  s += "ARRAY_JOB=$(" + sbatch + " --output=" + shell_quote(out_pattern + "/logs/shard_%a.log") +
       " \"$OUT/logs/shard.sbatch\")\n";
  s += "ARRAY_JOB=${ARRAY_JOB%%;*}\n";
  s += "MERGE_JOB=$(" + sbatch + " --dependency=afterok:\"$ARRAY_JOB\" --output=" +
       shell_quote(out_pattern + "/logs/merge.log") + " \"$OUT/logs/merge.sbatch\")\n";
  s += "echo \"submitted array job $ARRAY_JOB (" + std::to_string(o.tasks) +
       " tasks) and merge job ${MERGE_JOB%%;*}; results in $OUT\"\n";
  return s;
}

}  // namespace vpfsim
