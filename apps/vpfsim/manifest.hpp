// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// manifest.json: its head, its per-seed entries (streamed, never held as one tree), the tables
/// committed with it, and reading a manifest back (docs/run-directory.md lists its keys).

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "records.hpp"
#include "run_plan.hpp"
#include "seeds.hpp"

namespace vpfsim {

/// manifest.json without its per-seed entries: every key in file order, `seed_status` last and
/// empty (write_manifest streams the entries into it).
inline Json manifest_head(const RunPlan& plan, const std::string& status,
                          const std::string& started, const std::string& finished, double wall_s,
                          const Json& extra) {
  Json m = Json::object();
  m["format"] = Json("vpfsim-run");
  m["format_version"] = Json(kManifestFormatVersion);
  m["status"] = Json(status);
  m["vpf_version"] = Json(plan.vpf_version);
  m["binary"] = plan.binary.to_json();
  m["dependencies"] = plan.dependencies;
  Json sc = Json::object();
  sc["name"] = Json(plan.scenario_name);
  sc["argument"] = Json(plan.scenario_arg);
  sc["source"] = Json(plan.scenario_source);
  sc["hash"] = Json(plan.hash);
  sc["canonical"] = Json(plan.canonical);
  m["scenario"] = sc;
  m["controller"] = Json(plan.controller);
  Json ov = Json::array();
  for (const auto& [k, v] : plan.overrides) {
    Json o = Json::object();
    o["key"] = Json(k);
    o["value"] = Json(v);
    ov.push_back(o);
  }
  m["overrides"] = ov;
  Json seeds = Json::object();
  seeds["spec"] = Json(plan.seeds_spec);
  seeds["all"] = Json(format_seed_list(plan.all_seeds));
  seeds["all_count"] = Json(plan.all_seeds.size());
  seeds["shard"] = plan.shard
                       ? Json(format_int(plan.shard->index) + "/" + format_int(plan.shard->count))
                       : Json(nullptr);
  seeds["run"] = Json(format_seed_list(plan.seeds));
  seeds["run_count"] = Json(plan.seeds.size());
  m["seeds"] = seeds;
  m["trajectories"] = Json(plan.trajectories);
  // --trajectory-period in seconds and in ticks, and --compress (issue #21)
  m["trajectory_period_s"] = json_number(plan.trajectory_period_s);
  m["trajectory_every_ticks"] = Json(plan.trajectory_every_ticks);
  m["trajectory_compression"] = Json(compression_name(plan.compression));
  m["identity"] = identity_json(plan);
  Json inv = Json::object();
  Json argv = Json::array();
  for (const auto& a : plan.argv) {
    argv.push_back(Json(a));
  }
  inv["argv"] = argv;
  inv["host"] = Json(host_name());
  std::error_code ec;
  inv["cwd"] = Json(fs::current_path(ec).string());
  inv["out_dir"] = Json(fs::absolute(plan.out, ec).string());
  inv["jobs"] = Json(plan.jobs);
  inv["threads"] = Json(plan.threads);
  inv["pid"] = Json(static_cast<long>(::getpid()));
  m["invocation"] = inv;
  m["started_utc"] = Json(started);
  m["finished_utc"] = finished.empty() ? Json(nullptr) : Json(finished);
  m["wall_s"] = finished.empty() ? Json(nullptr) : json_number(wall_s);
  for (const auto& [key, value] : extra.items()) {
    m[key] = value;
  }
  m["seed_status"] = Json::array();
  return m;
}

/// Reads and validates the record of `seed` in `paths`; nullopt if missing or not complete.
inline std::optional<SeedRecord> load_record(const RunPaths& paths, std::uint64_t seed) {
  const auto text = read_file(paths.record(seed));
  if (!text) {
    return std::nullopt;
  }
  auto rec = parse_record(*text);
  if (!rec || rec->seed != seed) {
    return std::nullopt;
  }
  return rec;
}

/// The seed_status entry of manifest.json for `r`: its status from the record, wall time, host
/// and finish time from the seed's metadata file.
inline Json seed_entry(const RunPaths& paths, const SeedRecord& r) {
  Json e = Json::object();
  e["seed"] = Json(r.seed);
  e["outcome"] = Json(r.outcome);
  if (r.crashed()) {
    e["crash_reason"] = Json(r.crash_reason);
  }
  if (!r.trajectory_sha256.empty()) {
    e["trajectory_sha256"] = Json(r.trajectory_sha256);
  }
  const auto meta_text = read_file(paths.meta(r.seed));
  const auto meta = meta_text ? json_parse(*meta_text) : std::nullopt;
  if (meta && meta->is_object()) {
    const Json* w = json_find(meta, "wall_s");
    e["wall_s"] = w != nullptr ? *w : Json(nullptr);
    const Json* h = json_find(meta, "host");
    e["host"] = h != nullptr ? *h : Json(nullptr);
    const Json* f = json_find(meta, "finished_utc");
    e["finished_utc"] = f != nullptr ? *f : Json(nullptr);
  } else {
    e["wall_s"] = Json(nullptr);
  }
  return e;
}

/// plan.out/manifest.json, written but not yet committed: manifest_head() with one seed_status
/// entry per record. The entries are streamed one at a time into the file, never built as one tree
/// or one string: on a campaign of many seeds those cost kilobytes per seed (issue #10, soak). The
/// bytes are those of manifest_head() with the entries set and dump()ed (a unit test checks it);
/// --resume, merge and users' scripts read this file.
inline std::unique_ptr<AtomicFile> manifest_file(const RunPlan& plan, const std::string& status,
                                                 const std::string& started,
                                                 const std::string& finished, double wall_s,
                                                 const Json& extra,
                                                 const std::vector<SeedRecord>& records) {
  std::string head = json_pretty(manifest_head(plan, status, started, finished, wall_s, extra));
  // seed_status is the last key and empty, so the dump ends with its `[]` and the closing
  // brace; the entries go in between, laid out as dump() lays out an array of objects
  constexpr std::string_view kEmptyTail = "[]\n}\n";
  if (head.size() < kEmptyTail.size() ||
      std::string_view(head).substr(head.size() - kEmptyTail.size()) != kEmptyTail) {
    throw std::logic_error("manifest_head: seed_status is not the last key");
  }
  auto f = std::make_unique<AtomicFile>(plan.out / "manifest.json");
  if (records.empty()) {
    f->write(head);
    return f;
  }
  head.resize(head.size() - kEmptyTail.size());
  f->write(head);
  f->write("[\n");
  const RunPaths paths(plan);
  std::string entry;
  for (std::size_t i = 0; i < records.size(); ++i) {
    entry.assign("    ");
    json_pretty_nested(entry, seed_entry(paths, records[i]), 4);
    entry += i + 1 < records.size() ? ",\n" : "\n";
    f->write(entry);
  }
  f->write("  ]\n}\n");
  return f;
}

/// manifest_file(), committed.
inline void write_manifest(const RunPlan& plan, const std::string& status,
                           const std::string& started, const std::string& finished, double wall_s,
                           const Json& extra, const std::vector<SeedRecord>& records) {
  manifest_file(plan, status, started, finished, wall_s, extra, records)->commit();
}

/// summary.csv and robots.csv being assembled in DIR: the headers, then each record's rows in
/// seed order; hashed as they are written, for manifest.json's `outputs`. Committed by the
/// caller together with the manifest (commit_together).
class Tables {
 public:
  explicit Tables(const fs::path& dir) : summary(dir / "summary.csv"), robots(dir / "robots.csv") {
    put(summary, summary_hash_, std::string(kSummaryHeader) + "\n");
    put(robots, robots_hash_, std::string(kRobotsHeader) + "\n");
  }

  void append(const SeedRecord& rec) {
    put(summary, summary_hash_, rec.summary_line + "\n");
    for (const auto& l : rec.robot_lines) {
      put(robots, robots_hash_, l + "\n");
    }
  }

  /// {"summary.csv": "sha256:…", "robots.csv": "sha256:…"}; call once, after the last append.
  Json hashes() {
    Json j = Json::object();
    j["summary.csv"] = Json(summary_hash_.hex());
    j["robots.csv"] = Json(robots_hash_.hex());
    return j;
  }

  AtomicFile summary, robots;

 private:
  static void put(AtomicFile& f, Sha256& h, const std::string& text) {
    f.write(text);
    h.update(text);
  }

  Sha256 summary_hash_, robots_hash_;
};

/// `rec` without its row text and hash, which the end-of-run table does not use: a report then
/// holds a fixed couple of hundred bytes per seed, so memory stays flat over a long campaign.
inline SeedRecord table_fields(SeedRecord rec) {
  std::string().swap(rec.summary_line);
  std::vector<std::string>().swap(rec.robot_lines);
  std::string().swap(rec.hash);
  std::string().swap(rec.executable_sha256);
  return rec;
}

/// The seeds of a compact seed list as manifest.json writes it ("" = none).
inline std::vector<std::uint64_t> seeds_from_text(const std::string& compact) {
  return compact.empty() ? std::vector<std::uint64_t>{} : parse_seed_spec(compact);
}

/// DIR/manifest.json without its per-seed entries, if it is a vpfsim manifest (its `format` and
/// `identity`); nullopt when it is missing, unreadable or someone else's.
inline std::optional<Json> read_vpfsim_manifest(const fs::path& dir) {
  const auto text = read_file(dir / "manifest.json");
  auto m = text ? json_parse(*text, "seed_status") : std::nullopt;
  if (!m || !m->is_object() ||
      json_string(m, "format") != std::optional<std::string>("vpfsim-run") ||
      json_find(m, "identity") == nullptr || !json_find(m, "identity")->is_object()) {
    return std::nullopt;
  }
  return m;
}

}  // namespace vpfsim
