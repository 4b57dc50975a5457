// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// vpfsim: the headless batch runner (issue #6). The only place that catches exceptions and maps
// them to exit statuses: 0 every seed reached an outcome, 2 bad usage or scenario (nothing
// written), 3 some seeds crashed, 1 anything else.

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "compare.hpp"
#include "deps.hpp"
#include "fsutil.hpp"
#include "identity.hpp"
#include "merge.hpp"
#include "report.hpp"
#include "resources.hpp"
#include "runner.hpp"
#include "seeds.hpp"
#include "slurm.hpp"

#include <CLI/CLI.hpp>
#include <sched.h>
#include <unistd.h>

#ifndef VPF_VERSION_STRING
#define VPF_VERSION_STRING "unknown"
#endif

namespace {

using vpfsim::fs::path;

constexpr int kExitOk = 0;
constexpr int kExitOther = 1;
constexpr int kExitUsage = 2;
constexpr int kExitCrashed = 3;

int fail(int code, const std::string& what) {
  std::fflush(stdout);
  std::cerr << "vpfsim: error: " << what << "\n";
  return code;
}

/// Options shared by the run and the slurm subcommand.
struct RunArgs {
  std::string scenario;
  std::string seeds;
  std::string controller;
  std::vector<std::string> sets;
  bool no_trajectories = false;
};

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
                 "vpf-paper, vpf-kt0, apf, or agv (every robot, followers too, drives its own "
                 "route and stops while anything is close ahead) (default: each robot's from the "
                 "scenario, normally vpf)")
      ->type_name("C");
  app.add_option("--set", a.sets,
                 "Override a scenario key, validated like the file: --set controller.k_t=0.3 "
                 "(repeatable; VALUE is a TOML value)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--no-trajectories", a.no_trajectories,
               "Do not write trajectories/ (summary.csv and robots.csv only; much faster I/O)");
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
  throw vpfsim::UsageError("--controller '" + c + "' is not one of: " + list);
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

/// Loaded scenario plus the common plan fields. Throws ScenarioError / UsageError.
struct Loaded {
  vpf::sim::Scenario scenario;
  vpfsim::RunPlan plan;
};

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
  p.trajectories = !a.no_trajectories;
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

std::string seed_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed);
vpf::sim::Scenario scenario_of_run(const path& dir);

/// DIR/pictures/seed_NNNNNN.svg of `seed`; a failure to draw is a warning, not an error.
void write_first_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed) {
  try {
    vpfsim::fs::create_directories(dir / "pictures");
    vpfsim::atomic_write(dir / "pictures" / (vpfsim::seed_stem(seed) + ".svg"),
                         seed_picture(sc, dir, seed));
  } catch (const std::exception& e) {
    std::cerr << "vpfsim: warning: no picture: " << e.what() << "\n";
  }
}

struct MainOptions {
  bool no_pictures = false;
  int jobs = 0;
  std::string out;
  bool resume = false;
  bool overwrite = false;
  std::string shard;
  bool quiet = false;
  bool out_given = false;  ///< --out was on the command line (an empty one is an error)
};

int run_command(const RunArgs& a, const MainOptions& m, const std::vector<std::string>& argv) {
  if (m.resume && m.overwrite) {
    throw vpfsim::UsageError("--resume and --overwrite exclude each other");
  }
  if (m.jobs < 0) {
    throw vpfsim::UsageError("--jobs must be at least 1");
  }
  Loaded l = load(a, argv);
  auto& p = l.plan;

  // which part of the seeds: --shard, else a Slurm array task's share
  if (!m.shard.empty()) {
    p.shard = vpfsim::parse_shard(m.shard);
  } else {
    p.shard = vpfsim::shard_from_slurm();
  }
  p.seeds = p.shard ? vpfsim::shard_seeds(p.all_seeds, *p.shard) : p.all_seeds;
  p.jobs = m.jobs > 0 ? m.jobs : default_jobs();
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
  const vpfsim::SeedFn fn = [&sc](std::uint64_t seed, const vpf::sim::SampleSink& sink) {
    vpf::sim::RunOptions o;
    o.record_trajectory = false;
    o.on_sample = sink;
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
  if (!m.quiet) {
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

int list_command() {
  const auto list = vpf::sim::list_scenarios();
  if (list.empty()) {
    std::cerr << "vpfsim: no built-in scenarios found\n";
    return kExitOther;
  }
  std::size_t w = 0;
  for (const auto& s : list) {
    w = std::max(w, s.name.size());
  }
  for (const auto& s : list) {
    std::cout << s.name << std::string(w + 2 - s.name.size(), ' ') << s.description << "\n";
  }
  return kExitOk;
}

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
    std::cout << vpfsim::render_table(t, res.report.records) << std::flush;
  }
  return res.report.crashed > 0 ? kExitCrashed : kExitOk;
}

struct SlurmArgs {
  std::uint64_t tasks = 0;
  std::string out;
  int cpus = 1;
  std::string time_limit;
  std::string partition;
  std::uint64_t max_running = 0;
};

std::string self_exe() {
  std::error_code ec;
  const path p = vpfsim::fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("vpfsim") : p.string();
}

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

/// `vpfsim compare`: every (scenario, controller) pair over the same seeds, each an ordinary
/// resumable run in DIR/runs/<scenario>/<controller>/, then compare.csv, compare.md and
/// compare_success.svg from their summaries.
struct CompareArgs {
  std::string scenarios =
      "wall,dish,u_trap,clutter,narrow_passage,transfer_1,transfer_2,"
      "transfer_3,dynamic_obstacle";
  std::string controllers = "vpf,vpf-reactive,vpf-paper,vpf-kt0,apf,agv";
  std::string seeds = "0:100";
  std::vector<std::string> sets;
  int jobs = 0;
  std::string out;
  bool quiet = false;
};

std::vector<std::string> split_list(const std::string& s, const char* what) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::string item =
        s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) {
      throw vpfsim::UsageError(std::string(what) + ": empty item in '" + s + "'");
    }
    if (std::find(out.begin(), out.end(), item) != out.end()) {
      throw vpfsim::UsageError(std::string(what) + ": '" + item + "' listed twice");
    }
    out.push_back(item);
    if (comma == std::string::npos) {
      break;
    }
    start = comma + 1;
  }
  return out;
}

int compare_command(const CompareArgs& c, const std::vector<std::string>& argv) {
  if (c.out.empty()) {
    throw vpfsim::UsageError("compare needs --out DIR");
  }
  const auto scenarios = split_list(c.scenarios, "--scenarios");
  const auto controllers = split_list(c.controllers, "--controllers");
  const auto known = vpf::sim::controller_names();
  for (const auto& ctl : controllers) {
    if (std::find(known.begin(), known.end(), ctl) == known.end()) {
      throw vpfsim::UsageError("--controllers: unknown controller '" + ctl + "'");
    }
  }
  // every scenario must load (with the overrides) before anything runs or is written; agv
  // runs only where some robot has a route or a goal (else it would "succeed" doing nothing)
  std::vector<std::string> no_agv;
  for (const auto& sc : scenarios) {
    const auto overrides = parse_sets(c.sets);
    const auto loaded = vpf::sim::load_scenario(sc, overrides, controllers.front());
    const auto& robots = loaded.robots;
    if (std::none_of(robots.begin(), robots.end(), [](const vpf::sim::RobotSpec& r) {
          return r.has_goal || r.route.size() >= 2;
        })) {
      no_agv.push_back(sc);
    }
  }
  (void)vpfsim::parse_seed_spec(c.seeds);
  const path out(c.out);
  std::vector<vpfsim::PairStats> pairs;
  int worst = kExitOk;
  for (const auto& sc : scenarios) {
    for (const auto& ctl : controllers) {
      if (ctl == "agv" && std::find(no_agv.begin(), no_agv.end(), sc) != no_agv.end()) {
        if (!c.quiet) {
          std::cerr << "vpfsim compare: " << sc << " / agv skipped (no route and no goal)\n";
        }
        continue;
      }
      const path dir = out / "runs" / sc / ctl;
      RunArgs ra;
      ra.scenario = sc;
      ra.seeds = c.seeds;
      ra.controller = ctl;
      ra.sets = c.sets;
      ra.no_trajectories = true;
      MainOptions mo;
      mo.jobs = c.jobs;
      mo.out = dir.string();
      mo.quiet = true;
      mo.resume = !vpfsim::is_missing_or_empty(dir);
      if (!c.quiet) {
        std::cerr << "vpfsim compare: " << sc << " / " << ctl << (mo.resume ? " (resume)" : "")
                  << "\n";
      }
      std::vector<std::string> pair_argv = {argv.empty() ? "vpfsim" : argv[0],
                                            "--scenario",
                                            sc,
                                            "--seeds",
                                            c.seeds,
                                            "--controller",
                                            ctl,
                                            "--no-trajectories",
                                            "--out",
                                            dir.string()};
      const int rc = run_command(ra, mo, pair_argv);
      worst = std::max(worst, rc);
      const auto summary = vpfsim::read_file(dir / "summary.csv");
      const auto robots = vpfsim::read_file(dir / "robots.csv");
      if (!summary || !robots) {
        throw vpfsim::IoError("compare: " + dir.string() + " has no summary.csv/robots.csv");
      }
      pairs.push_back(vpfsim::pair_stats(sc, ctl, *summary, *robots));
    }
  }
  const std::string note = "Seeds " + c.seeds + " for every pair" +
                           (c.sets.empty() ? std::string() : ", with --set overrides") +
                           ". Produced by: " + shell_words(argv);
  vpfsim::atomic_write(out / "compare.csv", vpfsim::compare_csv(pairs));
  vpfsim::atomic_write(out / "compare.md", vpfsim::compare_md(pairs, note));
  vpfsim::atomic_write(out / "compare_success.svg", vpfsim::compare_svg(pairs));
  if (!c.quiet) {
    std::cout << vpfsim::compare_md(pairs, note) << "files: " << (out / "compare.csv").string()
              << ", compare.md, compare_success.svg\n";
  }
  return worst;
}

/// The scenario a run directory was made from: reloaded from its manifest (argument,
/// overrides, controller) and checked against the recorded hash.
vpf::sim::Scenario scenario_of_run(const path& dir) {
  const auto text = vpfsim::read_file(dir / "manifest.json");
  if (!text) {
    throw vpfsim::UsageError("--run " + dir.string() + ": no manifest.json (not a vpfsim run?)");
  }
  const auto m = vpfsim::Json::parse(*text);
  const vpfsim::Json* sc = m ? m->get("scenario") : nullptr;
  const vpfsim::Json* source = sc ? sc->get("source") : nullptr;
  const vpfsim::Json* hash = sc ? sc->get("hash") : nullptr;
  if (source == nullptr || hash == nullptr) {
    throw vpfsim::UsageError("--run " + dir.string() + ": manifest.json has no scenario");
  }
  std::vector<std::pair<std::string, std::string>> overrides;
  if (const vpfsim::Json* ov = m->get("overrides"); ov != nullptr && ov->is_array()) {
    for (std::size_t i = 0; i < ov->size(); ++i) {
      const vpfsim::Json* k = ov->at(i).get("key");
      const vpfsim::Json* v = ov->at(i).get("value");
      if (k != nullptr && v != nullptr) {
        overrides.emplace_back(k->text(), v->text());
      }
    }
  }
  const vpfsim::Json* ctl = m->get("controller");
  vpf::sim::Scenario s =
      vpf::sim::load_scenario(source->text(), overrides, ctl != nullptr ? ctl->text() : "");
  if (vpfsim::fnv1a64(vpf::sim::canonical_text(s)) != hash->text()) {
    std::cerr << "vpfsim: warning: " << source->text()
              << " changed since the run; the picture shows the scenario as it is now\n";
  }
  return s;
}

/// DIR/pictures/seed_NNNNNN.svg of one seed of a run (trajectory and robots rows from DIR).
std::string seed_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed) {
  const std::string id = vpfsim::seed_stem(seed);
  const path traj = dir / "trajectories" / (id + ".csv");
  if (!vpfsim::fs::exists(traj)) {
    throw vpfsim::UsageError(traj.string() + " does not exist (run without --no-trajectories?)");
  }
  vpf::sim::RenderOptions o;
  o.seed = seed;
  return vpf::sim::render_trajectories_svg(
      sc, vpf::sim::read_trajectory_csv(traj.string()),
      vpf::sim::read_robots_csv((dir / "robots.csv").string(), seed), o);
}

struct RenderArgs {
  std::string run;
  std::string seed;  ///< "" = the first seed with a trajectory
  std::string out;
  bool animate = false;
  bool rays = false;
};

int render_command(const RenderArgs& a) {
  const path dir(a.run);
  const vpf::sim::Scenario sc = scenario_of_run(dir);
  std::uint64_t seed = 0;
  if (!a.seed.empty()) {
    const auto s = vpfsim::parse_u64(a.seed);
    if (!s) {
      throw vpfsim::UsageError("--seed '" + a.seed + "' is not a seed (a non-negative integer)");
    }
    seed = *s;
  } else {
    // the smallest seed that has a trajectory (by number: seed_1000000 comes after
    // seed_999999, and a seed of more than 6 digits keeps all of them)
    std::optional<std::uint64_t> first;
    for (const auto& name : vpfsim::list_names(dir / "trajectories", "seed_", ".csv")) {
      const auto s = vpfsim::parse_seed_file_name(name, ".csv");
      if (s && (!first || *s < *first)) {
        first = s;
      }
    }
    if (!first) {
      throw vpfsim::UsageError(a.run + " has no trajectories (run without --no-trajectories)");
    }
    seed = *first;
  }
  std::string doc;
  if (a.animate) {
    const std::string id = vpfsim::seed_stem(seed);
    const auto traj =
        vpf::sim::read_trajectory_csv((dir / "trajectories" / (id + ".csv")).string());
    const auto robots = vpf::sim::read_robots_csv((dir / "robots.csv").string(), seed);
    vpf::sim::RenderOptions o;
    o.seed = seed;
    o.rays = a.rays;
    const bool html = a.out.size() > 5 && a.out.substr(a.out.size() - 5) == ".html";
    doc = html ? vpf::sim::render_animation_html(sc, traj, robots, o)
               : vpf::sim::render_animation_svg(sc, traj, robots, o);
  } else {
    doc = seed_picture(sc, dir, seed);
  }
  vpfsim::atomic_write(a.out, doc);
  std::cout << a.out << "\n";
  return kExitOk;
}

struct FieldArgs {
  std::string scenario;
  std::string flow;
  int robot = 0;
  double time_s = 0;
  double cell_m = 0.25;
  std::vector<std::string> sets;
  std::string out;
};

int field_command(const FieldArgs& a) {
  if (a.scenario.empty() == a.flow.empty()) {
    throw vpfsim::UsageError("field takes exactly one of --scenario NAME and --flow NAME");
  }
  std::string doc;
  if (!a.flow.empty()) {
    try {
      doc = vpf::sim::render_flow_svg(a.flow);
    } catch (const std::invalid_argument& e) {
      throw vpfsim::UsageError(std::string("--flow: ") + e.what());
    }
  } else {
    const auto overrides = parse_sets(a.sets);
    const vpf::sim::Scenario sc = vpf::sim::load_scenario(a.scenario, overrides);
    if (a.robot < 0 || a.robot >= static_cast<int>(sc.robots.size())) {
      throw vpfsim::UsageError("--robot must be in 0.." + std::to_string(sc.robots.size() - 1));
    }
    if (!(a.cell_m > 0.01) || !std::isfinite(a.cell_m)) {
      throw vpfsim::UsageError("--cell must be a finite spacing above 0.01 m");
    }
    if (!std::isfinite(a.time_s) || a.time_s < 0) {
      throw vpfsim::UsageError("--time must be a finite time >= 0 s");
    }
    vpf::sim::FieldOptions o;
    o.cell_m = a.cell_m;
    doc = vpf::sim::render_field_svg(sc, a.robot, a.time_s, o);
  }
  vpfsim::atomic_write(a.out, doc);
  std::cout << a.out << "\n";
  return kExitOk;
}

constexpr const char* kFooter =
    R"(Outputs (in DIR; default runs/<scenario>/<UTC timestamp>/, runs/<scenario>/latest -> it):
  summary.csv     one row per seed, sorted by seed (outcome success only when every robot succeeded)
  robots.csv      one row per (seed, robot) with its metrics
  trajectories/   seed_NNNNNN.csv, one row per (control tick, robot)
  seeds/          per-seed records; a seed is done when its record exists (used by --resume, merge)
  manifest.json   scenario (canonical, with overrides) and hash, seeds, controller, versions,
                  the binary's identity (version, commit, SHA-256 of the executable), the
                  outputs' SHA-256, host, start/end and per-seed wall time (docs/run-directory.md)
Columns carry units (_s, _m, _rad, _mps, _radps); time_s is simulated time. Numbers are
locale-independent and round-trip exactly. Same seed, same bytes: whatever --jobs or --shard.

Sharding: --shard K/N runs the seeds at positions K, K+N, K+2N, ... of the sorted seed list.
Inside a Slurm array task it defaults to (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) /
SLURM_ARRAY_TASK_COUNT; stepped or sparse arrays are refused. `vpfsim slurm` writes a submit
script; `vpfsim merge` combines shard directories into one run.

Exit status: 0 every seed reached an outcome (robot failures are data), 2 bad usage or bad
scenario (message on stderr, nothing written), 3 some seeds crashed (recorded as `crashed`),
1 anything else (I/O errors, a disk full). Stopped by SIGINT, SIGTERM or SIGHUP, vpfsim keeps
what is done, says how to continue (--resume), and ends by that same signal, so the shell
reports 128 + the signal: 130 (^C), 143 (kill), 129 (hang-up), and a script's loop stops too.

Examples:
  vpfsim --scenario narrow_passage
  vpfsim --scenario narrow_passage --seeds 0:1000 --jobs 8 --no-trajectories --out runs/np
  vpfsim --scenario narrow_passage --seeds 0:1000 --out runs/np --resume     # after a crash
  vpfsim --scenario my.toml --set controller.k_t=0.3 --controller vpf-reactive
  vpfsim slurm --scenario narrow_passage --seeds 0:10000 --tasks 100 --out /scratch/np | bash)";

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
                 "SLURM_CPUS_PER_TASK)")
      ->type_name("J");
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

  CLI::App* list =
      app.add_subcommand("list", "List the built-in scenarios with a one-line description");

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
  compare->add_option("--jobs,-j", cargs.jobs, "Seeds in parallel (default: the cores)")
      ->type_name("J");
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
  render->add_option("--out,-o", rargs.out, "Output file (.svg; .html with --animate)")
      ->required()
      ->type_name("FILE");
  render->add_flag("--animate", rargs.animate, "An animation instead of a still figure");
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
  field->add_option("--out,-o", fargs.out, "Output SVG")->required()->type_name("FILE");

  // the long explanation only under the top-level --help (set after the subcommands, which
  // would otherwise inherit it)
  app.footer(kFooter);
  merge->footer(
      "Inputs must be runs of one configuration; the campaign's seeds must all be "
      "present (exit 1 otherwise, nothing written).");
  slurm->footer(
      "Example: vpfsim slurm --scenario narrow_passage --seeds 0:10000 --tasks 100 "
      "--out /scratch/np > submit.sh && bash submit.sh");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(kExitUsage, std::string(e.what()) + " (see vpfsim --help)");
  }

  mo.out_given = out_option->count() > 0;
  try {
    const bool run_opts_given =
        !run.scenario.empty() || !run.seeds.empty() || !run.controller.empty() ||
        !run.sets.empty() || run.no_trajectories || mo.jobs != 0 || !mo.out.empty() || mo.resume ||
        mo.overwrite || !mo.shard.empty() || mo.quiet || mo.no_pictures;
    if ((list->parsed() || merge->parsed() || slurm->parsed() || compare->parsed() ||
         render->parsed() || field->parsed()) &&
        run_opts_given) {
      throw vpfsim::UsageError(
          "run options go without a subcommand (vpfsim --scenario ...); "
          "see vpfsim <subcommand> --help");
    }
    if (list->parsed()) {
      return list_command();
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
