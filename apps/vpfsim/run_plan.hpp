// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a run is (RunPlan: validated before anything is written), what it did (RunReport), where
/// its files go (RunPaths), and the identity that --resume and merge compare.

#include <cstdint>
#include <ctime>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "records.hpp"
#include "seeds.hpp"

#include <unistd.h>

namespace vpfsim {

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
  fs::path dir, seeds, trajectories;

  explicit RunPaths(const fs::path& d)
      : dir(d), seeds(d / "seeds"), trajectories(d / "trajectories") {}

  [[nodiscard]] fs::path record(std::uint64_t s) const { return seeds / (seed_stem(s) + ".csv"); }

  [[nodiscard]] fs::path meta(std::uint64_t s) const { return seeds / (seed_stem(s) + ".json"); }

  [[nodiscard]] fs::path trajectory(std::uint64_t s) const {
    return trajectories / (seed_stem(s) + ".csv");
  }
};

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
  return j;
}

/// The record keys of `plan`'s seeds (a trajectory hash is added per seed).
inline RecordKeys record_keys(const RunPlan& plan, std::string trajectory_sha256 = {}) {
  return RecordKeys{plan.hash, plan.binary.sha256, std::move(trajectory_sha256)};
}

}  // namespace vpfsim
