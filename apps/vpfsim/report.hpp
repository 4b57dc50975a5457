// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The short human table vpfsim prints on stdout at the end of a run or merge.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "records.hpp"

namespace vpfsim {

/// Nearest-rank percentile (p in [0, 100]) of unsorted values; NaN when empty.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const std::size_t idx = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(idx, v.size() - 1)];
}

struct TableInput {
  std::string title;  ///< e.g. "narrow_passage, controller vpf"
  std::string out_dir;
  bool trajectories = true;
  double wall_s = 0;
  std::string wall_note;  ///< e.g. "2 jobs, 3 seeds resumed"
  std::string binary;     ///< BinaryIdentity::describe() of the binary that ran it ("" = none)
};

inline std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

/// The table (several lines, each ending in '\n').
inline std::string render_table(const TableInput& in, const std::vector<SeedRecord>& records) {
  std::map<std::string, int> outcomes;
  std::vector<double> success_times;
  int successes = 0, collisions = 0, seeds_with_collisions = 0;
  long long robots = 0, delivered = 0;
  double min_clear = std::nan("");
  std::uint64_t min_clear_seed = 0;
  for (const auto& r : records) {
    ++outcomes[r.outcome];
    if (r.outcome == "success") {
      ++successes;
      if (r.time_s) {
        success_times.push_back(*r.time_s);
      }
    }
    if (r.robots_succeeded) {
      robots += r.robots;
      delivered += *r.robots_succeeded;
    }
    if (r.collisions && *r.collisions > 0) {
      collisions += *r.collisions;
      ++seeds_with_collisions;
    }
    if (r.min_clearance_m && (std::isnan(min_clear) || *r.min_clearance_m < min_clear)) {
      min_clear = *r.min_clearance_m;
      min_clear_seed = r.seed;
    }
  }
  const std::size_t n = records.size();
  std::string t;
  t += "vpfsim: " + in.title + "\n";
  t += "  seeds          " + std::to_string(n) + "\n";
  t += "  success rate   " + std::to_string(successes) + "/" + std::to_string(n) +
       (n > 0 ? fmt(" (%.1f %%)", 100.0 * successes / static_cast<double>(n)) : std::string()) +
       "\n";
  // per robot: a seed of 1,000 robots fails when one of them does, which says little alone
  t += "  robots         " + std::to_string(delivered) + "/" + std::to_string(robots) +
       " succeeded" +
       (robots > 0 ? fmt(" (%.1f %%)",
                         100.0 * static_cast<double>(delivered) / static_cast<double>(robots))
                   : std::string()) +
       "\n";
  std::string oc;
  for (const auto& [k, v] : outcomes) {
    oc += (oc.empty() ? "" : ", ") + k + " " + std::to_string(v);
  }
  t += "  outcomes       " + (oc.empty() ? std::string("-") : oc) + "\n";
  if (success_times.empty()) {
    t += "  time (success) -\n";
  } else {
    double sum = 0;
    for (const double x : success_times) {
      sum += x;
    }
    t += "  time (success) mean " + fmt("%.2f", sum / static_cast<double>(success_times.size())) +
         " s, p95 " + fmt("%.2f", percentile(success_times, 95)) + " s (simulated)\n";
  }
  t += "  min clearance  " +
       (std::isnan(min_clear)
            ? std::string("-")
            : fmt("%.3f", min_clear) + " m (seed " + std::to_string(min_clear_seed) + ")") +
       "\n";
  t += "  collisions     " + std::to_string(collisions) + " in " +
       std::to_string(seeds_with_collisions) + " seed" + (seeds_with_collisions == 1 ? "" : "s") +
       "\n";
  t += "  wall time      " + fmt("%.1f", in.wall_s) + " s" +
       (in.wall_note.empty() ? std::string() : " (" + in.wall_note + ")") + "\n";
  if (!in.binary.empty()) {
    t += "  binary         " + in.binary + "\n";
  }
  t += "  files          " + in.out_dir + "/{summary.csv,robots.csv," +
       (in.trajectories ? "trajectories/," : "") + "manifest.json}\n";
  return t;
}

}  // namespace vpfsim
