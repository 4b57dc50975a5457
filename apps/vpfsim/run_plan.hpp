// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a run is (RunPlan: validated before anything is written), what it did (RunReport), where
/// its files go (RunPaths), and the identity that --resume and merge compare.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/csv.hpp>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "records.hpp"
#include "seeds.hpp"

#include <unistd.h>

namespace vpfsim {

/// How trajectories/ is written (--compress; issue #21): plain CSV, or each file one zstd
/// frame of the same bytes (seed_NNNNNN.csv.zst). A run directory holds one kind.
enum class TrajectoryCompression { kNone, kZstd };

/// "none" / "zstd", as --compress takes it and manifest.json records it.
inline std::string compression_name(TrajectoryCompression c) {
  return c == TrajectoryCompression::kZstd ? "zstd" : "none";
}

/// The file name suffix of a trajectory: ".csv" or ".csv.zst".
inline std::string trajectory_suffix(TrajectoryCompression c) {
  return c == TrajectoryCompression::kZstd ? ".csv.zst" : ".csv";
}

/// --compress NAME ("" is none); throws UsageError for anything else.
inline TrajectoryCompression parse_compression(const std::string& name) {
  if (name.empty() || name == "none") {
    return TrajectoryCompression::kNone;
  }
  if (name == "zstd") {
    return TrajectoryCompression::kZstd;
  }
  throw UsageError("--compress '" + name + "': expected zstd (trajectories/seed_NNNNNN.csv.zst) " +
                   "or none");
}

/// --trajectory-period TEXT in control ticks: TEXT seconds must be a positive whole multiple of
/// the scenario's `control_period` (within 1e-9 relative, so 0.3 s of 0.1 s ticks is 3 ticks).
/// "" is every tick (1). Throws UsageError naming both values otherwise.
inline long long trajectory_period_ticks(const std::string& text, double control_period) {
  if (text.empty()) {
    return 1;
  }
  const auto bad = [&](const std::string& why) {
    return UsageError("--trajectory-period " + text + ": " + why + " (the scenario's " +
                      "run.control_period is " + vpf::sim::csv::format_double(control_period) +
                      " s; the period must be a positive whole multiple of it, e.g. " +
                      vpf::sim::csv::format_ticks(10, control_period) + ")");
  };
  const auto s = vpf::sim::csv::parse_double(std::string(trim(text)));
  if (!s || !std::isfinite(*s) || !(*s > 0)) {
    throw bad("not a positive number of seconds");
  }
  const double ratio = *s / control_period;
  const double k = std::round(ratio);
  if (!(k >= 1) || std::abs(ratio - k) > 1e-9 * k || k > 1e15) {
    throw bad("not a whole number of control ticks");
  }
  return static_cast<long long>(k);
}

/// Everything a run needs, validated before anything is written.
struct RunPlan {
  std::string scenario_arg;  ///< --scenario as given
  std::string scenario_name;
  std::string scenario_source;  ///< file it came from
  std::string canonical;        ///< canonical TOML after overrides
  std::string hash;             ///< fnv1a64 of canonical
  std::string controller;       ///< --controller as given ("" = the scenario's own)
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string seeds_spec;                ///< --seeds as given, or the scenario's default range
  std::vector<std::uint64_t> all_seeds;  ///< the whole campaign
  std::optional<Shard> shard;
  std::vector<std::uint64_t> seeds;  ///< this invocation's part of all_seeds
  std::vector<RobotLabel> robots;
  double control_period = 0.1;  ///< [s]: trajectory times print as tick x control_period
  bool trajectories = true;
  /// --trajectory-period in control ticks: rows of every k-th tick and each robot's last
  long long trajectory_every_ticks = 1;
  double trajectory_period_s = 0.1;  ///< the same in seconds (k x control_period, as printed)
  TrajectoryCompression compression = TrajectoryCompression::kNone;  ///< --compress
  int jobs = 1;
  int threads = 1;  ///< inside each seed (RunOptions::threads); not part of the run's identity
  bool quiet = false;
  bool progress = false;       ///< the redrawn progress line (stderr is a terminal)
  bool seed_lines = false;     ///< one line per finished seed instead (stderr is not a terminal)
  std::string progress_label;  ///< before the progress line and each seed line ("" = none)
  double t_max_s = 0;          ///< the scenario's t_max, for the ETA of seeds in flight
  fs::path out;
  bool resume = false;
  bool overwrite = false;
  std::vector<std::string> argv;
  Json dependencies = Json::object();
  std::string vpf_version = "unknown";
  BinaryIdentity binary;  ///< who runs it (self_identity() in vpfsim; tests set their own)
};

/// What a run did, for the end-of-run table.
struct RunReport {
  std::vector<SeedRecord> records;  ///< plan.seeds, in seed order
  int crashed = 0;
  int resumed = 0;  ///< seeds skipped because a previous run finished them
  int ran = 0;
  double wall_s = 0;
  bool interrupted = false;
  int signal = 0;
};

inline std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

inline std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) {
    return "unknown";
  }
  return buf;
}

/// "SIGSEGV" for SIGSEGV.
inline std::string signal_name(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal_" + std::to_string(sig);
}

struct RunPaths {
  fs::path dir, seeds, trajectories, pictures;
  std::string trajectory_suffix = ".csv";  ///< ".csv.zst" in a run with --compress zstd

  explicit RunPaths(const fs::path& d,
                    TrajectoryCompression compression = TrajectoryCompression::kNone)
      : dir(d)
      , seeds(d / "seeds")
      , trajectories(d / "trajectories")
      , pictures(d / "pictures")
      , trajectory_suffix(vpfsim::trajectory_suffix(compression)) {}

  /// The paths of `plan`'s run directory, trajectories named by its compression.
  explicit RunPaths(const RunPlan& plan) : RunPaths(plan.out, plan.compression) {}

  [[nodiscard]] fs::path record(std::uint64_t s) const { return seeds / (seed_stem(s) + ".csv"); }

  [[nodiscard]] fs::path meta(std::uint64_t s) const { return seeds / (seed_stem(s) + ".json"); }

  [[nodiscard]] fs::path trajectory(std::uint64_t s) const {
    return trajectories / (seed_stem(s) + trajectory_suffix);
  }
};

/// The trajectory of `seed` in run directory `dir`, whichever kind the run wrote (.csv, else
/// .csv.zst); the .csv path when there is neither (for the message that it does not exist).
inline fs::path existing_trajectory(const fs::path& dir, std::uint64_t seed) {
  std::error_code ec;
  for (const auto c : {TrajectoryCompression::kNone, TrajectoryCompression::kZstd}) {
    const fs::path p = RunPaths(dir, c).trajectory(seed);
    if (fs::exists(p, ec)) {
      return p;
    }
  }
  return RunPaths(dir).trajectory(seed);
}

/// The seeds of run directory `dir` that have a trajectory file (.csv or .csv.zst), sorted.
inline std::vector<std::uint64_t> trajectory_seeds(const fs::path& dir) {
  std::vector<std::uint64_t> out;
  for (const auto c : {TrajectoryCompression::kNone, TrajectoryCompression::kZstd}) {
    const std::string suffix = trajectory_suffix(c);
    for (const auto& name : list_names(dir / "trajectories", "seed_", suffix)) {
      if (const auto s = parse_seed_file_name(name, suffix)) {
        out.push_back(*s);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// manifest.json's `format_version`: 2 since the seed records name their binary and trajectory
/// hashes and the manifest its `binary` and `outputs` (issue #16). Fields are only added.
inline constexpr int kManifestFormatVersion = 2;

/// The identity of a run that --resume and merge compare.
inline Json identity_json(const RunPlan& plan) {
  Json j = Json::object();
  j["scenario_hash"] = Json(plan.hash);
  j["controller"] = Json(plan.controller);
  j["trajectories"] = Json(plan.trajectories);
  j["all_seeds"] = Json(format_seed_list(plan.all_seeds));
  j["shard"] = plan.shard
                   ? Json(format_int(plan.shard->index) + "/" + format_int(plan.shard->count))
                   : Json(nullptr);
  j["executable_sha256"] = Json(plan.binary.sha256);
  j["trajectory_every_ticks"] = Json(plan.trajectory_every_ticks);
  j["trajectory_compression"] = Json(compression_name(plan.compression));
  return j;
}

/// `key` of a manifest's `identity`, with the value a run before that key existed had (every
/// tick, no compression: issue #21); nullopt when absent otherwise.
inline std::optional<Json> identity_field(const Json* identity, std::string_view key) {
  if (const Json* v = json_find(identity, key); v != nullptr) {
    return *v;
  }
  if (key == "trajectory_every_ticks") {
    return Json(1);
  }
  if (key == "trajectory_compression") {
    return Json("none");
  }
  return std::nullopt;
}

/// The record keys of `plan`'s seeds (a trajectory hash is added per seed).
inline RecordKeys record_keys(const RunPlan& plan, std::string trajectory_sha256 = {}) {
  return RecordKeys{plan.hash, plan.binary.sha256, std::move(trajectory_sha256)};
}

}  // namespace vpfsim
