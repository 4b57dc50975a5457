// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// `vpfsim merge DIR... --out DIR`: combines shard (or any disjoint or overlapping) run
/// directories of one scenario into one run directory whose summary.csv, robots.csv, seeds/*.csv
/// and trajectories/ are byte-identical to a single-machine run of all seeds. Idempotent: merging
/// again (also into an input directory) rewrites the same bytes. Refuses (writing nothing) when
/// the inputs disagree on the scenario, controller or trajectories, when a seed of the campaign
/// has no complete record anywhere, or when two inputs hold different records for one seed.

#include <chrono>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "records.hpp"
#include "runner.hpp"
#include "seeds.hpp"

namespace vpfsim {

/// A merge that cannot produce a complete result (exit status 1).
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads DIR/manifest.json without its per-seed entries (merge rebuilds them from the seeds'
/// files); throws UsageError when it is missing or not ours.
inline Json read_manifest(const fs::path& dir) {
  const fs::path path = dir / "manifest.json";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw UsageError(dir.string() + " is not a vpfsim run directory (no manifest.json)");
  }
  auto m = read_vpfsim_manifest(dir);
  if (!m) {
    throw UsageError(path.string() + " is not a vpfsim manifest");
  }
  return *m;
}

/// The plan fields a manifest records (for the merged manifest).
inline RunPlan plan_from_manifest(const Json& m) {
  RunPlan p;
  const Json* sc = json_find(m, "scenario");
  if (sc != nullptr) {
    p.scenario_name = json_string(sc, "name").value_or("");
    p.scenario_arg = json_string(sc, "argument").value_or("");
    p.scenario_source = json_string(sc, "source").value_or("");
    p.hash = json_string(sc, "hash").value_or("");
    p.canonical = json_string(sc, "canonical").value_or("");
  }
  p.controller = json_string(m, "controller").value_or("");
  if (const Json* ov = json_find(m, "overrides"); ov != nullptr && ov->is_array()) {
    for (std::size_t i = 0; i < ov->size(); ++i) {
      p.overrides.emplace_back(json_string(ov->at(i), "key").value_or(""),
                               json_string(ov->at(i), "value").value_or(""));
    }
  }
  if (const Json* s = json_find(m, "seeds"); s != nullptr) {
    p.seeds_spec = json_string(s, "spec").value_or("");
    p.all_seeds = seeds_from_text(json_string(s, "all").value_or(""));
  }
  p.trajectories = json_bool(m, "trajectories").value_or(true);
  const Json* id = json_find(m, "identity");
  if (const auto every = identity_field(id, "trajectory_every_ticks");
      every && every->is_number_integer()) {
    p.trajectory_every_ticks = every->get<long long>();
  }
  // (unknown for a run from before issue #21: null in the merged manifest)
  const Json* period = json_find(m, "trajectory_period_s");
  p.trajectory_period_s = period != nullptr && period->is_number()
                              ? period->get<double>()
                              : std::numeric_limits<double>::quiet_NaN();
  if (const auto c = identity_field(id, "trajectory_compression"); c && c->is_string()) {
    p.compression = parse_compression(c->get<std::string>());
  }
  p.vpf_version = json_string(m, "vpf_version").value_or("unknown");
  if (const auto b = BinaryIdentity::from_json(json_find(m, "binary"))) {
    p.binary = *b;
  }
  if (const Json* d = json_find(m, "dependencies"); d != nullptr) {
    p.dependencies = *d;
  }
  return p;
}

struct MergeResult {
  RunReport report;
  RunPlan plan;
};

/// Merges `inputs` into `out`. Throws UsageError (exit 2) or MergeError (exit 1). `merger` is
/// the binary doing the merge (recorded as `merged_by`; the merged run's `binary` is the one
/// that ran the seeds, which every input must share).
inline MergeResult merge_runs(const std::vector<fs::path>& inputs, const fs::path& out,
                              const std::vector<std::string>& argv, const BinaryIdentity& merger) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  if (inputs.empty()) {
    throw UsageError("merge: no input directories");
  }
  // the inputs must be runs of one scenario with the same options
  std::vector<Json> manifests;
  manifests.reserve(inputs.size());
  for (const auto& d : inputs) {
    manifests.push_back(read_manifest(d));
  }
  RunPlan plan = plan_from_manifest(manifests.front());
  if (plan.binary.sha256.empty()) {
    throw UsageError("merge: " + inputs.front().string() +
                     " was made by an older vpfsim that did not record its binary; re-run it");
  }
  std::set<std::uint64_t> expected;
  std::string spec = plan.seeds_spec;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Json* id = json_find(manifests[i], "identity");
    const Json* id0 = json_find(manifests[0], "identity");
    for (const char* key : {"scenario_hash", "controller", "trajectories", "trajectory_every_ticks",
                            "trajectory_compression", "executable_sha256"}) {
      const auto a = identity_field(id, key);
      const auto b = identity_field(id0, key);
      const bool same = a && b && *a == *b;
      if (!same && std::string_view(key) == "executable_sha256") {
        const auto bi = BinaryIdentity::from_json(json_find(manifests[i], "binary"));
        throw UsageError("merge: " + inputs[i].string() + " was made by another vpfsim binary (" +
                         (bi ? bi->describe() : std::string("unknown")) + ") than " +
                         inputs[0].string() + " (" + plan.binary.describe() +
                         "); outputs are only byte-identical from one binary: re-run that "
                         "shard with the same binary");
      }
      if (!same) {
        throw UsageError("merge: " + inputs[i].string() + " and " + inputs[0].string() +
                         " differ in " + key + "; only runs of one configuration can be merged");
      }
    }
    const Json* s = json_find(manifests[i], "seeds");
    const auto all = seeds_from_text(s != nullptr ? json_string(s, "all").value_or("") : "");
    expected.insert(all.begin(), all.end());
    if (s != nullptr && json_string(s, "spec").value_or("") != spec) {
      spec.clear();
    }
  }
  plan.all_seeds.assign(expected.begin(), expected.end());
  plan.seeds = plan.all_seeds;
  plan.seeds_spec = spec.empty() ? format_seed_list(plan.all_seeds) : spec;
  plan.shard.reset();
  plan.out = out;
  plan.argv = argv;

  // find one complete record (and trajectory) per seed; only where it is is kept, not its text,
  // so that merging a large campaign holds a few bytes per seed
  std::map<std::uint64_t, std::size_t> found;  // seed -> index in inputs
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const RunPaths p(inputs[i], plan.compression);
    for (const auto& name : list_names(p.seeds, "seed_", ".csv")) {
      const auto seed = parse_seed_file_name(name, ".csv");
      if (!seed || expected.count(*seed) == 0) {
        continue;
      }
      const auto text = read_file(p.seeds / name);
      const auto rec = text ? parse_record(*text) : std::nullopt;
      if (!rec || rec->seed != *seed || rec->hash != plan.hash ||
          rec->executable_sha256 != plan.binary.sha256) {
        continue;
      }
      // a trajectory counts only with the bytes its record names (not one that merely exists)
      if (plan.trajectories && !rec->crashed() &&
          (rec->trajectory_sha256.empty() ||
           sha256_file(p.trajectory(*seed)) != rec->trajectory_sha256)) {
        continue;
      }
      const auto it = found.find(*seed);
      if (it != found.end()) {
        if (read_file(RunPaths(inputs[it->second]).record(*seed)) != text) {
          throw MergeError("merge: seed " + std::to_string(*seed) + " has different records in " +
                           inputs[it->second].string() + " and " + inputs[i].string());
        }
        continue;
      }
      found.emplace(*seed, i);
    }
  }
  std::vector<std::uint64_t> missing;
  for (const std::uint64_t s : expected) {
    if (found.count(s) == 0) {
      missing.push_back(s);
    }
  }
  if (!missing.empty()) {
    throw MergeError("merge: " + std::to_string(missing.size()) + " of " +
                     std::to_string(expected.size()) +
                     " seeds have no complete result in the inputs: " + format_seed_list(missing) +
                     " (re-run those shards with --resume, then merge again); nothing written");
  }

  // the output directory: locked first, then checked (empty, or a run of the same
  // configuration), so that a run or merge starting at the same moment cannot slip in between
  const RunPaths op(out, plan.compression);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw UsageError("merge: --out " + out.string() + " exists and is not a directory");
  }
  const bool existed = fs::exists(out, ec);
  fs::create_directories(out);
  DirLock lock;
  std::string holder;
  if (!lock.acquire(out, holder)) {
    throw UsageError(out.string() + " is in use by another vpfsim" +
                     (holder.empty() ? std::string() : " (pid " + holder + ")"));
  }
  try {
    if (fs::exists(out / "manifest.json", ec)) {
      const Json om = read_manifest(out);
      const Json* id = json_find(om, "identity");
      if (json_string(id, "scenario_hash") != std::optional<std::string>(plan.hash) ||
          json_string(id, "controller") != std::optional<std::string>(plan.controller) ||
          identity_field(id, "trajectory_compression") !=
              std::optional<Json>(compression_name(plan.compression))) {
        throw UsageError("merge: --out " + out.string() + " holds a run of another configuration");
      }
    } else if (fs::exists(out / "summary.csv", ec) || fs::exists(op.seeds, ec) ||
               fs::exists(op.trajectories, ec)) {
      throw UsageError("merge: --out " + out.string() +
                       " holds vpfsim outputs without a manifest; refusing to mix them");
    }
  } catch (const UsageError&) {
    if (!existed) {
      lock.release(true);
      fs::remove(out, ec);
    }
    throw;
  }
  lock.remove_on_release(true);
  remove_tmp_files(out);
  remove_tmp_files(op.seeds);
  remove_tmp_files(op.trajectories);
  fs::create_directories(op.seeds);
  if (plan.trajectories) {
    fs::create_directories(op.trajectories);
  }
  const auto copy_if_different = [&](const fs::path& from, const fs::path& to) {
    std::error_code e2;
    if (fs::exists(to, e2) && fs::equivalent(from, to, e2)) {
      return;
    }
    const auto data = read_file(from);
    if (!data) {
      throw IoError("cannot read " + from.string());
    }
    if (read_file(to) == data) {
      return;
    }
    atomic_write(to, *data);
  };

  // stream the records in seed order into the assembled files, as execute() does
  MergeResult result;
  result.report.records.reserve(found.size());
  Tables tables(out);
  for (const auto& [seed, input] : found) {
    const RunPaths ip(inputs[input], plan.compression);
    const auto text = read_file(ip.record(seed));
    auto rec = text ? parse_record(*text) : std::nullopt;
    if (!rec || rec->seed != seed || rec->hash != plan.hash) {
      throw MergeError("merge: the record of seed " + std::to_string(seed) + " in " +
                       inputs[input].string() + " changed during the merge; merge again");
    }
    if (plan.trajectories && !rec->crashed()) {
      if (sha256_file(ip.trajectory(seed)) != rec->trajectory_sha256) {
        throw MergeError("merge: the trajectory of seed " + std::to_string(seed) + " in " +
                         inputs[input].string() + " changed during the merge; merge again");
      }
      copy_if_different(ip.trajectory(seed), op.trajectory(seed));
    }
    if (fs::exists(ip.meta(seed), ec)) {
      copy_if_different(ip.meta(seed), op.meta(seed));
    }
    copy_if_different(ip.record(seed), op.record(seed));
    tables.append(*rec);
    result.report.crashed += rec->crashed() ? 1 : 0;
    result.report.records.push_back(table_fields(std::move(*rec)));
  }
  result.report.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json extra = Json::object();
  Json from = Json::array();
  for (const auto& d : inputs) {
    from.push_back(Json(fs::absolute(d, ec).string()));
  }
  extra["merged_from"] = from;
  extra["merged_by_vpf_version"] = Json(merger.version);
  extra["merged_by"] = merger.to_json();
  extra["outputs"] = tables.hashes();
  // the tables and the manifest all or none, as a run writes them
  const auto manifest =
      manifest_file(plan, result.report.crashed > 0 ? "crashed" : "complete", started, utc_now(),
                    result.report.wall_s, extra, result.report.records);
  commit_together({&tables.summary, &tables.robots, manifest.get()});
  result.plan = plan;
  return result;
}

}  // namespace vpfsim
