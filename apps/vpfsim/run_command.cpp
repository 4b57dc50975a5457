// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim --scenario ...`: plan the run (seeds, shard, jobs, memory, output directory), execute
/// it, draw the first seed and print the table.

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
#include "firmware.hpp"
#include "fw_io.hpp"
#include "report.hpp"
#include "resources.hpp"
#include "seeds.hpp"

#include <unistd.h>

namespace vpfsim::cli {

namespace {

/// --record-controller / --firmware, checked before anything is written.
struct Tap {
  bool record = false, firmware = false;
  int robot = -1;
  std::string record_out, qemu, image;
};

int robot_index(const vpf::sim::Scenario& sc, const std::string& name, const char* option) {
  std::string names;
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    if (sc.robots[i].name == name) {
      return static_cast<int>(i);
    }
    names += (names.empty() ? "" : ", ") + sc.robots[i].name;
  }
  throw vpfsim::UsageError(std::string(option) + " " + name + ": no such robot (" + names + ")");
}

Tap plan_tap(const MainOptions& m, Loaded& l, std::size_t seeds) {
  Tap t;
  const auto& sc = l.scenario;
  if (m.record_controller.empty() != m.record_out.empty()) {
    throw vpfsim::UsageError("--record-controller NAME and --record-out FILE go together");
  }
  if (!m.firmware_image.empty() && m.firmware.empty()) {
    throw vpfsim::UsageError("--firmware-image needs --firmware NAME");
  }
  if (!m.record_controller.empty()) {
    if (!m.firmware.empty()) {
      throw vpfsim::UsageError("--record-controller and --firmware exclude each other");
    }
    if (seeds != 1) {
      throw vpfsim::UsageError("--record-controller records one seed: pass --seeds N");
    }
    t.record = true;
    t.record_out = m.record_out;
    t.robot = robot_index(sc, m.record_controller, "--record-controller");
    const auto& rb = sc.robots[static_cast<std::size_t>(t.robot)];
    if (rb.controller == "agv") {
      throw vpfsim::UsageError("--record-controller " + rb.name +
                               ": controller agv is not recorded (goal seekers and followers)");
    }
  }
  if (!m.firmware.empty()) {
    t.firmware = true;
    t.robot = robot_index(sc, m.firmware, "--firmware");
    const auto& rb = sc.robots[static_cast<std::size_t>(t.robot)];
    if (!rb.leader.empty() || rb.controller == "agv") {
      throw vpfsim::UsageError("--firmware " + rb.name +
                               ": only a goal seeker (a leader or single robot, controller vpf, "
                               "vpf-reactive, vpf-paper, vpf-kt0 or apf) runs on the image");
    }
    if (rb.sensor.rays > vpf::fw::kImageRays) {
      throw vpfsim::UsageError("--firmware " + rb.name + ": its laser has " +
                               std::to_string(rb.sensor.rays) + " rays, the image's scan holds " +
                               std::to_string(vpf::fw::kImageRays));
    }
    t.qemu = vpfsim::find_qemu();
    if (t.qemu.empty()) {
      throw vpfsim::UsageError(
          "--firmware: qemu-system-arm not found on PATH (or $VPF_QEMU); Debian: apt-get install "
          "qemu-system-arm (scripts/setup.sh)");
    }
    t.image = m.firmware_image.empty() ? vpfsim::default_firmware_image() : m.firmware_image;
    std::error_code ec;
    if (t.image.empty() || !vpfsim::fs::is_regular_file(t.image, ec)) {
      throw vpfsim::UsageError(
          "--firmware: no firmware image" + (t.image.empty() ? std::string() : " at " + t.image) +
          " (built with vpfsim when arm-none-eabi-g++ is installed; or pass --firmware-image)");
    }
    // the run's identity says so: manifest.json's canonical scenario, and the hash --resume
    // compares
    l.plan.canonical += "\n# vpfsim --firmware " + rb.name +
                        ": this robot's commands came from the Cortex-M4F image under QEMU\n";
    l.plan.hash = vpfsim::fnv1a64(l.plan.canonical);
  }
  return t;
}

}  // namespace

int run_command(const RunArgs& a, const MainOptions& m, const std::vector<std::string>& argv) {
  if (m.resume && m.overwrite) {
    throw vpfsim::UsageError("--resume and --overwrite exclude each other");
  }
  if (m.jobs < 0) {
    throw vpfsim::UsageError("--jobs must be at least 1");
  }
  if (m.threads < 0 || m.threads > 256) {
    throw vpfsim::UsageError("--threads must be 1..256");
  }
  const int threads = std::max(m.threads, 1);
  Loaded l = load(a, argv);
  auto& p = l.plan;

  // which part of the seeds: --shard, else a Slurm array task's share
  if (!m.shard.empty()) {
    p.shard = vpfsim::parse_shard(m.shard);
  } else {
    p.shard = vpfsim::shard_from_slurm();
  }
  p.seeds = p.shard ? vpfsim::shard_seeds(p.all_seeds, *p.shard) : p.all_seeds;
  const Tap tap = plan_tap(m, l, p.seeds.size());
  // by default jobs x threads fills the cores and no more
  p.jobs = m.jobs > 0 ? m.jobs : std::max(1, default_jobs() / threads);
  p.threads = threads;
  p.jobs = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(p.jobs), p.seeds.size())));
  // memory before anything is written: refuse a seed that cannot fit, cut jobs that cannot
  std::string memory_note;
  p.jobs = vpfsim::plan_workers(vpf::sim::estimate_seed_memory_bytes(l.scenario), p.jobs,
                                vpfsim::MemoryLimits::of_this_process(), memory_note);
  if (!memory_note.empty() && !m.quiet) {
    std::cerr << "vpfsim: note: " << memory_note << "\n";
  }
  p.quiet = m.quiet;
  p.progress = !m.quiet && ::isatty(STDERR_FILENO) != 0;
  p.seed_lines = !m.quiet && !p.progress;
  p.progress_label = m.progress_label;
  p.t_max_s = l.scenario.termination.t_max;
  p.resume = m.resume;
  p.overwrite = m.overwrite;

  // the output directory; whether it may be used is checked by execute() once it holds the
  // directory's lock (two runs started at once must not both find it empty)
  bool new_default_dir = false;
  const path runs_dir = path("runs") / p.scenario_name;
  if (m.out_given && m.out.empty()) {
    throw vpfsim::UsageError(
        "--out: the directory name is empty (omit --out for the default "
        "runs/<scenario>/<time>/)");
  }
  if (!m.out.empty()) {
    p.out = m.out;
    std::error_code ec;
    if (vpfsim::fs::exists(p.out, ec) && !vpfsim::fs::is_directory(p.out, ec)) {
      throw vpfsim::UsageError("--out " + m.out + " exists and is not a directory");
    }
  } else if (m.resume) {
    // continue the most recent run of this scenario
    std::error_code ec;
    const path latest = runs_dir / "latest";
    if (!vpfsim::fs::is_directory(latest, ec)) {
      throw vpfsim::UsageError("--resume without --out continues " + latest.string() +
                               ", which does not exist; pass --out DIR");
    }
    p.out = runs_dir / vpfsim::fs::read_symlink(latest, ec);
    if (ec) {
      p.out = latest;
    }
  } else if (m.overwrite) {
    throw vpfsim::UsageError("--overwrite needs --out DIR");
  } else {
    new_default_dir = true;
  }

  if (new_default_dir) {
    // runs/<scenario>/<UTC timestamp>[-N], created atomically by mkdir
    vpfsim::fs::create_directories(runs_dir);
    const std::string base = timestamp_dir_name();
    for (int n = 1;; ++n) {
      const std::string name = n == 1 ? base : base + "-" + std::to_string(n);
      if (::mkdir((runs_dir / name).c_str(), 0755) == 0) {
        p.out = runs_dir / name;
        if (!vpfsim::update_symlink(runs_dir / "latest", name)) {
          std::cerr << "vpfsim: warning: could not update " << (runs_dir / "latest").string()
                    << " (not a symlink?)\n";
        }
        break;
      }
      if (errno != EEXIST || n > 1000) {
        throw vpfsim::IoError("cannot create " + (runs_dir / name).string() + ": " +
                              vpfsim::errno_text(errno));
      }
    }
  }

  const vpf::sim::Scenario& sc = l.scenario;
  const vpfsim::SeedFn fn = [&sc, &tap, threads, every = p.trajectory_every_ticks](
                                std::uint64_t seed, const vpf::sim::SampleSink& sink) {
    vpf::sim::RunOptions o;
    o.threads = threads;
    o.record_trajectory = false;
    o.on_sample = sink;
    o.record_every_ticks = every;  // --trajectory-period: subsampled as it is recorded
    o.controller_tap_robot = tap.robot;
    if (tap.record) {
      vpfsim::RecordTap rec;
      o.controller_tap = &rec;
      vpf::sim::SeedResult r = vpf::sim::run_seed(sc, seed, o);
      rec.commit(tap.record_out);
      return r;
    }
    if (tap.firmware) {
      vpfsim::FirmwareTap fw(tap.qemu, tap.image);
      o.controller_tap = &fw;
      return vpf::sim::run_seed(sc, seed, o);
    }
    return vpf::sim::run_seed(sc, seed, o);
  };
  const vpfsim::RunReport r = vpfsim::execute(p, fn);

  if (r.interrupted) {
    std::vector<std::string> again = argv;
    if (!m.resume) {
      if (m.out.empty()) {
        again.emplace_back("--out");
        again.push_back(p.out.string());
      }
      again.emplace_back("--resume");
    }
    std::cerr << "vpfsim: interrupted by " << vpfsim::signal_name(r.signal) << "; "
              << r.records.size() << " of " << p.seeds.size() << " seeds are done in "
              << p.out.string() << "\nvpfsim: continue with: " << shell_words(again) << "\n";
    std::signal(r.signal, SIG_DFL);
    std::raise(r.signal);
    return kExitOther;
  }
  // a picture of the first seed, so a new user sees something after the first command
  if (p.trajectories && !p.shard && !m.no_pictures && !p.seeds.empty() && r.crashed == 0) {
    write_first_picture(l.scenario, p.out, p.seeds.front());
  }
  if (!m.quiet && m.table) {
    vpfsim::TableInput t;
    std::vector<std::string> seen;
    std::string controllers;
    for (const auto& rb : l.scenario.robots) {
      if (std::find(seen.begin(), seen.end(), rb.controller) == seen.end()) {
        seen.push_back(rb.controller);
        controllers += (controllers.empty() ? "" : "+") + rb.controller;
      }
    }
    t.title = p.scenario_name + ", controller " + controllers + ", seeds " + p.seeds_spec +
              (p.shard ? ", shard " + vpfsim::format_int(p.shard->index) + "/" +
                             vpfsim::format_int(p.shard->count)
                       : std::string());
    t.out_dir = p.out.string();
    t.trajectories = p.trajectories;
    t.wall_s = r.wall_s;
    t.wall_note = std::to_string(p.jobs) + (p.jobs == 1 ? " job" : " jobs");
    t.binary = p.binary.describe();
    if (r.resumed > 0) {
      t.wall_note += ", " + std::to_string(r.resumed) + " seeds from the previous run";
    }
    std::cout << vpfsim::render_table(t, r.records) << std::flush;
  }
  int crashed = 0;
  for (const auto& rec : r.records) {
    crashed += rec.crashed() ? 1 : 0;
  }
  return crashed > 0 ? kExitCrashed : kExitOk;
}

}  // namespace vpfsim::cli
