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

/// The header of a trajectory file. The columns of issue #5 are a public contract; later ones
/// are appended, so that readers by name or position keep working: `target` (the robot a
/// follower follows that tick, -1 for other robots), then `seed`, `name` (the robot's name, as
/// in robots.csv) and `tick` (the integer control tick; time_s is tick x control period, printed
/// from the integer so that 234 ticks of 0.1 s read `23.4`). formation_error_m and
/// formation_error_rad are empty for robots without a formation slot (target -1: leaders and
/// single robots).
inline constexpr std::string_view kTrajectoryCsvHeader =
    "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
    "formation_error_m,formation_error_rad,target,seed,name,tick";

/// Columns of kTrajectoryCsvHeader.
inline constexpr std::size_t kTrajectoryCsvColumns = 16;

/// The header of files written before `seed`, `name` and `tick` (read, never written).
inline constexpr std::string_view kTrajectoryCsvHeaderBeforeSeed = kTrajectoryCsvHeader.substr(
    0, kTrajectoryCsvHeader.size() - std::string_view(",seed,name,tick").size());

/// The header of files written before the `target` column (read, never written).
inline constexpr std::string_view kTrajectoryCsvHeaderBeforeTarget =
    kTrajectoryCsvHeaderBeforeSeed.substr(
        0, kTrajectoryCsvHeaderBeforeSeed.size() - std::string_view(",target").size());

/// Reads trajectories/seed_NNNNNN.csv as vpfsim writes it, or its zstd frame (seed_NNNNNN.csv.zst
/// of `vpfsim --compress zstd`, recognised by its magic number; vpf/sim/compress.hpp). A file of
/// `--trajectory-period` has the same schema with fewer rows. The header must be exactly
/// kTrajectoryCsvHeader, or that of an older file (kTrajectoryCsvHeaderBeforeSeed,
/// kTrajectoryCsvHeaderBeforeTarget: the missing columns read as -1 / 0 / "" / -1); empty
/// formation errors read as 0; CRLF line ends are accepted. Throws std::runtime_error "path:line:
/// message" for a missing file (line 0), a wrong header, a wrong column count, bad quoting or an
/// unparsable number.
std::vector<TrajectorySample> read_trajectory_csv(const std::string& path);

namespace csv {

// The writers live in vpf::sim::csv rather than vpf::sim so that argument-dependent lookup on a
// TrajectorySample never makes a caller's own function of the same name ambiguous.

/// One row of a trajectory file (without the newline), columns as kTrajectoryCsvHeader. The
/// time is format_ticks(tick, control_period) when the tick is known, else time_s as it is.
inline std::string trajectory_row(const TrajectorySample& s, double control_period) {
  CsvRow row;
  row.str(s.tick >= 0 ? format_ticks(s.tick, control_period) : format_double(s.time_s))
      .integer(s.robot)
      .num(s.x_m)
      .num(s.y_m)
      .num(s.theta_rad)
      .num(s.v_mps)
      .num(s.omega_radps)
      .str(s.mode)
      .str(s.status)
      .num(s.clearance_m);
  if (s.target >= 0) {
    row.num(s.formation_error_m).num(s.formation_error_rad);
  } else {
    row.empty().empty();  // no slot, no formation error (not a zero one)
  }
  row.integer(s.target).integer(s.seed).str(s.name).integer(s.tick);
  return row.line();
}

/// A whole trajectory file: the header, then one row per sample, each line ending in '\n'.
inline std::string trajectory_csv(const std::vector<TrajectorySample>& samples,
                                  double control_period) {
  std::string out(kTrajectoryCsvHeader);
  out += '\n';
  out.reserve(samples.size() * 140 + out.size());
  for (const auto& s : samples) {
    out.append(trajectory_row(s, control_period)).append("\n");
  }
  return out;
}

}  // namespace csv
}  // namespace vpf::sim
