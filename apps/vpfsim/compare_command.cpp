// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim compare`: every (scenario, controller) pair over the same seeds as ordinary
/// resumable runs, then compare.csv, compare.md and compare_success.svg (compare.hpp).

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/suggest.hpp>

#include "commands.hpp"
#include "compare.hpp"
#include "seeds.hpp"

namespace vpfsim::cli {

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

namespace {

/// One `--sweep KEY=a,b,c`: the key and its values, split at the commas outside brackets and
/// quotes (a value is a TOML value, so an array or a string may hold a comma).
struct Sweep {
  std::string key;
  std::vector<std::string> values;
};

Sweep parse_sweep(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw vpfsim::UsageError("--sweep '" + spec + "': expected KEY=a,b,c");
  }
  Sweep sw;
  sw.key = spec.substr(0, eq);
  std::string item;
  int depth = 0;
  char quote = 0;
  auto take = [&] {
    if (item.empty()) {
      throw vpfsim::UsageError("--sweep " + sw.key + ": empty value in '" + spec + "'");
    }
    if (std::find(sw.values.begin(), sw.values.end(), item) != sw.values.end()) {
      throw vpfsim::UsageError("--sweep " + sw.key + ": value '" + item + "' listed twice");
    }
    sw.values.push_back(item);
    item.clear();
  };
  for (std::size_t i = eq + 1; i < spec.size(); ++i) {
    const char ch = spec[i];
    if (quote != 0) {
      quote = ch == quote ? 0 : quote;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '[' || ch == '{') {
      ++depth;
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    } else if (ch == ',' && depth == 0) {
      take();
      continue;
    }
    item += ch;
  }
  take();
  return sw;
}

/// The grid of up to two sweeps: every combination, the first key varying slowest. One empty
/// point without --sweep.
std::vector<std::vector<std::pair<std::string, std::string>>> sweep_grid(
    const std::vector<Sweep>& sweeps) {
  std::vector<std::vector<std::pair<std::string, std::string>>> grid(1);
  for (const auto& sw : sweeps) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& point : grid) {
      for (const auto& v : sw.values) {
        auto p = point;
        p.emplace_back(sw.key, v);
        next.push_back(std::move(p));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

/// The run directory name of a sweep point: "key=value[,key=value]", with every character a
/// file name should not carry replaced by '_'.
std::string point_dir_name(const std::vector<std::pair<std::string, std::string>>& point) {
  std::string name;
  for (const auto& kv : point) {
    name += (name.empty() ? "" : ",") + kv.first + "=" + kv.second;
  }
  for (char& ch : name) {
    const bool ok = std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '.' || ch == '_' ||
                    ch == '-' || ch == '+' || ch == '=' || ch == ',';
    ch = ok ? ch : '_';
  }
  return name;
}

/// One pair of a compare: a scenario, a controller and a sweep point, in its own run directory.
struct PairJob {
  std::string scenario;
  std::string controller;
  std::vector<std::pair<std::string, std::string>> point;
  path dir;
};

}  // namespace

int compare_command(const CompareArgs& c, const std::vector<std::string>& argv) {
  if (c.out.empty()) {
    throw vpfsim::UsageError("compare needs --out DIR");
  }
  const auto scenarios = split_list(c.scenarios, "--scenarios");
  const auto controllers = split_list(c.controllers, "--controllers");
  const auto known = vpf::sim::controller_names();
  for (const auto& ctl : controllers) {
    if (std::find(known.begin(), known.end(), ctl) == known.end()) {
      throw vpfsim::UsageError("--controllers: unknown controller '" + ctl + "'" +
                               vpf::sim::did_you_mean(ctl, known));
    }
  }
  std::vector<std::string> sweep_specs = c.sweeps;
  if (!c.labels.empty()) {
    // the scan labels compared as a sweep of the key (each value a TOML string)
    std::string spec = "sensor.labels=";
    for (const auto& label : split_list(c.labels, "--labels")) {
      spec += (spec.back() == '=' ? "\"" : ",\"") + label + "\"";
    }
    sweep_specs.push_back(spec);
  }
  if (sweep_specs.size() > 2) {
    throw vpfsim::UsageError(
        "--sweep: at most two keys (a grid of two parameters; --labels is one)");
  }
  const auto overrides = parse_sets(c.sets);
  std::vector<Sweep> sweeps;
  for (const auto& spec : sweep_specs) {
    Sweep sw = parse_sweep(spec);
    for (const auto& other : sweeps) {
      if (other.key == sw.key) {
        throw vpfsim::UsageError("--sweep " + sw.key + " is given twice");
      }
    }
    for (const auto& kv : overrides) {
      if (kv.first == sw.key) {
        throw vpfsim::UsageError("--sweep " + sw.key + " is also set by --set " + sw.key);
      }
    }
    sweeps.push_back(std::move(sw));
  }
  const auto grid = sweep_grid(sweeps);
  // every scenario must load at every sweep point (with the overrides) before anything runs or
  // is written; agv runs only where some robot has a route or a goal (else it would "succeed"
  // doing nothing)
  std::vector<std::string> no_agv;
  std::set<std::string> continuous;  // scenarios that are continuous missions (issue #20)
  for (const auto& sc : scenarios) {
    for (const auto& point : grid) {
      auto with_point = overrides;
      with_point.insert(with_point.end(), point.begin(), point.end());
      const auto loaded = vpf::sim::load_scenario(sc, with_point, controllers.front());
      if (loaded.termination.mode == vpf::sim::Termination::Mode::kContinuous) {
        continuous.insert(sc);
      }
      const auto& robots = loaded.robots;
      if (std::none_of(robots.begin(), robots.end(), [](const vpf::sim::RobotSpec& r) {
            return r.has_goal || r.route.size() >= 2;
          })) {
        if (std::find(no_agv.begin(), no_agv.end(), sc) == no_agv.end()) {
          no_agv.push_back(sc);
        }
      }
    }
  }
  (void)vpfsim::parse_seed_spec(c.seeds);
  const path out(c.out);
  // the pairs, counted before the first runs (the progress says "pair k/N")
  std::vector<std::string> point_dirs;
  for (const auto& point : grid) {
    std::string name = point_dir_name(point);
    for (int n = 2; std::find(point_dirs.begin(), point_dirs.end(), name) != point_dirs.end();
         ++n) {
      name = point_dir_name(point) + "~" + std::to_string(n);
    }
    point_dirs.push_back(name);
  }
  std::vector<PairJob> jobs;
  for (const auto& sc : scenarios) {
    for (const auto& ctl : controllers) {
      if (ctl == "agv" && std::find(no_agv.begin(), no_agv.end(), sc) != no_agv.end()) {
        if (!c.quiet) {
          std::cerr << "vpfsim compare: " << sc << " / agv skipped (no route and no goal)\n";
        }
        continue;
      }
      for (std::size_t k = 0; k < grid.size(); ++k) {
        path dir = out / "runs" / sc / ctl;
        if (!sweeps.empty()) {
          dir /= point_dirs[k];
        }
        jobs.push_back(PairJob{sc, ctl, grid[k], dir});
      }
    }
  }
  std::vector<vpfsim::PairStats> pairs;
  int worst = kExitOk;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const PairJob& job = jobs[j];
    std::string name = job.scenario + " / " + job.controller;
    for (const auto& kv : job.point) {
      name += ", " + kv.first + "=" + kv.second;
    }
    RunArgs ra;
    ra.scenario = job.scenario;
    ra.seeds = c.seeds;
    ra.controller = job.controller;
    ra.sets = c.sets;
    for (const auto& kv : job.point) {
      ra.sets.push_back(kv.first + "=" + kv.second);
    }
    ra.no_trajectories = true;
    MainOptions mo;
    mo.jobs = c.jobs;
    mo.threads = c.threads;
    mo.out = job.dir.string();
    mo.quiet = c.quiet;
    mo.table = false;  // compare prints its own table
    mo.progress_label =
        "pair " + std::to_string(j + 1) + "/" + std::to_string(jobs.size()) + " " + name + ": ";
    mo.resume = !vpfsim::is_missing_or_empty(job.dir);
    if (!c.quiet) {
      std::cerr << "vpfsim compare: pair " << j + 1 << "/" << jobs.size() << ": " << name
                << (mo.resume ? " (resume)" : "") << "\n";
    }
    std::vector<std::string> pair_argv = {argv.empty() ? "vpfsim" : argv[0],
                                          "--scenario",
                                          job.scenario,
                                          "--seeds",
                                          c.seeds,
                                          "--controller",
                                          job.controller};
    for (const auto& set : ra.sets) {
      pair_argv.emplace_back("--set");
      pair_argv.push_back(set);
    }
    pair_argv.insert(pair_argv.end(), {"--no-trajectories", "--out", job.dir.string()});
    const int rc = run_command(ra, mo, pair_argv);
    worst = std::max(worst, rc);
    const auto summary = vpfsim::read_file(job.dir / "summary.csv");
    const auto robots = vpfsim::read_file(job.dir / "robots.csv");
    if (!summary || !robots) {
      throw vpfsim::IoError("compare: " + job.dir.string() + " has no summary.csv/robots.csv");
    }
    pairs.push_back(vpfsim::pair_stats(job.scenario, job.controller, *summary, *robots));
    pairs.back().sweep = job.point;
    pairs.back().continuous = continuous.count(job.scenario) > 0;
  }
  const std::string note = "Seeds " + c.seeds + " for every pair" +
                           (c.sets.empty() ? std::string() : ", with --set overrides") +
                           ". Produced by: " + shell_words(argv);
  vpfsim::atomic_write(out / "compare.csv", vpfsim::compare_csv(pairs));
  vpfsim::atomic_write(out / "compare.md", vpfsim::compare_md(pairs, note));
  // the bar chart: with --sweep a bar per controller and sweep point
  std::vector<vpfsim::PairStats> bars = pairs;
  for (auto& b : bars) {
    for (const auto& kv : b.sweep) {
      b.controller += ", " + kv.first + "=" + kv.second;
    }
  }
  vpfsim::atomic_write(out / "compare_success.svg", vpfsim::compare_svg(bars));
  std::string files = (out / "compare.csv").string() + ", compare.md, compare_success.svg";
  if (!sweeps.empty()) {
    vpfsim::atomic_write(out / "compare_sweep.svg", vpfsim::compare_sweep_svg(pairs));
    files += ", compare_sweep.svg";
  }
  if (!c.quiet) {
    std::cout << vpfsim::compare_md(pairs, note) << "files: " << files << "\n";
  }
  return worst;
}

}  // namespace vpfsim::cli
