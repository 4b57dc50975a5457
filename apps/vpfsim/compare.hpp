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
#include <utility>
#include <vector>

#include <vpf/sim/render.hpp>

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
  /// The point of a `--sweep` grid, (key, value) per swept key in the order given; empty
  /// without --sweep. Every pair of one compare has the same keys.
  std::vector<std::pair<std::string, std::string>> sweep;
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
  /// Mean over the non-crashed seeds of summary.csv's deliveries_per_hour (issue #20).
  double deliveries_per_hour_mean = std::numeric_limits<double>::quiet_NaN();
  /// The scenario is a continuous mission (compare.md then shows deliveries per hour).
  bool continuous = false;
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

/// `text` for a Markdown table cell: a '|' would end the cell.
inline std::string md_cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  }
  return out;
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
  double per_hour_sum = 0;
  int per_hour_n = 0;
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
    const double per_hour = detail::num_or_nan(r.at(18));
    if (std::isfinite(per_hour)) {
      per_hour_sum += per_hour;
      ++per_hour_n;
    }
  }
  if (per_hour_n > 0) {
    s.deliveries_per_hour_mean = per_hour_sum / per_hour_n;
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
  h.str("deliveries_per_hour_mean");  // issue #20
  // with --sweep: one more column per swept key, named by the key (issue #26)
  if (!pairs.empty()) {
    for (const auto& kv : pairs.front().sweep) {
      h.str(kv.first);
    }
  }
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
    r.num(p.deliveries_per_hour_mean);
    for (const auto& kv : p.sweep) {
      r.str(kv.second);
    }
    out += r.line() + "\n";
  }
  return out;
}

/// compare.md: a Markdown table for people (and the README). Waiting: mean per robot of the
/// time stopped while not done (an AGV's safety stop; |v| < 0.02 m/s for every controller);
/// blocked runs: seeds where a robot stopped for stuck_time at once or ended stopped; success
/// with §5.3 stuck: the seeds that also pass method.md's stricter stuck rule (10 s still, in any
/// mode). Where a pair is a continuous mission, a last column has its mean deliveries per hour.
inline std::string compare_md(const std::vector<PairStats>& pairs, const std::string& seeds_note) {
  auto f = [](const char* spec, double x) {
    return std::isfinite(x) ? fmt(spec, x) : std::string("–");
  };
  // with --sweep, the swept keys follow the controller
  std::string keys, rule;
  if (!pairs.empty()) {
    for (const auto& kv : pairs.front().sweep) {
      keys += " " + kv.first + " |";
      rule += "---|";
    }
  }
  const bool per_hour = std::any_of(pairs.begin(), pairs.end(), [](const PairStats& p) {
    return p.continuous;
  });
  std::string t = "| scenario | controller |" + keys +
                  " success (95 % CI) | outcomes | time median / p95 [s] | "
                  "min clearance [m] | collisions | pallets | waiting / robot [s] | blocked runs | "
                  "success with §5.3 stuck (95 % CI) |" +
                  (per_hour ? " deliveries / h |" : "") + "\n";
  t +=
      "|---|---|" + rule + "---|---|---|---|---|---|---|---|---|" + (per_hour ? "---|" : "") + "\n";
  for (const auto& p : pairs) {
    std::string values;
    for (const auto& kv : p.sweep) {
      values += " " + detail::md_cell(kv.second) + " |";
    }
    std::string outcomes;
    for (const auto& o : outcome_names()) {
      if (p.outcomes.at(o) > 0) {
        outcomes += (outcomes.empty() ? "" : ", ") + o + " " + std::to_string(p.outcomes.at(o));
      }
    }
    t += "| " + p.scenario + " | " + p.controller + " |" + values + " " +
         std::to_string(p.successes) + "/" + std::to_string(p.seeds) + " (" +
         fmt("%.0f", 100 * p.wilson_low) + "–" + fmt("%.0f", 100 * p.wilson_high) + " %) | " +
         outcomes + " | " + f("%.1f", p.time_median_s) + " / " + f("%.1f", p.time_p95_s) + " | " +
         f("%.3f", p.min_clearance_m) + " | " + std::to_string(p.collisions) + " | " +
         std::to_string(p.pallets_delivered) + "/" + std::to_string(p.pallets) + " | " +
         f("%.1f", p.waiting_mean_s) + " | " + std::to_string(p.blocked_runs) + " | " +
         std::to_string(p.successes_method_stuck) + "/" + std::to_string(p.seeds) + " (" +
         fmt("%.0f", 100 * p.method_stuck_low) + "–" + fmt("%.0f", 100 * p.method_stuck_high) +
         " %) |" + (per_hour ? " " + f("%.0f", p.deliveries_per_hour_mean) + " |" : "") + "\n";
  }
  t += "\n" + seeds_note + "\n";
  return t;
}

/// Width of `text` at `font_px` in DejaVu Sans, estimated on the safe side (0.62 em a character:
/// the font's average is below that for the names and titles drawn here).
inline double text_width(std::string_view text, double font_px) {
  return 0.62 * font_px * static_cast<double>(text.size());
}

namespace detail {

inline const char* chart_colour(std::size_t i) {
  // Okabe-Ito (colour-blind safe), then four of Tol's muted set: the default list has ten
  static const char* kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                   "#D55E00", "#56B4E9", "#F0E442", "#000000",
                                   "#882255", "#44AA99", "#999933", "#888888"};
  return kColours[i % 12];
}

/// Where each legend entry goes: (x, row), entries of `swatch_px` + text flowing into rows
/// that fit between `left` and `width` - 20 px. The number of rows is the last row + 1.
inline std::vector<std::pair<double, double>> legend_flow(const std::vector<std::string>& names,
                                                          double left, double width,
                                                          double swatch_px) {
  std::vector<std::pair<double, double>> at;
  double x = left, row = 0;
  for (const auto& name : names) {
    const double w = swatch_px + text_width(name, 12) + 24;
    if (x > left && x + w > width - 20) {
      x = left;
      ++row;
    }
    at.emplace_back(x, row);
    x += w;
  }
  return at;
}

/// The opening of a chart: the XML declaration, the <svg> element, a white ground, the title.
inline std::string chart_open(double width, double height, const std::string& title) {
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + fmt("%.0f", width) + "\" height=\"" +
       fmt("%.0f", height) + "\" viewBox=\"0 0 " + fmt("%.0f", width) + " " + fmt("%.0f", height) +
       "\" font-family=\"DejaVu Sans, sans-serif\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + fmt("%.0f", width / 2) +
       "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">" + vpf::sim::xml_escape(title) +
       "</text>\n";
  return s;
}

/// Grid lines and labels at 0, 25, ..., 100 % of a rate axis `height` px tall from `top`.
inline std::string chart_percent_grid(double left, double plot_w, double top, double height) {
  std::string s;
  for (int pct = 0; pct <= 100; pct += 25) {
    const double y = top + height * (1 - pct / 100.0);
    s += "<line x1=\"" + fmt("%.1f", left) + "\" x2=\"" + fmt("%.1f", left + plot_w) + "\" y1=\"" +
         fmt("%.1f", y) + "\" y2=\"" + fmt("%.1f", y) + "\" stroke=\"#ddd\"/>\n";
    s += "<text x=\"" + fmt("%.1f", left - 6) + "\" y=\"" + fmt("%.1f", y + 4) +
         "\" text-anchor=\"end\" font-size=\"11\">" + std::to_string(pct) + " %</text>\n";
  }
  return s;
}

}  // namespace detail

/// A grouped bar chart of success rates with Wilson intervals, one group per scenario. It sizes
/// itself to its content: at least 500 px wide, wide enough for the title, the bars and a
/// legend that wraps into as many rows as it needs, tall enough for the slanted scenario names.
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
  const std::string title = "Success rate per scenario and controller (95 % Wilson interval)";
  constexpr double kBar = 14, kGap = 18, kTop = 50, kHeight = 240, kMargin = 20;
  constexpr double kLabelPx = 11, kSlant = 0.5735764363510462;  // sin 35°
  const double group = kBar * static_cast<double>(controllers.size()) + kGap;
  // the slanted scenario names reach left of their group and below the axis
  double label_len = 0;
  for (const auto& sc : scenarios) {
    label_len = std::max(label_len, text_width(sc, kLabelPx));
  }
  const double first_centre = kGap / 2 + kBar * static_cast<double>(controllers.size()) / 2;
  const double min_left = std::max(60.0, kMargin + label_len * 0.8191520442889918 - first_centre);
  const double plot_w = group * static_cast<double>(scenarios.size());
  const double width =
      std::max({500.0, min_left + plot_w + kMargin, text_width(title, 16) + 2 * kMargin});
  // the plot in the middle when the title or the minimum width make the picture wider
  const double left = std::max(min_left, (width - plot_w) / 2);
  // the legend: entries flow into rows as wide as the picture
  const auto legend_at = detail::legend_flow(controllers, min_left, width, 18);
  const double row = legend_at.empty() ? 0 : legend_at.back().second;
  const double labels_h = 24 + label_len * kSlant;
  const double legend_top = kTop + kHeight + labels_h + 20;
  const double total_h = legend_top + 22.0 * (row + 1) + 10;
  std::string s = detail::chart_open(width, total_h, title);
  s += detail::chart_percent_grid(left, plot_w, kTop, kHeight);
  for (std::size_t g = 0; g < scenarios.size(); ++g) {
    const double x0 = left + kGap / 2 + group * static_cast<double>(g);
    for (std::size_t c = 0; c < controllers.size(); ++c) {
      const auto it = std::find_if(pairs.begin(), pairs.end(), [&](const PairStats& p) {
        return p.scenario == scenarios[g] && p.controller == controllers[c];
      });
      if (it == pairs.end()) {
        continue;
      }
      const double x = x0 + kBar * static_cast<double>(c);
      const double h = kHeight * it->success_rate;
      s += "<rect x=\"" + fmt("%.1f", x) + "\" y=\"" + fmt("%.1f", kTop + kHeight - h) +
           "\" width=\"" + fmt("%.1f", kBar - 2) + "\" height=\"" + fmt("%.1f", h) + "\" fill=\"" +
           detail::chart_colour(c) + "\"><title>" + it->scenario + " / " +
           vpf::sim::xml_escape(it->controller) + ": " + std::to_string(it->successes) + "/" +
           std::to_string(it->seeds) + "</title></rect>\n";
      const double xm = x + (kBar - 2) / 2;
      s += "<line x1=\"" + fmt("%.1f", xm) + "\" x2=\"" + fmt("%.1f", xm) + "\" y1=\"" +
           fmt("%.1f", kTop + kHeight * (1 - it->wilson_low)) + "\" y2=\"" +
           fmt("%.1f", kTop + kHeight * (1 - it->wilson_high)) +
           "\" stroke=\"#333\" stroke-width=\"1.2\"/>\n";
    }
    const double xl = x0 + kBar * static_cast<double>(controllers.size()) / 2;
    s += "<text x=\"" + fmt("%.1f", xl) + "\" y=\"" + fmt("%.1f", kTop + kHeight + 14) +
         "\" font-size=\"11\" text-anchor=\"end\" transform=\"rotate(-35 " + fmt("%.1f", xl) + " " +
         fmt("%.1f", kTop + kHeight + 14) + ")\">" + scenarios[g] + "</text>\n";
  }
  for (std::size_t c = 0; c < controllers.size(); ++c) {
    const double x = legend_at[c].first;
    const double y = legend_top + 22.0 * legend_at[c].second + 12;
    s += "<rect x=\"" + fmt("%.1f", x) + "\" y=\"" + fmt("%.1f", y - 10) +
         "\" width=\"12\" height=\"12\" fill=\"" + detail::chart_colour(c) + "\"/>\n";
    s += "<text x=\"" + fmt("%.1f", x + 18) + "\" y=\"" + fmt("%.1f", y) + "\" font-size=\"12\">" +
         vpf::sim::xml_escape(controllers[c]) + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

/// The success-vs-value plot of a `--sweep` (compare_sweep.svg): x is the first swept key (a
/// numeric axis when every value is a number and their labels do not overlap there, else the
/// values evenly spaced in the order given), one line per scenario / controller (and value of a
/// second swept key), each point with its 95 % Wilson interval. Sizes itself like compare_svg(): at
/// least 500 px wide.
inline std::string compare_sweep_svg(const std::vector<PairStats>& pairs) {
  if (pairs.empty() || pairs.front().sweep.empty()) {
    return {};
  }
  const std::string& key = pairs.front().sweep.front().first;
  std::vector<std::string> xs, series;
  auto series_of = [](const PairStats& p) {
    std::string name = p.scenario + " / " + p.controller;
    for (std::size_t k = 1; k < p.sweep.size(); ++k) {
      name += ", " + p.sweep[k].first + " = " + p.sweep[k].second;
    }
    return name;
  };
  for (const auto& p : pairs) {
    if (std::find(xs.begin(), xs.end(), p.sweep.front().second) == xs.end()) {
      xs.push_back(p.sweep.front().second);
    }
    const std::string name = series_of(p);
    if (std::find(series.begin(), series.end(), name) == series.end()) {
      series.push_back(name);
    }
  }
  bool numeric = true;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& x : xs) {
    const auto v = parse_double(x);
    numeric = numeric && v && std::isfinite(*v);
    if (numeric) {
      lo = std::min(lo, *v);
      hi = std::max(hi, *v);
    }
  }
  const std::string title = "Success rate vs " + key + " (95 % Wilson interval)";
  constexpr double kTop = 50, kHeight = 240, kMargin = 20, kLeft = 60;
  const double plot_w = std::max(400.0, 60.0 * static_cast<double>(xs.size()));
  const double width =
      std::max({500.0, kLeft + plot_w + 2 * kMargin, text_width(title, 16) + 2 * kMargin});
  const double left = std::max(kLeft, (width - plot_w) / 2);
  // a numeric axis whose labels would overlap (0, 0.05, 0.1, ..., 0.8) spaces them evenly
  if (numeric && hi > lo) {
    std::vector<double> v;
    double label_w = 0;
    for (const auto& x : xs) {
      v.push_back(*parse_double(x));
      label_w = std::max(label_w, text_width(x, 11));
    }
    std::sort(v.begin(), v.end());
    for (std::size_t k = 1; k < v.size(); ++k) {
      numeric = numeric && 0.84 * plot_w * (v[k] - v[k - 1]) / (hi - lo) >= label_w + 6;
    }
  }
  // x position of a value: 8 % padding on both sides of the axis
  auto x_of = [&](const std::string& x) {
    double f = 0.5;
    if (numeric && hi > lo) {
      f = (*parse_double(x) - lo) / (hi - lo);
    } else if (!numeric && xs.size() > 1) {
      f = static_cast<double>(std::find(xs.begin(), xs.end(), x) - xs.begin()) /
          static_cast<double>(xs.size() - 1);
    }
    return left + plot_w * (0.08 + 0.84 * f);
  };
  auto y_of = [&](double rate) {
    return kTop + kHeight * (1 - rate);
  };
  const auto legend_at = detail::legend_flow(series, left, width, 30);
  const double row = legend_at.empty() ? 0 : legend_at.back().second;
  const double legend_top = kTop + kHeight + 56;
  const double total_h = legend_top + 22.0 * (row + 1) + 10;
  std::string s = detail::chart_open(width, total_h, title);
  s += detail::chart_percent_grid(left, plot_w, kTop, kHeight);
  for (const auto& x : xs) {
    s += "<text x=\"" + fmt("%.1f", x_of(x)) + "\" y=\"" + fmt("%.1f", kTop + kHeight + 16) +
         "\" text-anchor=\"middle\" font-size=\"11\">" + vpf::sim::xml_escape(x) + "</text>\n";
  }
  s += "<text x=\"" + fmt("%.1f", left + plot_w / 2) + "\" y=\"" +
       fmt("%.1f", kTop + kHeight + 36) + "\" text-anchor=\"middle\" font-size=\"12\">" +
       vpf::sim::xml_escape(key) + "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* colour = detail::chart_colour(k);
    std::string points;
    for (const auto& x : xs) {
      const auto it = std::find_if(pairs.begin(), pairs.end(), [&](const PairStats& p) {
        return series_of(p) == series[k] && p.sweep.front().second == x;
      });
      if (it == pairs.end()) {
        continue;
      }
      // series side by side at one value, so their intervals do not hide each other
      const double px =
          x_of(x) + 4.0 * (static_cast<double>(k) - 0.5 * static_cast<double>(series.size() - 1));
      points +=
          (points.empty() ? "" : " ") + fmt("%.1f", px) + "," + fmt("%.1f", y_of(it->success_rate));
      s += "<line x1=\"" + fmt("%.1f", px) + "\" x2=\"" + fmt("%.1f", px) + "\" y1=\"" +
           fmt("%.1f", y_of(it->wilson_low)) + "\" y2=\"" + fmt("%.1f", y_of(it->wilson_high)) +
           "\" stroke=\"" + colour + "\" stroke-width=\"1.2\"/>\n";
      s += "<circle cx=\"" + fmt("%.1f", px) + "\" cy=\"" + fmt("%.1f", y_of(it->success_rate)) +
           "\" r=\"3.5\" fill=\"" + colour + "\"><title>" + vpf::sim::xml_escape(series[k]) + ", " +
           vpf::sim::xml_escape(key) + " = " + vpf::sim::xml_escape(x) + ": " +
           std::to_string(it->successes) + "/" + std::to_string(it->seeds) + "</title></circle>\n";
    }
    s += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + colour +
         "\" stroke-width=\"1.8\"/>\n";
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const double x = legend_at[k].first;
    const double y = legend_top + 22.0 * legend_at[k].second + 12;
    s += "<line x1=\"" + fmt("%.1f", x) + "\" x2=\"" + fmt("%.1f", x + 22) + "\" y1=\"" +
         fmt("%.1f", y - 4) + "\" y2=\"" + fmt("%.1f", y - 4) + "\" stroke=\"" +
         detail::chart_colour(k) + "\" stroke-width=\"2\"/>\n";
    s += "<text x=\"" + fmt("%.1f", x + 30) + "\" y=\"" + fmt("%.1f", y) + "\" font-size=\"12\">" +
         vpf::sim::xml_escape(series[k]) + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace vpfsim
