// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim compare`: every (scenario, controller) pair over the same seeds as ordinary
/// resumable runs, then compare.csv, compare.md and compare_success.svg (compare.hpp).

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

}  // namespace vpfsim::cli
