// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The subcommands of vpfsim, one source file each (run_command.cpp, compare_command.cpp,
/// render_command.cpp for render and field, merge_command.cpp, slurm_command.cpp,
/// list_command.cpp), their option structs, and what they share (cli_common.cpp: the run
/// options, loading a scenario into a RunPlan, the first picture). main.cpp only wires the
/// command line to these. Each command returns an exit status or throws (UsageError and
/// ScenarioError: exit 2, IoError and the rest: exit 1; main.cpp maps them).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "fsutil.hpp"
#include "runner.hpp"

#include <CLI/CLI.hpp>

namespace vpfsim::cli {

using path = fs::path;

inline constexpr int kExitOk = 0;
inline constexpr int kExitOther = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitCrashed = 3;

/// Options shared by the run and the slurm subcommand.
struct RunArgs {
  std::string scenario;
  std::string seeds;
  std::string controller;
  std::vector<std::string> sets;
  bool no_trajectories = false;
  std::string trajectory_period;  ///< --trajectory-period S ("" = every control tick)
  std::string compress;           ///< --compress zstd|none ("" = none)
};

/// Loaded scenario plus the common plan fields. Throws ScenarioError / UsageError.
struct Loaded {
  vpf::sim::Scenario scenario;
  vpfsim::RunPlan plan;
};

struct MainOptions {
  bool no_pictures = false;
  int jobs = 0;
  int threads = 0;  ///< --threads: threads inside each seed (0: not given, 1)
  std::string out;
  bool resume = false;
  bool overwrite = false;
  std::string shard;
  bool quiet = false;
  bool out_given = false;         ///< --out was on the command line (an empty one is an error)
  bool table = true;              ///< the end-of-run table on stdout (compare prints its own)
  std::string progress_label;     ///< put before the progress line ("pair 3/12 wall/vpf")
  std::string record_controller;  ///< --record-controller: robot whose controller is recorded
  std::string record_out;         ///< --record-out: the record file (apps/firmware/fw_io.hpp)
  std::string firmware;           ///< --firmware: robot driven by the Cortex-M4F image (QEMU)
  std::string firmware_image;     ///< --firmware-image: that image (default: the built one)
};

struct SlurmArgs {
  std::uint64_t tasks = 0;
  std::string out;
  int cpus = 1;
  std::string time_limit;
  std::string partition;
  std::uint64_t max_running = 0;
};

/// `vpfsim compare`: every (scenario, controller) pair over the same seeds, each an ordinary
/// resumable run in DIR/runs/<scenario>/<controller>/, then compare.csv, compare.md and
/// compare_success.svg from their summaries.
struct CompareArgs {
  std::string scenarios =
      "wall,dish,u_trap,clutter,narrow_passage,transfer_1,transfer_2,"
      "transfer_3,dynamic_obstacle";
  std::string controllers = "vpf,vpf-reactive,vpf-paper,vpf-kt0,apf,agv,dwa,vfh,amr,orca";
  std::string seeds = "0:100";
  std::vector<std::string> sets;
  std::vector<std::string> sweeps;  ///< --sweep KEY=a,b,c (at most two: a grid)
  std::string labels;               ///< --labels none,neighbours,oracle: the sweep of sensor.labels
  int jobs = 0;
  int threads = 0;
  std::string out;
  bool quiet = false;
};

struct RenderArgs {
  std::string run;
  std::string seed;  ///< "" = the first seed with a trajectory
  std::string out;
  bool animate = false;
  bool rays = false;
  double speed = 0;  ///< simulated seconds per second of playback (0 = 4)
  double fps = 0;    ///< video frames per second (0 = 15; .mp4/.gif only)
  int width = 0;     ///< video frame width [px] (0 = 960; .mp4/.gif only)
};

struct FieldArgs {
  std::string scenario;
  std::string flow;
  int robot = 0;
  double time_s = 0;
  double cell_m = 0.25;
  std::vector<std::string> sets;
  std::string out;
};

int fail(int code, const std::string& what);

void add_run_args(CLI::App& app, RunArgs& a);

std::vector<std::pair<std::string, std::string>> parse_sets(const std::vector<std::string>& sets);

void check_controller(const std::string& c);

int default_jobs();

std::string timestamp_dir_name();

Loaded load(const RunArgs& a, const std::vector<std::string>& argv);

std::string shell_words(const std::vector<std::string>& argv);

/// DIR/pictures/seed_NNNNNN.svg of `seed`; a failure to draw is a warning, not an error.
void write_first_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed);

/// The scenario a run directory was made from: reloaded from its manifest (argument,
/// overrides, controller) and checked against the recorded hash.
vpf::sim::Scenario scenario_of_run(const path& dir);

/// DIR/pictures/seed_NNNNNN.svg of one seed of a run (trajectory and robots rows from DIR).
std::string seed_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed);

std::string self_exe();

int run_command(const RunArgs& a, const MainOptions& m, const std::vector<std::string>& argv);

int list_command();

/// `vpfsim show NAME`: the built-in scenario's file on stdout, byte for byte.
int show_command(const std::string& name);

int merge_command(const std::vector<std::string>& dirs, const std::string& out, bool quiet,
                  const std::vector<std::string>& argv);

int slurm_command(const RunArgs& a, const SlurmArgs& s, const std::vector<std::string>& argv);

int compare_command(const CompareArgs& c, const std::vector<std::string>& argv);

int render_command(const RenderArgs& a);

int field_command(const FieldArgs& a);

}  // namespace vpfsim::cli
