// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The deterministic output files of vpfsim and the per-seed record that marks a seed done.
///
/// seeds/seed_NNNNNN.csv (the record, written atomically and last for its seed):
///   line 1   `# vpfsim seed record v2 scenario_hash=<hash> executable_sha256=<sha256:…|none>
///            trajectory_sha256=<sha256:…|none>` (one line): the scenario, the binary that ran
///            the seed, and the content hash of its trajectory file (none without one), so that
///            --resume and merge never trust a file that merely exists (issue #16)
///   line 2   the summary.csv header, line 3 this seed's summary row
///   line 4   the robots.csv header, then one row per robot (as many as the `robots` column)
///   last     `# end`
/// summary.csv and robots.csv are the headers plus these rows concatenated in seed order, so
/// they are byte-identical however the seeds were scheduled, sharded, resumed or merged.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <vpf/sim/results_csv.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/trajectory.hpp>

#include "csv.hpp"
#include "seeds.hpp"

namespace vpfsim {

// The tables' columns and rows are the library's (<vpf/sim/results_csv.hpp>), which the
// Python package writes through too.
inline constexpr std::string_view kSummaryHeader = vpf::sim::csv::kSummaryCsvHeader;
inline constexpr std::size_t kSummaryColumns = vpf::sim::csv::kSummaryCsvColumns;

inline constexpr std::string_view kRobotsHeader = vpf::sim::kRobotsCsvHeader;
inline constexpr std::size_t kRobotsColumns = vpf::sim::csv::kRobotsCsvColumns;

/// The trajectory file's header: the one schema of <vpf/sim/trajectory.hpp>, which the
/// renderer reads back.
inline constexpr std::string_view kTrajectoryHeader = vpf::sim::kTrajectoryCsvHeader;

inline constexpr std::string_view kRecordMagic = "# vpfsim seed record v2 ";
inline constexpr std::string_view kRecordEnd = "# end";

/// What a record says about where its rows come from (its first line).
struct RecordKeys {
  std::string scenario_hash;      ///< fnv1a64 of the canonical scenario text
  std::string executable_sha256;  ///< the binary that ran the seed ("" = unknown: `none`)
  std::string trajectory_sha256;  ///< its trajectory file's bytes ("" = no trajectory: `none`)
};

/// `# vpfsim seed record v2 scenario_hash=… executable_sha256=… trajectory_sha256=…`.
inline std::string record_head(const RecordKeys& k) {
  const auto value = [](const std::string& v) {
    return v.empty() ? std::string("none") : v;
  };
  std::string out(kRecordMagic);
  out.append("scenario_hash=").append(k.scenario_hash);
  out.append(" executable_sha256=").append(value(k.executable_sha256));
  out.append(" trajectory_sha256=").append(value(k.trajectory_sha256));
  return out;
}

/// The keys of a record's first line; nullopt unless it is exactly what record_head() writes.
inline std::optional<RecordKeys> parse_record_head(std::string_view line) {
  if (line.substr(0, kRecordMagic.size()) != kRecordMagic) {
    return std::nullopt;
  }
  line.remove_prefix(kRecordMagic.size());
  RecordKeys k;
  for (const auto& [name, field] :
       {std::pair<std::string_view, std::string*>{"scenario_hash=", &k.scenario_hash},
        {"executable_sha256=", &k.executable_sha256},
        {"trajectory_sha256=", &k.trajectory_sha256}}) {
    if (line.substr(0, name.size()) != name) {
      return std::nullopt;
    }
    line.remove_prefix(name.size());
    const std::size_t end = std::min(line.find(' '), line.size());
    *field = std::string(line.substr(0, end));
    line.remove_prefix(end == line.size() ? end : end + 1);
    if (field->empty() || field->find_first_of("\t\r,") != std::string::npos) {
      return std::nullopt;
    }
  }
  if (!line.empty() || k.scenario_hash == "none") {
    return std::nullopt;
  }
  for (std::string* f : {&k.executable_sha256, &k.trajectory_sha256}) {
    if (*f == "none") {
      f->clear();
    }
  }
  return k;
}

/// FNV-1a 64 of `text` as `fnv1a64:<16 hex digits>`.
inline std::string fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  static const char* hex = "0123456789abcdef";
  std::string out = "fnv1a64:";
  for (int shift = 60; shift >= 0; shift -= 4) {
    out += hex[(h >> shift) & 15U];
  }
  return out;
}

/// Name and role of a robot, known before a run (for the rows of a crashed seed).
struct RobotLabel {
  std::string name;
  std::string role;  ///< single|leader|follower
};

using vpf::sim::csv::robot_row;
using vpf::sim::csv::summary_row;

/// The record of a finished seed.
inline std::string make_record(const RecordKeys& keys, const vpf::sim::SeedResult& r,
                               double period = 0) {
  std::string out = record_head(keys);
  out.append("\n");
  out.append(kSummaryHeader).append("\n").append(summary_row(r, period)).append("\n");
  out.append(kRobotsHeader).append("\n");
  for (const auto& rb : r.robots) {
    out.append(robot_row(r.seed, rb, period)).append("\n");
  }
  out.append(kRecordEnd).append("\n");
  return out;
}

/// The record of a seed whose worker died (`reason`: SIGSEGV, exit_1, ...): outcome `crashed`,
/// metrics empty, one `crashed` row per robot.
inline std::string make_crash_record(const RecordKeys& keys, std::uint64_t seed,
                                     const std::vector<RobotLabel>& robots,
                                     const std::string& reason) {
  CsvRow s;
  s.integer(seed).str("crashed").empty().empty().empty().empty().empty().integer(robots.size());
  s.empty().empty().empty().empty().empty().str(reason).empty().empty().empty().empty().empty();
  std::string out = record_head(keys);
  out.append("\n");
  out.append(kSummaryHeader).append("\n").append(s.line()).append("\n");
  out.append(kRobotsHeader).append("\n");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    CsvRow row;
    row.integer(seed).integer(i).str(robots[i].name).str(robots[i].role).str("crashed");
    for (std::size_t k = 5; k < kRobotsColumns; ++k) {
      row.empty();
    }
    out.append(row.line()).append("\n");
  }
  out.append(kRecordEnd).append("\n");
  return out;
}

/// A record read back: the text of its rows and the fields the end-of-run table needs.
struct SeedRecord {
  std::uint64_t seed = 0;
  std::string hash;  ///< the scenario's (RecordKeys::scenario_hash)
  std::string executable_sha256;
  std::string trajectory_sha256;
  std::string summary_line;
  std::vector<std::string> robot_lines;
  std::string outcome;
  std::optional<double> time_s;
  std::optional<int> collisions;
  std::optional<double> min_clearance_m;
  std::string crash_reason;
  int robots = 0;
  std::optional<int> robots_succeeded;  ///< nullopt for a crashed seed

  [[nodiscard]] bool crashed() const { return outcome == "crashed"; }
};

/// Parses a record; nullopt unless it is complete and consistent (magic line, both headers
/// exactly as this vpfsim writes them, the seed, as many robot rows as announced, the end line).
inline std::optional<SeedRecord> parse_record(std::string_view text) {
  bool terminated = false;
  const auto lines = split_lines(text, &terminated);
  if (!terminated || lines.size() < 5) {
    return std::nullopt;
  }
  SeedRecord rec;
  const auto keys = parse_record_head(lines[0]);
  if (!keys) {
    return std::nullopt;
  }
  rec.hash = keys->scenario_hash;
  rec.executable_sha256 = keys->executable_sha256;
  rec.trajectory_sha256 = keys->trajectory_sha256;
  if (lines[1] != kSummaryHeader || lines[3] != kRobotsHeader || lines.back() != kRecordEnd) {
    return std::nullopt;
  }
  const auto fields = split_csv_line(lines[2]);
  if (!fields || fields->size() != kSummaryColumns) {
    return std::nullopt;
  }
  const auto seed = parse_u64((*fields)[0]);
  const auto robots = parse_u64((*fields)[7]);
  if (!seed || !robots || (*fields)[1].empty() || *robots != lines.size() - 5) {
    return std::nullopt;
  }
  rec.seed = *seed;
  rec.summary_line = std::string(lines[2]);
  rec.outcome = (*fields)[1];
  rec.time_s = parse_double((*fields)[2]);
  rec.collisions = parse_int((*fields)[3]);
  rec.min_clearance_m = parse_double((*fields)[4]);
  rec.crash_reason = (*fields)[13];
  rec.robots = static_cast<int>(*robots);
  rec.robots_succeeded = parse_int((*fields)[8]);
  for (std::size_t i = 4; i + 1 < lines.size(); ++i) {
    const auto rf = split_csv_line(lines[i]);
    if (!rf || rf->size() != kRobotsColumns || parse_u64((*rf)[0]) != rec.seed) {
      return std::nullopt;
    }
    rec.robot_lines.emplace_back(lines[i]);
  }
  return rec;
}

/// summary.csv from records sorted by seed.
inline std::string assemble_summary(const std::vector<SeedRecord>& records) {
  std::string out(kSummaryHeader);
  out += '\n';
  for (const auto& r : records) {
    out.append(r.summary_line).append("\n");
  }
  return out;
}

/// robots.csv from records sorted by seed.
inline std::string assemble_robots(const std::vector<SeedRecord>& records) {
  std::string out(kRobotsHeader);
  out += '\n';
  for (const auto& r : records) {
    for (const auto& l : r.robot_lines) {
      out.append(l).append("\n");
    }
  }
  return out;
}

using vpf::sim::csv::trajectory_csv;  // header + rows, for a whole recorded trajectory
using vpf::sim::csv::trajectory_row;  // one row (no newline): what the runner streams

}  // namespace vpfsim
