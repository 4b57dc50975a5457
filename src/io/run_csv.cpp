// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The readers of a run directory's CSV files that the renderer draws from: trajectories
/// (read_trajectory_csv, schema in vpf/sim/trajectory.hpp) and robots.csv (read_robots_csv),
/// on the one CSV parser of vpf/sim/csv.hpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <vpf/sim/compress.hpp>
#include <vpf/sim/csv.hpp>
#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/trajectory.hpp>

namespace vpf::sim {

namespace {

[[noreturn]] void csv_fail(const std::string& path, long line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

double parse_num(const std::string& s, const std::string& path, long line, const char* column,
                 bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  const auto x = csv::parse_double(s);
  if (!x) {
    csv_fail(path, line, std::string("column ") + column + ": not a number: '" + s + "'");
  }
  return *x;
}

long long parse_integer(const std::string& s, const std::string& path, long line,
                        const char* column, bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  const auto x = csv::parse_number<long long>(s);
  if (!x) {
    csv_fail(path, line, std::string("column ") + column + ": not an integer: '" + s + "'");
  }
  return *x;
}

/// The fields of one line; throws path:line when its quoting is broken.
std::vector<std::string> fields_of(const std::string& text, const std::string& path, long line) {
  auto f = csv::split_csv_line(text);
  if (!f) {
    csv_fail(path, line, "bad quoting (an unterminated quote, or a quote inside a field)");
  }
  return std::move(*f);
}

/// Lines of a file without their line ends ('\n', and a '\r' before it), decompressed first
/// when it is a zstd frame (trajectories/seed_NNNNNN.csv.zst); throws path:0 when it cannot be
/// read.
std::vector<std::string> read_lines(const std::string& path) {
  const std::string all = read_maybe_compressed(path);
  std::vector<std::string> lines;
  for (const std::string_view l : csv::split_lines(all, nullptr)) {
    lines.emplace_back(!l.empty() && l.back() == '\r' ? l.substr(0, l.size() - 1) : l);
  }
  return lines;
}

// robots.csv of vpfsim before issue #8 appended waiting_time_s and blocked: still drawn
constexpr std::string_view kRobotsHeaderBefore8 =
    "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
    "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,formation_rms_psi_rad,"
    "formation_max_psi_rad,circulation_episodes,pallets_delivered";
// ... and before issue #17 appended longest_still_s
constexpr std::string_view kRobotsHeaderBefore17 =
    "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
    "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,formation_rms_psi_rad,"
    "formation_max_psi_rad,circulation_episodes,pallets_delivered,waiting_time_s,blocked";

}  // namespace

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) {
    csv_fail(
        path, 1,
        "empty file (expected the header '" + std::string(kTrajectoryCsvHeaderBeforeTarget) + "')");
  }
  // the current header, or that of a file written before `seed,name,tick` or `target`
  std::size_t cols = 0;
  if (lines[0] == kTrajectoryCsvHeader) {
    cols = kTrajectoryCsvColumns;
  } else if (lines[0] == kTrajectoryCsvHeaderBeforeSeed) {
    cols = kTrajectoryCsvColumns - 3;
  } else if (lines[0] == kTrajectoryCsvHeaderBeforeTarget) {
    cols = kTrajectoryCsvColumns - 4;
  } else {
    csv_fail(path, 1,
             "unexpected header '" + lines[0] + "' (expected '" +
                 std::string(kTrajectoryCsvHeader) + "')");
  }
  std::vector<TrajectorySample> out;
  out.reserve(lines.size() - 1);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    const std::vector<std::string> f = fields_of(lines[k], path, ln);
    if (f.size() != cols) {
      csv_fail(path, ln,
               "expected " + std::to_string(cols) + " columns, found " + std::to_string(f.size()));
    }
    TrajectorySample s;
    s.time_s = parse_num(f[0], path, ln, "time_s");
    const long long robot = parse_integer(f[1], path, ln, "robot");
    if (robot < 0 || robot > 100000000) {
      csv_fail(path, ln, "column robot: out of range: " + f[1]);
    }
    s.robot = static_cast<int>(robot);
    s.x_m = parse_num(f[2], path, ln, "x_m");
    s.y_m = parse_num(f[3], path, ln, "y_m");
    s.theta_rad = parse_num(f[4], path, ln, "theta_rad");
    s.v_mps = parse_num(f[5], path, ln, "v_mps");
    s.omega_radps = parse_num(f[6], path, ln, "omega_radps");
    s.mode = f[7];
    s.status = f[8];
    s.clearance_m = parse_num(f[9], path, ln, "clearance_m");
    // empty for a robot without a formation slot
    s.formation_error_m = parse_num(f[10], path, ln, "formation_error_m", true);
    s.formation_error_rad = parse_num(f[11], path, ln, "formation_error_rad", true);
    if (cols > 12) {
      s.target = static_cast<int>(
          std::clamp(parse_integer(f[12], path, ln, "target", true), -1LL, 100000000LL));
    }
    if (cols > 13) {
      const auto seed = csv::parse_u64(f[13]);
      if (!seed) {
        csv_fail(path, ln, "column seed: not an unsigned integer: '" + f[13] + "'");
      }
      s.seed = *seed;
      s.name = f[14];
      s.tick = std::clamp(parse_integer(f[15], path, ln, "tick"), -1LL,
                          static_cast<long long>(kMaxTicksPerSeed));
    }
    if (!std::isfinite(s.time_s) || !std::isfinite(s.x_m) || !std::isfinite(s.y_m)) {
      csv_fail(path, ln, "time and position must be finite");
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<RobotResult> read_robots_csv(const std::string& path, std::uint64_t seed) {
  const std::vector<std::string> lines = read_lines(path);
  const bool before17 = !lines.empty() && lines[0] == kRobotsHeaderBefore17;
  if (lines.empty() ||
      (lines[0] != kRobotsHeaderBefore8 && !before17 && lines[0] != kRobotsCsvHeader)) {
    csv_fail(path, 1,
             "unexpected header '" + (lines.empty() ? std::string() : lines[0]) + "' (expected '" +
                 std::string(kRobotsCsvHeader) + "')");
  }
  const bool with_still = lines[0] == kRobotsCsvHeader;
  const bool with_waiting = with_still || before17;
  const std::size_t columns = with_still ? 19 : with_waiting ? 18 : 16;
  std::vector<RobotResult> out;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    const std::vector<std::string> f = fields_of(lines[k], path, ln);
    if (f.size() != columns) {
      csv_fail(
          path, ln,
          "expected " + std::to_string(columns) + " columns, found " + std::to_string(f.size()));
    }
    const auto s = csv::parse_u64(f[0]);
    if (!s) {
      csv_fail(path, ln, "column seed: not an unsigned integer: '" + f[0] + "'");
    }
    if (*s != seed) {
      continue;
    }
    RobotResult rr;
    rr.robot =
        static_cast<int>(std::clamp(parse_integer(f[1], path, ln, "robot"), 0LL, 100000000LL));
    rr.name = f[2];
    rr.role = f[3];
    rr.outcome = f[4];
    rr.time_s = parse_num(f[5], path, ln, "time_s", true);
    rr.path_length_m = parse_num(f[6], path, ln, "path_length_m", true);
    rr.min_clearance_static_m = parse_num(f[7], path, ln, "min_clearance_static_m", true);
    rr.min_clearance_robot_m = parse_num(f[8], path, ln, "min_clearance_robot_m", true);
    rr.collisions = static_cast<int>(parse_integer(f[9], path, ln, "collisions", true));
    rr.formation_rms_l_m = parse_num(f[10], path, ln, "formation_rms_l_m", true);
    rr.formation_max_l_m = parse_num(f[11], path, ln, "formation_max_l_m", true);
    rr.formation_rms_psi_rad = parse_num(f[12], path, ln, "formation_rms_psi_rad", true);
    rr.formation_max_psi_rad = parse_num(f[13], path, ln, "formation_max_psi_rad", true);
    rr.circulation_episodes =
        static_cast<int>(parse_integer(f[14], path, ln, "circulation_episodes", true));
    rr.pallets_delivered =
        static_cast<int>(parse_integer(f[15], path, ln, "pallets_delivered", true));
    if (with_waiting) {
      rr.waiting_time_s = parse_num(f[16], path, ln, "waiting_time_s", true);
      rr.blocked = parse_integer(f[17], path, ln, "blocked", true) != 0;
    }
    if (with_still) {
      rr.longest_still_s = parse_num(f[18], path, ln, "longest_still_s", true);
    }
    out.push_back(std::move(rr));
  }
  return out;
}
}  // namespace vpf::sim
