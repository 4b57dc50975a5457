// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// vpfsim: the headless batch runner (issue #6). main.cpp wires the command line to the
// subcommands (commands.hpp) and is the only place that catches exceptions and maps them to
// exit statuses: 0 every seed reached an outcome, 2 bad usage or scenario (nothing written),
// 3 some seeds crashed, 1 anything else.

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/suggest.hpp>

#include "commands.hpp"
#include "deps.hpp"
#include "merge.hpp"

#include <CLI/CLI.hpp>

#ifndef VPF_VERSION_STRING
#define VPF_VERSION_STRING "unknown"
#endif

namespace {

using namespace vpfsim::cli;  // NOLINT(google-build-using-namespace): the commands and their
                              // options

constexpr const char* kFooter =
    R"(Outputs (in DIR; default runs/<scenario>/<UTC timestamp>/, runs/<scenario>/latest -> it):
  summary.csv     one row per seed, sorted by seed (outcome success only when every robot succeeded)
  robots.csv      one row per (seed, robot) with its metrics
  trajectories/   seed_NNNNNN.csv, one row per (control tick, robot); with --trajectory-period S
                  only every S seconds and each robot's last row; .csv.zst with --compress zstd
  seeds/          per-seed records; a seed is done when its record exists (used by --resume, merge)
  manifest.json   scenario (canonical, with overrides) and hash, seeds, controller, versions,
                  the binary's identity (version, commit, SHA-256 of the executable), the
                  outputs' SHA-256, host, start/end and per-seed wall time (docs/run-directory.md)
Columns carry units (_s, _m, _rad, _mps, _radps); time_s is simulated time. Numbers are
locale-independent and round-trip exactly. Same seed, same bytes: whatever --jobs or --shard.

Progress goes to stderr: on a terminal one line redrawn about every 0.5 s (seeds done, the
simulated time of the seeds in flight, elapsed time, ETA); on a pipe or file one line per
finished seed; nothing with --quiet. The table on stdout ends with the binary's identity.
`compare` shows the same line for each pair, after "pair K/N SCENARIO / CONTROLLER:".

Sharding: --shard K/N runs the seeds at positions K, K+N, K+2N, ... of the sorted seed list.
Inside a Slurm array task it defaults to (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) /
SLURM_ARRAY_TASK_COUNT; stepped or sparse arrays are refused. `vpfsim slurm` writes a submit
script; `vpfsim merge` combines shard directories into one run.

Exit status: 0 every seed reached an outcome (robot failures are data), 2 bad usage or bad
scenario (message on stderr, nothing written), 3 some seeds crashed (recorded as `crashed`),
1 anything else (I/O errors, a disk full). Stopped by SIGINT, SIGTERM or SIGHUP, vpfsim keeps
what is done, says how to continue (--resume), and ends by that same signal, so the shell
reports 128 + the signal: 130 (^C), 143 (kill), 129 (hang-up), and a script's loop stops too.

With no arguments vpfsim prints this text and exits with status 2 (a script that lost its
arguments fails); unknown options, subcommands, scenario names and scenario keys are answered
with the nearest known one ("did you mean ...?").

Examples:
  vpfsim --scenario narrow_passage
  vpfsim show narrow_passage > narrow_passage.toml    # a built-in scenario, to copy and edit
  vpfsim --scenario narrow_passage --seeds 0:1000 --jobs 8 --no-trajectories --out runs/np
  vpfsim --scenario narrow_passage --seeds 0:1000 --out runs/np --resume     # after a crash
  vpfsim --scenario my.toml --set controller.k_t=0.3 --controller vpf-reactive
  vpfsim slurm --scenario narrow_passage --seeds 0:10000 --tasks 100 --out /scratch/np | bash)";

/// The options of `app` as they are typed (--long, -s).
std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& l : o->get_lnames()) {
      out.push_back("--" + l);
    }
    for (const auto& s : o->get_snames()) {
      out.push_back("-" + s);
    }
  }
  return out;
}

/// What the command line had that `app` (or its parsed subcommand) does not know, each with
/// the nearest option or subcommand; "" when nothing was left over. CLI11's own message lists
/// the leftovers in reverse order and suggests nothing.
std::string unknown_arguments(const CLI::App& app, const std::vector<CLI::App*>& subcommands) {
  std::vector<std::string> sub_names;
  const CLI::App* where = &app;
  for (const CLI::App* s : subcommands) {
    sub_names.push_back(s->get_name());
    if (s->parsed()) {
      where = s;
    }
  }
  std::vector<std::string> left = app.remaining();
  if (where != &app) {
    const auto more = where->remaining();
    left.insert(left.end(), more.begin(), more.end());
  }
  const std::vector<std::string> options = option_names(*where);
  std::string flags, words;
  for (const auto& a : left) {
    if (a.size() > 1 && a[0] == '-') {
      const std::string name = a.substr(0, a.find('='));
      flags += (flags.empty() ? "" : "; ") + ("unknown option '" + name + "'") +
               vpf::sim::did_you_mean(name, options);
    } else if (words.empty()) {
      words = "unexpected argument '" + a + "'" +
              (where == &app ? vpf::sim::did_you_mean(a, sub_names) : std::string());
    }
  }
  // a value after an unknown option is that option's, not a mistake of its own
  return flags.empty() ? words : flags;
}

}  // namespace

int vpfsim_main(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  // a file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG instead of killing us
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "vpfsim: run many seeds of a vpf robot scenario headless, in parallel, and write "
      "CSV results (resumable; Slurm-ready)",
      "vpfsim"};
  app.set_version_flag("--version", std::string("vpfsim ") + VPF_VERSION_STRING + " (" +
                                        vpfsim::dependency_line() + ")");
  app.require_subcommand(0, 1);

  RunArgs run;
  MainOptions mo;
  add_run_args(app, run);
  app.add_option("--jobs,-j", mo.jobs,
                 "Seeds run in parallel, one worker process each (default: the usable cores, or "
                 "SLURM_CPUS_PER_TASK; with --threads T, the cores / T)")
      ->type_name("J");
  app.add_option("--threads", mo.threads,
                 "Threads inside each seed: a control period's sensing, control and radio run on "
                 "T threads (default 1; outputs are byte-identical for every T)")
      ->type_name("T");
  CLI::Option* out_option =
      app.add_option("--out,-o", mo.out,
                     "Output directory (default: runs/<scenario>/<UTC timestamp>/); must be new or "
                     "empty unless --resume or --overwrite")
          ->type_name("DIR");
  app.add_flag("--resume", mo.resume,
               "Continue an interrupted run in --out DIR (or runs/<scenario>/latest): skip seeds "
               "already done, redo the rest; refused if the scenario or options differ");
  app.add_flag("--overwrite", mo.overwrite, "Replace the vpfsim outputs in an existing --out DIR");
  app.add_option("--shard", mo.shard,
                 "Run only shard K of N (K = 0..N-1) of the seeds (strided; see below)")
      ->type_name("K/N");
  app.add_flag("--quiet,-q", mo.quiet, "No progress bar and no table; errors still go to stderr");
  app.add_flag("--no-pictures", mo.no_pictures,
               "Do not draw DIR/pictures/seed_NNNNNN.svg of the first seed (drawn only with "
               "trajectories and without --shard)");

  app.add_option(
         "--record-controller", mo.record_controller,
         "Record what robot NAME's controller is given and returns each tick, in float "
         "(the firmware replay's input; apps/firmware/fw_io.hpp); one seed, with --record-out")
      ->type_name("NAME");
  app.add_option("--record-out", mo.record_out, "The --record-controller file (written atomically)")
      ->type_name("FILE");
  app.add_option("--firmware", mo.firmware,
                 "Drive goal-seeking robot NAME from the Cortex-M4F firmware image under "
                 "qemu-system-arm (one QEMU per seed, a tick at a time; README, firmware)")
      ->type_name("NAME");
  app.add_option("--firmware-image", mo.firmware_image,
                 "The image for --firmware (default: the one built with vpfsim)")
      ->type_name("ELF");

  CLI::App* list =
      app.add_subcommand("list", "List the built-in scenarios with a one-line description");

  std::string show_name;
  CLI::App* show = app.add_subcommand(
      "show",
      "Print a built-in scenario's TOML file byte for byte, to copy and edit (save it as "
      "NAME.toml: a scenario's name is its file name, and part of its hash)");
  show->add_option("name", show_name, "Built-in scenario (see vpfsim list)")
      ->required()
      ->type_name("NAME");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_quiet = false;
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Combine shard output directories into one run (idempotent; byte-identical to a "
      "single-machine run of all seeds, except manifest.json)");
  merge->add_option("dirs", merge_dirs, "Run or shard directories")
      ->required()
      ->type_name("DIR...");
  merge->add_option("--out,-o", merge_out, "Merged output directory")->required()->type_name("DIR");
  merge->add_flag("--quiet,-q", merge_quiet, "No table");

  RunArgs srun;
  SlurmArgs sargs;
  CLI::App* slurm = app.add_subcommand(
      "slurm",
      "Print a bash script that submits a Slurm job array (one shard per task) and a "
      "dependent merge job; run it with bash on the login node");
  add_run_args(*slurm, srun);
  slurm->add_option("--tasks", sargs.tasks, "Array tasks (shards), 1..1000")->type_name("N");
  slurm
      ->add_option("--out,-o", sargs.out,
                   "Campaign directory (shards/, logs/ and the merged run; default "
                   "runs/<scenario>/<timestamp>-slurm)")
      ->type_name("DIR");
  slurm->add_option("--cpus-per-task", sargs.cpus, "CPUs per task (= --jobs of each task)")
      ->type_name("C");
  slurm->add_option("--time", sargs.time_limit, "sbatch --time of each task")->type_name("T");
  slurm->add_option("--partition", sargs.partition, "sbatch --partition")->type_name("P");
  slurm->add_option("--max-running", sargs.max_running, "At most M array tasks at once (%M)")
      ->type_name("M");

  CompareArgs cargs;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Run every (scenario, controller) pair over the same seeds and write compare.csv, "
      "compare.md and compare_success.svg (resumable: re-running continues)");
  compare->add_option("--scenarios", cargs.scenarios, "Comma-separated scenarios")
      ->type_name("A,B,...")
      ->capture_default_str();
  compare->add_option("--controllers", cargs.controllers, "Comma-separated controllers")
      ->type_name("C,...")
      ->capture_default_str();
  compare->add_option("--seeds", cargs.seeds, "Seeds of every pair")
      ->type_name("SPEC")
      ->capture_default_str();
  compare->add_option("--set", cargs.sets, "Override a scenario key in every pair")
      ->type_name("KEY=VALUE");
  compare
      ->add_option("--sweep", cargs.sweeps,
                   "Run every pair at each value of a scenario key (twice: the grid of two "
                   "keys); adds the key's column to the tables and writes compare_sweep.svg")
      ->type_name("KEY=a,b,c");
  compare
      ->add_option("--labels", cargs.labels,
                   "Run every pair with each of these scan labels (none, neighbours, oracle): "
                   "the same as --sweep 'sensor.labels=\"none\",...'")
      ->type_name("L,L,...");
  compare
      ->add_option("--jobs,-j", cargs.jobs,
                   "Seeds in parallel (default: the cores, or the cores / T with --threads)")
      ->type_name("J");
  compare->add_option("--threads", cargs.threads, "Threads inside each seed (default 1)")
      ->type_name("T");
  compare->add_option("--out,-o", cargs.out, "Output directory")->required()->type_name("DIR");
  compare->add_flag("--quiet,-q", cargs.quiet, "No progress lines and no table");

  RenderArgs rargs;
  CLI::App* render = app.add_subcommand(
      "render",
      "Draw one seed of a run: paths, footprints, formation links, stations (SVG), "
      "or with --animate an SMIL SVG / self-contained HTML animation");
  render->add_option("--run", rargs.run, "Run directory (as written by vpfsim)")
      ->required()
      ->type_name("DIR");
  render->add_option("--seed", rargs.seed, "Seed to draw (default: the first with a trajectory)")
      ->type_name("N");
  render
      ->add_option("--out,-o", rargs.out,
                   "Output file: .svg or .png (rasterised by rsvg-convert); with --animate .svg "
                   "(SMIL), .html, or a video .mp4/.gif (frames joined by ffmpeg)")
      ->required()
      ->type_name("FILE");
  render->add_flag("--animate", rargs.animate, "An animation instead of a still figure");
  render
      ->add_option("--speed", rargs.speed,
                   "Animation: simulated seconds per second of playback (default 4)")
      ->type_name("X");
  render->add_option("--fps", rargs.fps, "Video (.mp4/.gif): frames per second (default 15)")
      ->type_name("N");
  render->add_option("--width", rargs.width, "Video (.mp4/.gif): frame width in px (default 960)")
      ->type_name("PX");
  render->add_flag("--rays", rargs.rays, "Animate the range rays too (recomputed, noise-free)");

  FieldArgs fargs;
  CLI::App* field = app.add_subcommand(
      "field",
      "Draw the velocity command field of a scenario's robot, or an elementary flow "
      "of the paper (Figs 1-3)");
  field->add_option("--scenario", fargs.scenario, "Scenario NAME or PATH")->type_name("NAME");
  field
      ->add_option("--flow", fargs.flow,
                   "source|sink|vortex|spiral|doublet|uniform, combined with '+' "
                   "(e.g. uniform+source)")
      ->type_name("FLOW");
  field->add_option("--robot", fargs.robot, "Robot index (default 0)")->type_name("I");
  field->add_option("--time", fargs.time_s, "World events up to this time applied [s]")
      ->type_name("T");
  field->add_option("--cell", fargs.cell_m, "Grid spacing [m] (default 0.25)")->type_name("M");
  field->add_option("--set", fargs.sets, "Override a scenario key")->type_name("KEY=VALUE");
  field->add_option("--out,-o", fargs.out, "Output file: .svg or .png (rsvg-convert)")
      ->required()
      ->type_name("FILE");

  // the long explanation only under the top-level --help (set after the subcommands, which
  // would otherwise inherit it)
  app.footer(kFooter);
  merge->footer(
      "Inputs must be runs of one configuration; the campaign's seeds must all be "
      "present (exit 1 otherwise, nothing written).");
  slurm->footer(
      "Example: vpfsim slurm --scenario narrow_passage --seeds 0:10000 --tasks 100 "
      "--out /scratch/np > submit.sh && bash submit.sh");
  const std::vector<CLI::App*> subcommands = {list, show, merge, slurm, compare, render, field};
  if (argc <= 1) {
    // no arguments: the usage, not an error about the first missing option
    std::cout << app.help() << std::flush;
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // an unknown option explains most other complaints (a required one "missing", say)
    const std::string unknown = unknown_arguments(app, subcommands);
    return fail(kExitUsage,
                (unknown.empty() ? std::string(e.what()) : unknown) + " (see vpfsim --help)");
  }

  mo.out_given = out_option->count() > 0;
  try {
    const bool run_opts_given =
        !run.scenario.empty() || !run.seeds.empty() || !run.controller.empty() ||
        !run.sets.empty() || run.no_trajectories || !run.trajectory_period.empty() ||
        !run.compress.empty() || mo.jobs != 0 || mo.threads != 0 || !mo.out.empty() || mo.resume ||
        mo.overwrite || !mo.shard.empty() || mo.quiet || mo.no_pictures ||
        !mo.record_controller.empty() || !mo.record_out.empty() || !mo.firmware.empty() ||
        !mo.firmware_image.empty();
    const bool any_subcommand =
        std::any_of(subcommands.begin(), subcommands.end(), [](const CLI::App* s) {
          return s->parsed();
        });
    if (any_subcommand && run_opts_given) {
      throw vpfsim::UsageError(
          "run options go without a subcommand (vpfsim --scenario ...); "
          "see vpfsim <subcommand> --help");
    }
    if (list->parsed()) {
      return list_command();
    }
    if (show->parsed()) {
      return show_command(show_name);
    }
    if (compare->parsed()) {
      return compare_command(cargs, args);
    }
    if (render->parsed()) {
      return render_command(rargs);
    }
    if (field->parsed()) {
      return field_command(fargs);
    }
    if (merge->parsed()) {
      return merge_command(merge_dirs, merge_out, merge_quiet, args);
    }
    if (slurm->parsed()) {
      return slurm_command(srun, sargs, args);
    }
    return run_command(run, mo, args);
  } catch (const vpf::sim::ScenarioError& e) {
    return fail(kExitUsage, e.what());
  } catch (const vpfsim::UsageError& e) {
    return fail(kExitUsage, e.what());
  } catch (const vpfsim::MergeError& e) {
    return fail(kExitOther, e.what());
  } catch (const std::exception& e) {
    return fail(kExitOther, e.what());
  }
}

int main(int argc, char** argv) {
  try {
    return vpfsim_main(argc, argv);
  } catch (const std::exception& e) {
    return fail(kExitOther, e.what());
  } catch (...) {
    return fail(kExitOther, "unknown error");
  }
}
