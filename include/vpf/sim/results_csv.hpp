// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The rows of summary.csv and robots.csv, defined once for vpfsim (its per-seed records) and
/// the Python package (vpf.run builds the same tables from the same rows, so a test can compare
/// bytes with the CLI; issue #25). Header-only; no file I/O.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <vpf/sim/csv.hpp>
#include <vpf/sim/run.hpp>

namespace vpf::sim::csv {

// The columns of issues #5/#6 are a public contract: new ones are only ever appended
// (waiting_time_s, robots_blocked / blocked: issue #8, see vpf::sim::RobotResult;
// robots_circulation_failed / longest_still_s: issue #17; robots_delivered_fraction =
// robots_succeeded / robots, empty without robots or for a crashed seed: issue #26;
// deliveries_per_hour = pallets_delivered x 3600 / time_s, a continuous mission's metric,
// empty for a crashed seed or a run of no time: issue #20).
inline constexpr std::string_view kSummaryCsvHeader =
    "seed,outcome,time_s,collisions,min_clearance_m,path_length_m,pallets_delivered,robots,"
    "robots_succeeded,robots_stuck,robots_collided,robots_timed_out,circulation_episodes,"
    "crash_reason,waiting_time_s,robots_blocked,robots_circulation_failed,"
    "robots_delivered_fraction,deliveries_per_hour";
inline constexpr std::size_t kSummaryCsvColumns = 19;
inline constexpr std::size_t kRobotsCsvColumns = 19;

/// The summary row of a finished seed (without the newline). Times in whole ticks of `period`
/// [s], the scenario's control period, print as the tick count's decimal text (22.9, not
/// 22.900000000000002: format_tick_multiple); with period 0 as they are.
inline std::string summary_row(const SeedResult& r, double period = 0) {
  int succeeded = 0, stuck = 0, collided = 0, timed_out = 0, circulations = 0;
  int circulation_failed = 0;
  for (const auto& rb : r.robots) {
    succeeded += rb.outcome == "success" ? 1 : 0;
    stuck += rb.outcome == "stuck" ? 1 : 0;
    collided += rb.outcome == "collision" ? 1 : 0;
    timed_out += rb.outcome == "timeout" ? 1 : 0;
    circulation_failed += rb.outcome == "circulation_failed" ? 1 : 0;
    circulations += rb.circulation_episodes;
  }
  CsvRow row;
  row.integer(r.seed)
      .str(r.outcome)
      .str(format_tick_multiple(r.time_s, period))
      .integer(r.collisions)
      .num(r.min_clearance_m)
      .num(r.path_length_m)
      .integer(r.pallets_delivered)
      .integer(r.robots.size())
      .integer(succeeded)
      .integer(stuck)
      .integer(collided)
      .integer(timed_out)
      .integer(circulations)
      .empty()
      .str(format_tick_multiple(r.waiting_time_s, period))
      .integer(r.robots_blocked)
      .integer(circulation_failed);
  if (r.robots.empty()) {
    row.empty();
  } else {
    row.num(static_cast<double>(succeeded) / static_cast<double>(r.robots.size()));
  }
  if (r.time_s > 0) {
    row.num(static_cast<double>(r.pallets_delivered) * 3600.0 / r.time_s);
  } else {
    row.empty();
  }
  return row.line();
}

/// The robots.csv row of one robot of a finished seed (without the newline; `period`: as for
/// summary_row()).
inline std::string robot_row(std::uint64_t seed, const RobotResult& rb, double period = 0) {
  CsvRow row;
  row.integer(seed)
      .integer(rb.robot)
      .str(rb.name)
      .str(rb.role)
      .str(rb.outcome)
      .str(format_tick_multiple(rb.time_s, period))
      .num(rb.path_length_m)
      .num(rb.min_clearance_static_m)
      .num(rb.min_clearance_robot_m)
      .integer(rb.collisions);
  if (rb.role == "follower") {
    row.num(rb.formation_rms_l_m)
        .num(rb.formation_max_l_m)
        .num(rb.formation_rms_psi_rad)
        .num(rb.formation_max_psi_rad);
  } else {
    row.empty().empty().empty().empty();  // no slot, no formation error (not a zero one)
  }
  row.integer(rb.circulation_episodes)
      .integer(rb.pallets_delivered)
      .str(format_tick_multiple(rb.waiting_time_s, period))
      .integer(rb.blocked ? 1 : 0)
      .str(format_tick_multiple(rb.longest_still_s, period));
  return row.line();
}

}  // namespace vpf::sim::csv
