// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The readers of a run directory's CSV files that the renderer draws from: trajectories
/// (read_trajectory_csv) and robots.csv (read_robots_csv).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>

namespace vpf::sim {

namespace {

/// Splits one CSV line (RFC 4180 quotes); false on an unterminated quote.
bool split_csv(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"') {
        if (k + 1 < line.size() && line[k + 1] == '"') {
          cur += '"';
          ++k;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(std::move(cur));
  return !quoted;
}

[[noreturn]] void csv_fail(const std::string& path, long line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

double parse_num(const std::string& s, const std::string& path, long line, const char* column,
                 bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    csv_fail(path, line, std::string("column ") + column + ": not a number: '" + s + "'");
  }
  return x;
}

long long parse_integer(const std::string& s, const std::string& path, long line,
                        const char* column, bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  long long x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    csv_fail(path, line, std::string("column ") + column + ": not an integer: '" + s + "'");
  }
  return x;
}

/// Lines of a file without their line ends; throws path:0 when it cannot be read.
std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ":0: cannot open file");
  }
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

constexpr std::string_view kTrajectoryHeader =
    "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
    "formation_error_m,formation_error_rad";
// robots.csv of vpfsim before issue #8 appended waiting_time_s and blocked: still drawn
constexpr std::string_view kRobotsHeaderBefore8 =
    "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
    "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,formation_rms_psi_rad,"
    "formation_max_psi_rad,circulation_episodes,pallets_delivered";

}  // namespace

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) {
    csv_fail(path, 1, "empty file (expected the header '" + std::string(kTrajectoryHeader) + "')");
  }
  const bool with_target = lines[0] == std::string(kTrajectoryHeader) + ",target";
  if (lines[0] != kTrajectoryHeader && !with_target) {
    csv_fail(
        path, 1,
        "unexpected header '" + lines[0] + "' (expected '" + std::string(kTrajectoryHeader) + "')");
  }
  const std::size_t cols = with_target ? 13 : 12;
  std::vector<TrajectorySample> out;
  out.reserve(lines.size() - 1);
  std::vector<std::string> f;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    if (!split_csv(lines[k], f)) {
      csv_fail(path, ln, "unterminated quote");
    }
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
    s.formation_error_m = parse_num(f[10], path, ln, "formation_error_m");
    s.formation_error_rad = parse_num(f[11], path, ln, "formation_error_rad");
    if (with_target) {
      s.target = static_cast<int>(
          std::clamp(parse_integer(f[12], path, ln, "target", true), -1LL, 100000000LL));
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
  if (lines.empty() || (lines[0] != kRobotsHeaderBefore8 && lines[0] != kRobotsCsvHeader)) {
    csv_fail(path, 1,
             "unexpected header '" + (lines.empty() ? std::string() : lines[0]) + "' (expected '" +
                 std::string(kRobotsCsvHeader) + "')");
  }
  const bool with_waiting = lines[0] == kRobotsCsvHeader;
  const std::size_t columns = with_waiting ? 18 : 16;
  std::vector<RobotResult> out;
  std::vector<std::string> f;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    if (!split_csv(lines[k], f)) {
      csv_fail(path, ln, "unterminated quote");
    }
    if (f.size() != columns) {
      csv_fail(
          path, ln,
          "expected " + std::to_string(columns) + " columns, found " + std::to_string(f.size()));
    }
    std::uint64_t s = 0;
    const auto r = std::from_chars(f[0].data(), f[0].data() + f[0].size(), s);
    if (f[0].empty() || r.ec != std::errc() || r.ptr != f[0].data() + f[0].size()) {
      csv_fail(path, ln, "column seed: not an unsigned integer: '" + f[0] + "'");
    }
    if (s != seed) {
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
    out.push_back(std::move(rr));
  }
  return out;
}

}  // namespace vpf::sim
