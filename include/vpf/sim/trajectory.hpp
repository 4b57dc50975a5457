// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The trajectory CSV schema (trajectories/seed_NNNNNN.csv of a run directory), defined once for
/// the writer (vpfsim) and the reader (the renderer): the header, the row writer and the reader.
/// One row per (control tick, robot) in the order the run recorded them.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/csv.hpp>
#include <vpf/sim/run.hpp>

namespace vpf::sim {

/// The header of a trajectory file. The columns of issue #5 are a public contract; `target`
/// (an extension, last so that readers by name or position keep working) is the robot a
/// follower follows that tick, -1 for other robots.
inline constexpr std::string_view kTrajectoryCsvHeader =
    "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
    "formation_error_m,formation_error_rad,target";

/// Columns of kTrajectoryCsvHeader.
inline constexpr std::size_t kTrajectoryCsvColumns = 13;

/// The header of files written before the `target` column (read, never written).
inline constexpr std::string_view kTrajectoryCsvHeaderBeforeTarget = kTrajectoryCsvHeader.substr(
    0, kTrajectoryCsvHeader.size() - std::string_view(",target").size());

/// Reads trajectories/seed_NNNNNN.csv as vpfsim writes it. The header must be exactly
/// kTrajectoryCsvHeaderBeforeTarget, optionally followed by ",target" (kTrajectoryCsvHeader);
/// CRLF line ends are accepted. Throws std::runtime_error "path:line: message" for a missing
/// file (line 0), a wrong header, a wrong column count, bad quoting or an unparsable number.
std::vector<TrajectorySample> read_trajectory_csv(const std::string& path);

namespace csv {

// The writers live in vpf::sim::csv rather than vpf::sim so that argument-dependent lookup on a
// TrajectorySample never makes a caller's own function of the same name ambiguous.

/// One row of a trajectory file (without the newline), columns as kTrajectoryCsvHeader.
inline std::string trajectory_row(const TrajectorySample& s) {
  CsvRow row;
  row.num(s.time_s)
      .integer(s.robot)
      .num(s.x_m)
      .num(s.y_m)
      .num(s.theta_rad)
      .num(s.v_mps)
      .num(s.omega_radps)
      .str(s.mode)
      .str(s.status)
      .num(s.clearance_m)
      .num(s.formation_error_m)
      .num(s.formation_error_rad)
      .integer(s.target);
  return row.line();
}

/// A whole trajectory file: the header, then one row per sample, each line ending in '\n'.
inline std::string trajectory_csv(const std::vector<TrajectorySample>& samples) {
  std::string out(kTrajectoryCsvHeader);
  out += '\n';
  out.reserve(samples.size() * 120 + out.size());
  for (const auto& s : samples) {
    out.append(trajectory_row(s)).append("\n");
  }
  return out;
}

}  // namespace csv
}  // namespace vpf::sim
