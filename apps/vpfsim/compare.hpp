// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// `vpfsim compare` (issue #8): statistics of (scenario, controller) pairs run over the same
/// seeds, read back from each pair's summary.csv / robots.csv, and their reports:
/// compare.csv (one row per pair), compare.md (a readable table) and a bar chart of success
/// rates with their 95 % Wilson intervals (SVG).

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "csv.hpp"
#include "report.hpp"

namespace vpfsim {

/// Outcomes in a fixed column order (every one gets a column, also when zero). compare.csv
/// keeps the first kOutcomeColumnsBefore17 where issue #8 put them and appends the others at
/// its end (issue #17: circulation_failed).
inline const std::vector<std::string>& outcome_names() {
  static const std::vector<std::string> k = {"success", "stuck",   "collision",
                                             "timeout", "crashed", "circulation_failed"};
  return k;
}

inline constexpr std::size_t kOutcomeColumnsBefore17 = 5;

/// method.md §5.3's stuck rule: still (within stuck_distance) this long while not done, in any
/// mode. Runs use their scenario's stuck_time (20 s) with circulation and an AGV's safety stop
/// exempt; compare reports the seeds that pass under both rules (issue #17).
inline constexpr double kMethodStuckTime_s = 10.0;

/// Statistics of one (scenario, controller) pair.
struct PairStats {
  std::string scenario;
  std::string controller;
  int seeds = 0;
  int successes = 0;
  double success_rate = 0;
  double wilson_low = 0, wilson_high = 0;  ///< 95 % Wilson score interval of the rate
  std::map<std::string, int> outcomes;
  double time_median_s = std::numeric_limits<double>::quiet_NaN();  ///< successful seeds
  double time_p95_s = std::numeric_limits<double>::quiet_NaN();
  double min_clearance_m = std::numeric_limits<double>::infinity();
  int collisions = 0;
  double path_length_mean_m = std::numeric_limits<double>::quiet_NaN();  ///< per seed, all robots
  int pallets_delivered = 0;
  int pallets = 0;  ///< robots that carried one
  /// Mean over the robots of non-crashed seeds of the time each waited (stopped, not done).
  double waiting_mean_s = std::numeric_limits<double>::quiet_NaN();
  int blocked_runs = 0;    ///< seeds in which at least one robot was blocked
  int blocked_robots = 0;  ///< (seed, robot) pairs that were blocked
  /// Seeds in which a robot was still for kMethodStuckTime_s while not done (stuck by §5.3).
  int still_runs = 0;
  /// Successful seeds that are not still_runs: the success count under §5.3's stuck rule.
  int successes_method_stuck = 0;
  double method_stuck_low = 0, method_stuck_high = 0;  ///< its 95 % Wilson interval
};

/// 95 % Wilson score interval of k successes in n trials (z = 1.96); [0, 0] for n = 0.
inline void wilson_interval(int k, int n, double& low, double& high) {
  if (n <= 0) {
    low = high = 0;
    return;
  }
  const double z = 1.959963984540054;
  const double nn = n;
  const double p = k / nn;
  const double den = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / den;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / den;
  low = std::max(0.0, centre - half);
  high = std::min(1.0, centre + half);
}

namespace detail {

inline std::vector<std::vector<std::string>> read_table(std::string_view text,
                                                        std::string_view expect_header,
                                                        const std::string& what) {
  const auto lines = split_lines(text, nullptr);
  if (lines.empty() || lines[0] != expect_header) {
    throw std::runtime_error(what + ": not a vpfsim table (header differs)");
  }
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto f = split_csv_line(lines[i]);
    if (!f) {
      throw std::runtime_error(what + ":" + std::to_string(i + 1) + ": bad CSV line");
    }
    rows.push_back(std::move(*f));
  }
  return rows;
}

inline double num_or_nan(const std::string& s) {
  const auto v = parse_double(s);
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail

/// Statistics from one pair's summary.csv and robots.csv texts (as vpfsim writes them).
inline PairStats pair_stats(const std::string& scenario, const std::string& controller,
                            std::string_view summary_csv, std::string_view robots_csv) {
  PairStats s;
  s.scenario = scenario;
  s.controller = controller;
  for (const auto& o : outcome_names()) {
    s.outcomes[o] = 0;
  }
  const auto rows = detail::read_table(summary_csv, kSummaryHeader, scenario + "/" + controller);
  const auto robots = detail::read_table(robots_csv, kRobotsHeader, scenario + "/" + controller);
  std::vector<std::string> still_seeds;  // seeds with a robot still for kMethodStuckTime_s
  for (const auto& r : robots) {
    const double still = detail::num_or_nan(r.at(18));  // empty for a crashed seed
    if (still >= kMethodStuckTime_s - 1e-9 &&
        std::find(still_seeds.begin(), still_seeds.end(), r.at(0)) == still_seeds.end()) {
      still_seeds.push_back(r.at(0));
    }
  }
  s.still_runs = static_cast<int>(still_seeds.size());
  std::vector<double> times;
  double path_sum = 0;
  int path_n = 0;
  for (const auto& r : rows) {
    ++s.seeds;
    const std::string& outcome = r.at(1);
    ++s.outcomes[outcome];
    if (outcome == "success") {
      ++s.successes;
      times.push_back(detail::num_or_nan(r.at(2)));
      const bool still =
          std::find(still_seeds.begin(), still_seeds.end(), r.at(0)) != still_seeds.end();
      s.successes_method_stuck += still ? 0 : 1;
    }
    if (outcome == "crashed") {
      continue;
    }
    s.collisions += parse_int(r.at(3)).value_or(0);
    const double c = detail::num_or_nan(r.at(4));
    if (std::isfinite(c)) {
      s.min_clearance_m = std::min(s.min_clearance_m, c);
    }
    const double pl = detail::num_or_nan(r.at(5));
    if (std::isfinite(pl)) {
      path_sum += pl;
      ++path_n;
    }
    s.pallets_delivered += parse_int(r.at(6)).value_or(0);
    s.blocked_runs += parse_int(r.at(15)).value_or(0) > 0 ? 1 : 0;
  }
  // every robot carries one pallet in the missions
  s.pallets = static_cast<int>(robots.size());
  double wait_sum = 0;
  int wait_n = 0;
  for (const auto& r : robots) {
    const double w = detail::num_or_nan(r.at(16));  // empty for a crashed seed
    if (std::isfinite(w)) {
      wait_sum += w;
      ++wait_n;
    }
    s.blocked_robots += parse_int(r.at(17)).value_or(0);
  }
  if (wait_n > 0) {
    s.waiting_mean_s = wait_sum / wait_n;
  }
  s.success_rate = s.seeds > 0 ? s.successes / static_cast<double>(s.seeds) : 0;
  wilson_interval(s.successes, s.seeds, s.wilson_low, s.wilson_high);
  wilson_interval(s.successes_method_stuck, s.seeds, s.method_stuck_low, s.method_stuck_high);
  if (!times.empty()) {
    s.time_median_s = percentile(times, 50);
    s.time_p95_s = percentile(times, 95);
  }
  if (path_n > 0) {
    s.path_length_mean_m = path_sum / path_n;
  }
  return s;
}

/// compare.csv: one row per pair, in the order given.
inline std::string compare_csv(const std::vector<PairStats>& pairs) {
  CsvRow h;
  h.str("scenario").str("controller").str("seeds").str("successes").str("success_rate");
  h.str("success_low95").str("success_high95");
  const auto& outcomes = outcome_names();
  for (std::size_t i = 0; i < kOutcomeColumnsBefore17; ++i) {
    h.str(outcomes[i]);
  }
  h.str("time_median_s").str("time_p95_s").str("min_clearance_m").str("collisions");
  h.str("path_length_mean_m").str("pallets_delivered").str("pallets");
  h.str("waiting_mean_s").str("blocked_runs").str("blocked_robots");
  for (std::size_t i = kOutcomeColumnsBefore17; i < outcomes.size(); ++i) {
    h.str(outcomes[i]);
  }
  h.str("still_runs").str("successes_method_stuck");
  h.str("method_stuck_low95").str("method_stuck_high95");
  std::string out = h.line() + "\n";
  for (const auto& p : pairs) {
    CsvRow r;
    r.str(p.scenario).str(p.controller).integer(p.seeds).integer(p.successes);
    r.num(p.success_rate).num(p.wilson_low).num(p.wilson_high);
    for (std::size_t i = 0; i < kOutcomeColumnsBefore17; ++i) {
      r.integer(p.outcomes.at(outcomes[i]));
    }
    r.num(p.time_median_s).num(p.time_p95_s).num(p.min_clearance_m).integer(p.collisions);
    r.num(p.path_length_mean_m).integer(p.pallets_delivered).integer(p.pallets);
    r.num(p.waiting_mean_s).integer(p.blocked_runs).integer(p.blocked_robots);
    for (std::size_t i = kOutcomeColumnsBefore17; i < outcomes.size(); ++i) {
      r.integer(p.outcomes.at(outcomes[i]));
    }
    r.integer(p.still_runs).integer(p.successes_method_stuck);
    r.num(p.method_stuck_low).num(p.method_stuck_high);
    out += r.line() + "\n";
  }
  return out;
}

/// compare.md: a Markdown table for people (and the README). Waiting: mean per robot of the
/// time stopped while not done (an AGV's safety stop; |v| < 0.02 m/s for every controller);
/// blocked runs: seeds where a robot stopped for stuck_time at once or ended stopped; success
/// with §5.3 stuck: the seeds that also pass method.md's stricter stuck rule (10 s still, in any
/// mode).
inline std::string compare_md(const std::vector<PairStats>& pairs, const std::string& seeds_note) {
  auto f = [](const char* spec, double x) {
    return std::isfinite(x) ? fmt(spec, x) : std::string("–");
  };
  std::string t =
      "| scenario | controller | success (95 % CI) | outcomes | time median / p95 [s] | "
      "min clearance [m] | collisions | pallets | waiting / robot [s] | blocked runs | "
      "success with §5.3 stuck (95 % CI) |\n";
  t += "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : pairs) {
    std::string outcomes;
    for (const auto& o : outcome_names()) {
      if (p.outcomes.at(o) > 0) {
        outcomes += (outcomes.empty() ? "" : ", ") + o + " " + std::to_string(p.outcomes.at(o));
      }
    }
    t += "| " + p.scenario + " | " + p.controller + " | " + std::to_string(p.successes) + "/" +
         std::to_string(p.seeds) + " (" + fmt("%.0f", 100 * p.wilson_low) + "–" +
         fmt("%.0f", 100 * p.wilson_high) + " %) | " + outcomes + " | " +
         f("%.1f", p.time_median_s) + " / " + f("%.1f", p.time_p95_s) + " | " +
         f("%.3f", p.min_clearance_m) + " | " + std::to_string(p.collisions) + " | " +
         std::to_string(p.pallets_delivered) + "/" + std::to_string(p.pallets) + " | " +
         f("%.1f", p.waiting_mean_s) + " | " + std::to_string(p.blocked_runs) + " | " +
         std::to_string(p.successes_method_stuck) + "/" + std::to_string(p.seeds) + " (" +
         fmt("%.0f", 100 * p.method_stuck_low) + "–" + fmt("%.0f", 100 * p.method_stuck_high) +
         " %) |\n";
  }
  t += "\n" + seeds_note + "\n";
  return t;
}

/// A grouped bar chart of success rates with Wilson intervals, one group per scenario.
inline std::string compare_svg(const std::vector<PairStats>& pairs) {
  std::vector<std::string> scenarios, controllers;
  for (const auto& p : pairs) {
    if (std::find(scenarios.begin(), scenarios.end(), p.scenario) == scenarios.end()) {
      scenarios.push_back(p.scenario);
    }
    if (std::find(controllers.begin(), controllers.end(), p.controller) == controllers.end()) {
      controllers.push_back(p.controller);
    }
  }
  // Okabe-Ito, colour-blind safe
  static const char* kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                   "#D55E00", "#56B4E9", "#F0E442", "#000000"};
  const double bar = 14, gap = 18, left = 60, top = 50, height = 240;
  const double group = bar * static_cast<double>(controllers.size()) + gap;
  const double width = left + group * static_cast<double>(scenarios.size()) + 20;
  const double legend_h = 22.0 * static_cast<double>((controllers.size() + 3) / 4);
  const double total_h = top + height + 90 + legend_h;
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt("%.0f", width) + "\" height=\"" +
       fmt("%.0f", total_h) + "\" viewBox=\"0 0 " + fmt("%.0f", width) + " " +
       fmt("%.0f", total_h) + "\" font-family=\"DejaVu Sans, sans-serif\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + fmt("%.0f", width / 2) +
       "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">Success rate per scenario and "
       "controller (95 % Wilson interval)</text>\n";
  for (int pct = 0; pct <= 100; pct += 25) {
    const double y = top + height * (1 - pct / 100.0);
    s += "<line x1=\"" + fmt("%.1f", left) + "\" x2=\"" + fmt("%.1f", width - 10) + "\" y1=\"" +
         fmt("%.1f", y) + "\" y2=\"" + fmt("%.1f", y) + "\" stroke=\"#ddd\"/>\n";
    s += "<text x=\"" + fmt("%.1f", left - 6) + "\" y=\"" + fmt("%.1f", y + 4) +
         "\" text-anchor=\"end\" font-size=\"11\">" + std::to_string(pct) + " %</text>\n";
  }
  for (std::size_t g = 0; g < scenarios.size(); ++g) {
    const double x0 = left + gap / 2 + group * static_cast<double>(g);
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const auto it = std::find_if(pairs.begin(), pairs.end(), [&](const PairStats& p) {
        return p.scenario == scenarios[g] && p.controller == controllers[c];
      });
      if (it == pairs.end()) {
        continue;
      }
      const double x = x0 + bar * static_cast<double>(c);
      const double h = height * it->success_rate;
      s += "<rect x=\"" + fmt("%.1f", x) + "\" y=\"" + fmt("%.1f", top + height - h) +
           "\" width=\"" + fmt("%.1f", bar - 2) + "\" height=\"" + fmt("%.1f", h) + "\" fill=\"" +
           kColours[c % 8] + "\"><title>" + it->scenario + " / " + it->controller + ": " +
           std::to_string(it->successes) + "/" + std::to_string(it->seeds) + "</title></rect>\n";
      const double xm = x + (bar - 2) / 2;
      s += "<line x1=\"" + fmt("%.1f", xm) + "\" x2=\"" + fmt("%.1f", xm) + "\" y1=\"" +
           fmt("%.1f", top + height * (1 - it->wilson_low)) + "\" y2=\"" +
           fmt("%.1f", top + height * (1 - it->wilson_high)) +
           "\" stroke=\"#333\" stroke-width=\"1.2\"/>\n";
    }
    const double xl = x0 + bar * static_cast<double>(controllers.size()) / 2;
    s += "<text x=\"" + fmt("%.1f", xl) + "\" y=\"" + fmt("%.1f", top + height + 14) +
         "\" font-size=\"11\" text-anchor=\"end\" transform=\"rotate(-35 " + fmt("%.1f", xl) + " " +
         fmt("%.1f", top + height + 14) + ")\">" + scenarios[g] + "</text>\n";
  }
  for (std::size_t c = 0; c < controllers.size(); ++c) {
    const double x = left + 140.0 * static_cast<double>(c % 4);
    const double y = top + height + 80 + 22.0 * static_cast<double>(c / 4);
    s += "<rect x=\"" + fmt("%.1f", x) + "\" y=\"" + fmt("%.1f", y - 10) +
         "\" width=\"12\" height=\"12\" fill=\"" + kColours[c % 8] + "\"/>\n";
    s += "<text x=\"" + fmt("%.1f", x + 18) + "\" y=\"" + fmt("%.1f", y) + "\" font-size=\"12\">" +
         controllers[c] + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace vpfsim
