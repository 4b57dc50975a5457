// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The batch runner: a pool of forked worker processes (one seed per child, J at a time),
/// durable per-seed outputs, resume, and the final summary/robots/manifest files.
///
/// Why processes: Box2D 2.4 has mutable globals and a dependency may abort; a child that dies
/// costs only its seed, which the parent records as `crashed` with the signal. Children die
/// with the parent (PR_SET_PDEATHSIG + a getppid check), so nothing keeps writing after a
/// `kill -9`. Outputs depend only on the seed: never on --jobs, the shard or the schedule.
///
/// Test hooks (environment, for tests/app only): VPFSIM_TEST_CRASH_SEED=N[,M...] makes the
/// worker of those seeds raise SIGSEGV before running; VPFSIM_TEST_SEED_DELAY_MS=D makes every
/// worker sleep D ms after its trajectory and before its record (to kill runs mid-way).

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <vpf/sim/run.hpp>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "records.hpp"
#include "seeds.hpp"

#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace vpfsim {

/// Runs one seed (the real one calls vpf::sim::run_seed; tests may pass a fake). `on_sample` is
/// set when the run writes trajectories: the samples stream through it to the file as the seed
/// runs. Samples left in SeedResult::trajectory (a fake that ignores the sink) are written too.
using SeedFn =
    std::function<vpf::sim::SeedResult(std::uint64_t seed, const vpf::sim::SampleSink& on_sample)>;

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
  bool trajectories = true;
  int jobs = 1;
  bool quiet = false;
  bool progress = false;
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
  const RunPaths paths(plan.out);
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

/// True when `dir` does not exist or holds nothing but our lock file.
inline bool is_missing_or_fresh(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    return true;
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().filename() != kLockName) {
      return false;
    }
  }
  return !ec;
}

/// Checks that an existing DIR may be resumed with `plan`; throws UsageError otherwise. Reads
/// only. An absent or empty DIR is fine (a fresh start).
inline void check_resumable(const RunPlan& plan) {
  const RunPaths paths(plan.out);
  if (is_missing_or_fresh(plan.out)) {
    return;
  }
  const fs::path manifest = plan.out / "manifest.json";
  const auto binary_differs = [&](const std::string& there) {
    return UsageError("--resume: the run in " + plan.out.string() +
                      " was made by another vpfsim binary (executable " +
                      (there.empty() ? std::string("unknown") : there) + ", now " +
                      plan.binary.describe() +
                      "); outputs are only byte-identical from one binary: resume with that "
                      "binary, or start a new --out");
  };
  std::error_code ec;
  if (fs::exists(manifest, ec)) {
    const auto m = read_vpfsim_manifest(plan.out);
    if (!m) {
      throw UsageError("--resume: " + manifest.string() +
                       " is not a vpfsim manifest (unreadable or wrong format)");
    }
    const Json* id = json_find(m, "identity");
    const Json want = identity_json(plan);
    // how a value reads on the command line: the option, not the manifest's field
    using Show = std::string (*)(const Json*);
    const Show plain = [](const Json* v) -> std::string {
      return v == nullptr            ? "?"
             : v->is_null()          ? "none"
             : json_text(*v).empty() ? "the scenario's own"
                                     : json_text(*v);
    };
    const Show trajectories = [](const Json* v) -> std::string {
      return v == nullptr || !v->is_boolean() ? "?"
             : v->get<bool>()                 ? "with trajectories"
                                              : "--no-trajectories";
    };
    const auto diff = [&](const char* key, const std::string& what, Show show) {
      const std::string there = show(json_find(id, key));
      const std::string now = show(json_find(want, key));
      if (there != now) {
        throw UsageError("--resume: " + what + " differs from the run in " + plan.out.string() +
                         " (there: " + there + ", now: " + now +
                         "); use the same options or a new --out");
      }
    };
    diff("scenario_hash", "the scenario (after --set overrides; canonical-text hash)", plain);
    diff("controller", "--controller", plain);
    diff("trajectories", "--no-trajectories", trajectories);
    diff("all_seeds", "--seeds", plain);
    diff("shard", "--shard", plain);
    const auto there = BinaryIdentity::from_json(json_find(m, "binary"));
    if (!there || !there->same_binary(plan.binary)) {
      throw binary_differs(there ? there->describe() : std::string("unknown (an older vpfsim)"));
    }
    return;
  }
  // killed before the manifest existed: the records carry the scenario hash and the binary
  // (the lock file proves nothing: this run has just made it)
  const bool ours = fs::is_directory(paths.seeds, ec);
  for (const auto& name : list_names(paths.seeds, "seed_", ".csv")) {
    const auto text = read_file(paths.seeds / name);
    const auto rec = text ? parse_record(*text) : std::nullopt;
    if (rec && rec->hash != plan.hash) {
      throw UsageError("--resume: the records in " + paths.seeds.string() +
                       " were made with another scenario (hash " + rec->hash + ", now " +
                       plan.hash + "); use the same options or a new --out");
    }
    if (rec && rec->executable_sha256 != plan.binary.sha256) {
      throw binary_differs(rec->executable_sha256);
    }
  }
  if (!ours) {
    throw UsageError("--resume: " + plan.out.string() +
                     " is not empty and does not look like a vpfsim output directory");
  }
}

/// Checks that --overwrite may clear DIR: it must hold a vpfsim manifest. Throws UsageError.
inline Json check_overwritable(const RunPlan& plan) {
  auto m = read_vpfsim_manifest(plan.out);
  if (!m) {
    throw UsageError("--overwrite: " + plan.out.string() +
                     " has no vpfsim manifest.json, so it is not (or no longer) a vpfsim run; "
                     "refusing to delete anything in it");
  }
  return *m;
}

/// Removes what an earlier vpfsim run recorded in `manifest` wrote to DIR, and nothing else:
/// the tables, and in seeds/, trajectories/ and pictures/ only the files named after one of
/// that run's seeds (and our temporaries). A folder is removed only when that leaves it empty,
/// so a file a user put there survives --overwrite (issue #16).
inline void remove_recorded_outputs(const fs::path& dir, const Json& manifest) {
  const Json* seeds = json_find(manifest, "seeds");
  const auto list = seeds_from_text(seeds != nullptr ? json_string(seeds, "run").value_or("") : "");
  const std::set<std::uint64_t> ran(list.begin(), list.end());
  std::error_code ec;
  for (const char* name : {"summary.csv", "robots.csv"}) {
    fs::remove(dir / name, ec);
  }
  const RunPaths paths(dir);
  const auto clear = [&](const fs::path& sub, std::initializer_list<const char*> suffixes) {
    if (!fs::is_directory(sub, ec)) {
      return;
    }
    remove_tmp_files(sub);
    for (const char* suffix : suffixes) {
      for (const auto& name : list_names(sub, "seed_", suffix)) {
        const auto seed = parse_seed_file_name(name, suffix);
        if (seed && ran.count(*seed) != 0) {
          fs::remove(sub / name, ec);
        }
      }
    }
    if (fs::is_empty(sub, ec)) {
      fs::remove(sub, ec);
    }
  };
  clear(paths.seeds, {".csv", ".json"});
  clear(paths.trajectories, {".csv"});
  clear(dir / "pictures", {".svg"});
}

/// Progress bar on stderr (only used when stderr is a terminal and not --quiet).
class Progress {
 public:
  Progress(bool enabled, std::size_t total, std::size_t already)
      : enabled_(enabled)
      , total_(total)
      , done_(already)
      , already_(already)
      , start_(std::chrono::steady_clock::now()) {
    draw();
  }

  void advance(int crashed_so_far) {
    ++done_;
    crashed_ = crashed_so_far;
    draw();
  }

  void finish() {
    if (enabled_) {
      std::fputs("\r\033[K", stderr);
      std::fflush(stderr);
    }
  }

 private:
  void draw() {
    if (!enabled_) {
      return;
    }
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int width = 30;
    const double frac =
        total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
    const int fill = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar.resize(static_cast<std::size_t>(width), '.');
    char buf[160];
    std::snprintf(buf, sizeof buf, "\r\033[K[%s] %zu/%zu seeds  %.0f s", bar.c_str(), done_, total_,
                  el);
    std::string line = buf;
    const std::size_t ran = done_ - already_;
    if (ran > 0 && done_ < total_) {
      const double eta = el / static_cast<double>(ran) * static_cast<double>(total_ - done_);
      std::snprintf(buf, sizeof buf, ", ETA %.0f s", eta);
      line += buf;
    }
    if (crashed_ > 0) {
      line += "  " + std::to_string(crashed_) + " crashed";
    }
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
  }

  bool enabled_;
  std::size_t total_, done_, already_;
  int crashed_ = 0;
  std::chrono::steady_clock::time_point start_;
};

namespace detail {

// set by the SIGINT/TERM/HUP handler: a signal handler can only talk through a global
inline volatile std::sig_atomic_t g_stop_signal =
    0;  // NOLINT(cppcoreguidelines-avoid-non-const-global-variables)

/// Worker exit statuses: an exception escaped run_seed (the seed is `crashed`, reason
/// `exception`), or the worker could not write its files (the run stops with exit status 1).
inline constexpr int kWorkerExceptionExit = 70;
inline constexpr int kWorkerIoExit = 71;

inline void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

inline bool env_seed_listed(const char* var, std::uint64_t seed) {
  const char* v = std::getenv(var);
  if (v == nullptr || *v == '\0') {
    return false;
  }
  try {
    const auto seeds = parse_seed_spec(v);
    return std::binary_search(seeds.begin(), seeds.end(), seed);
  } catch (const UsageError&) {
    return false;
  }
}

/// The body of a worker process. Never returns.
[[noreturn]] inline void worker_main(const RunPlan& plan, const SeedFn& fn, std::uint64_t seed,
                                     pid_t parent) {
  // die with the parent, even if it already died between fork and prctl
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) {
    ::_exit(99);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
  // stdout belongs to the parent's table; anything a dependency prints goes to stderr
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  const RunPaths paths(plan.out);
  try {
    if (env_seed_listed("VPFSIM_TEST_CRASH_SEED", seed)) {
      std::signal(SIGSEGV, SIG_DFL);
      std::raise(SIGSEGV);
    }
    const auto t0 = std::chrono::steady_clock::now();
    // the trajectory streams to its file as the seed runs (memory stays flat however long the
    // seed), hashed on the way for the record
    std::optional<AtomicFile> trajectory;
    Sha256 trajectory_hash;
    const auto put = [&](std::string_view text) {
      trajectory->write(text);
      trajectory_hash.update(text);
    };
    vpf::sim::SampleSink sink;
    if (plan.trajectories) {
      trajectory.emplace(paths.trajectory(seed));
      put(std::string(kTrajectoryHeader) + "\n");
      sink = [&put, line = std::string()](const vpf::sim::TrajectorySample& sample) mutable {
        line = trajectory_row(sample);
        line += '\n';
        put(line);
      };
    }
    vpf::sim::SeedResult r = fn(seed, sink);
    r.seed = seed;
    std::string trajectory_sha256;
    if (trajectory) {
      for (const auto& sample : r.trajectory) {
        sink(sample);
      }
      trajectory->commit();
      trajectory_sha256 = trajectory_hash.hex();
    }
    if (const char* d = std::getenv("VPFSIM_TEST_SEED_DELAY_MS"); d != nullptr) {
      if (const auto ms = parse_u64(d)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(*ms));
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Json meta = Json::object();
    meta["seed"] = Json(seed);
    meta["outcome"] = Json(r.outcome);
    meta["wall_s"] = json_number(wall);
    meta["host"] = Json(host_name());
    meta["pid"] = Json(static_cast<long>(::getpid()));
    meta["finished_utc"] = Json(utc_now());
    atomic_write(paths.meta(seed), json_pretty(meta));
    // the record last: its presence means the seed is done
    atomic_write(paths.record(seed), make_record(record_keys(plan, trajectory_sha256), r));
  } catch (const IoError& e) {
    // not the seed's fault (disk full, permissions): the parent stops the whole run
    std::fprintf(stderr, "vpfsim: seed %llu: error: %s\n", static_cast<unsigned long long>(seed),
                 e.what());
    std::fflush(stderr);
    ::_exit(kWorkerIoExit);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpfsim: seed %llu: error: %s\n", static_cast<unsigned long long>(seed),
                 e.what());
    std::fflush(stderr);
    ::_exit(kWorkerExceptionExit);
  } catch (...) {
    std::fprintf(stderr, "vpfsim: seed %llu: error: unknown exception\n",
                 static_cast<unsigned long long>(seed));
    ::_exit(kWorkerExceptionExit);
  }
  std::fflush(stderr);
  ::_exit(0);
}

}  // namespace detail

/// Whether DIR may be used by `plan`: new or empty; with --resume a run of the same
/// configuration and binary; with --overwrite a vpfsim run (its manifest is returned, for
/// remove_recorded_outputs). Throws UsageError. Called with DIR locked.
inline std::optional<Json> check_out_dir(const RunPlan& plan) {
  if (is_missing_or_fresh(plan.out)) {
    return std::nullopt;
  }
  if (plan.resume) {
    check_resumable(plan);
    return std::nullopt;
  }
  if (plan.overwrite) {
    return check_overwritable(plan);
  }
  throw UsageError("--out " + plan.out.string() +
                   " exists and is not empty; use --resume to continue that run, "
                   "--overwrite to replace it, or another directory");
}

/// Takes DIR for this run: creates it, locks it, and only then checks that it may be used
/// (check_out_dir), so that two runs started at once on one new DIR cannot both pass the check
/// (issue #16). Then --overwrite removes the old run's recorded outputs, stale temporaries go,
/// and the `running` manifest is written. Throws UsageError with nothing written: a directory
/// it created is removed again, a lock file it created too.
inline void prepare_dir(const RunPlan& plan, DirLock& lock, const std::string& started) {
  const RunPaths paths(plan.out);
  std::error_code ec;
  const bool existed = fs::exists(plan.out, ec);
  fs::create_directories(plan.out);
  std::string holder;
  if (!lock.acquire(plan.out, holder)) {
    throw UsageError(plan.out.string() + " is in use by another vpfsim" +
                     (holder.empty() ? std::string() : " (pid " + holder + ")"));
  }
  std::optional<Json> old;
  try {
    old = check_out_dir(plan);
  } catch (const UsageError&) {
    if (!existed) {
      lock.release(true);
      fs::remove(plan.out, ec);
    }
    throw;
  }
  lock.remove_on_release(true);  // a vpfsim run directory from here on
  if (old) {
    remove_recorded_outputs(plan.out, *old);
  }
  remove_tmp_files(plan.out);
  remove_tmp_files(paths.seeds);
  remove_tmp_files(paths.trajectories);
  fs::create_directories(paths.seeds);
  if (plan.trajectories) {
    fs::create_directories(paths.trajectories);
  }
  write_manifest(plan, "running", started, "", 0, Json::object(), {});
}

namespace detail {

/// Installs the stop handlers (SIGINT, SIGTERM, SIGHUP) for its lifetime. No SA_RESTART, so a
/// blocking waitpid returns EINTR and the pool notices at once.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction sa {};

    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    g_stop_signal = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    sigaction(SIGHUP, &sa, &old_hup_);
  }

  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
  }

 private:
  struct sigaction old_int_ {};

  struct sigaction old_term_ {};

  struct sigaction old_hup_ {};
};

/// A running worker.
struct Running {
  std::uint64_t seed = 0;
  std::chrono::steady_clock::time_point start;
};

/// The live workers. The destructor kills and reaps whatever is left, also when an exception
/// leaves execute(), and removes their temporary files.
class Workers {
 public:
  explicit Workers(const RunPaths& paths) : paths_(paths) {}

  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  ~Workers() { kill_all(); }

  void add(pid_t pid, std::uint64_t seed) {
    running_.emplace(pid, Running{seed, std::chrono::steady_clock::now()});
  }

  [[nodiscard]] std::size_t size() const { return running_.size(); }

  [[nodiscard]] bool empty() const { return running_.empty(); }

  /// Removes and returns the worker `pid` (nullopt if it is not one of ours).
  std::optional<Running> take(pid_t pid) {
    const auto it = running_.find(pid);
    if (it == running_.end()) {
      return std::nullopt;
    }
    const Running r = it->second;
    running_.erase(it);
    return r;
  }

  void forget_tmp_files(pid_t pid) const {
    remove_tmp_files(paths_.seeds, pid);
    remove_tmp_files(paths_.trajectories, pid);
  }

  void kill_all() {
    for (const auto& [pid, r] : running_) {
      ::kill(pid, SIGKILL);
    }
    for (const auto& [pid, r] : running_) {
      int st = 0;
      ::waitpid(pid, &st, 0);
      forget_tmp_files(pid);
    }
    running_.clear();
  }

 private:
  const RunPaths& paths_;
  std::map<pid_t, Running> running_;
};

/// The seeds of the plan still to run. A seed is done when it has a complete record of this
/// scenario and binary that is not `crashed`, and, when trajectories are on, a trajectory file
/// whose SHA-256 is the one its record names (a truncated or edited file is not trusted);
/// anything else of it is removed so that it is redone from scratch.
inline std::vector<std::uint64_t> pending_seeds(const RunPlan& plan, const RunPaths& paths,
                                                RunReport& report) {
  std::vector<std::uint64_t> pending;
  for (const std::uint64_t s : plan.seeds) {
    const auto rec = load_record(paths, s);
    std::error_code ec;
    const bool done =
        rec && rec->hash == plan.hash && !rec->crashed() &&
        rec->executable_sha256 == plan.binary.sha256 &&
        (!plan.trajectories || (!rec->trajectory_sha256.empty() &&
                                sha256_file(paths.trajectory(s)) == rec->trajectory_sha256));
    if (done) {
      ++report.resumed;
      continue;
    }
    fs::remove(paths.record(s), ec);
    fs::remove(paths.meta(s), ec);
    fs::remove(paths.trajectory(s), ec);
    pending.push_back(s);
  }
  return pending;
}

/// Writes the `crashed` record (and metadata) of a worker that died.
inline void record_crash(const RunPlan& plan, const RunPaths& paths, pid_t pid, const Running& r,
                         const std::string& reason) {
  std::error_code ec;
  fs::remove(paths.trajectory(r.seed), ec);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
  Json meta = Json::object();
  meta["seed"] = Json(r.seed);
  meta["outcome"] = Json("crashed");
  meta["crash_reason"] = Json(reason);
  meta["wall_s"] = json_number(wall);
  meta["host"] = Json(host_name());
  meta["pid"] = Json(static_cast<long>(pid));
  meta["finished_utc"] = Json(utc_now());
  atomic_write(paths.meta(r.seed), json_pretty(meta));
  atomic_write(paths.record(r.seed),
               make_crash_record(record_keys(plan), r.seed, plan.robots, reason));
  if (plan.progress) {
    std::fputs("\r\033[K", stderr);
  }
  std::fprintf(stderr, "vpfsim: seed %llu crashed (%s); the other seeds are unaffected\n",
               static_cast<unsigned long long>(r.seed), reason.c_str());
}

/// Why a finished worker did not leave a complete record: "" when it did, else the crash
/// reason (SIGSEGV, exception, exit_N, no_record).
inline std::string crash_reason(const RunPaths& paths, std::uint64_t seed, int status) {
  if (WIFSIGNALED(status)) {
    return signal_name(WTERMSIG(status));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    return WEXITSTATUS(status) == kWorkerExceptionExit
               ? "exception"
               : "exit_" + std::to_string(WEXITSTATUS(status));
  }
  return load_record(paths, seed) ? std::string() : std::string("no_record");
}

/// Runs `pending` with at most plan.jobs workers until done, a stop signal, or a worker that
/// could not write (then returns its message).
inline std::string run_pool(const RunPlan& plan, const SeedFn& fn, const RunPaths& paths,
                            const std::vector<std::uint64_t>& pending, Workers& workers,
                            Progress& progress, RunReport& report) {
  const pid_t self = ::getpid();
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, plan.jobs));
  std::size_t next = 0;
  while ((next < pending.size() || !workers.empty()) && g_stop_signal == 0) {
    // keep J workers busy
    while (next < pending.size() && workers.size() < jobs && g_stop_signal == 0) {
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = ::fork();
      if (pid < 0) {
        if (workers.empty()) {
          throw IoError(std::string("fork failed: ") + std::strerror(errno));
        }
        break;  // retry after a worker has finished
      }
      if (pid == 0) {
        if (g_lock_fd >= 0) {
          ::close(g_lock_fd);  // only the parent holds the directory lock
        }
        worker_main(plan, fn, pending[next], self);
      }
      workers.add(pid, pending[next++]);
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;  // ECHILD: nothing left
    }
    const auto r = workers.take(pid);
    if (!r) {
      continue;  // not one of ours
    }
    workers.forget_tmp_files(pid);
    if (g_stop_signal != 0) {
      continue;  // its death may be the interrupt itself: not a crash
    }
    ++report.ran;
    if (WIFEXITED(st) && WEXITSTATUS(st) == kWorkerIoExit) {
      return "seed " + std::to_string(r->seed) + " could not write its outputs in " +
             plan.out.string() + " (see above); the run stopped, continue it with --resume";
    }
    if (const std::string why = crash_reason(paths, r->seed, st); !why.empty()) {
      record_crash(plan, paths, pid, *r, why);
      ++report.crashed;
    }
    progress.advance(report.crashed);
  }
  return "";
}

}  // namespace detail

/// Runs the plan's seeds that are not done yet and writes the final files. `fn` runs in forked
/// children only. Throws IoError when outputs cannot be written (the directory stays resumable).
inline RunReport execute(const RunPlan& plan, const SeedFn& fn) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started = utc_now();
  const RunPaths paths(plan.out);
  DirLock lock;
  prepare_dir(plan, lock, started);

  RunReport report;
  const std::vector<std::uint64_t> pending = detail::pending_seeds(plan, paths, report);
  {
    // stop cleanly on ^C / TERM / HUP: kill the workers, keep what is done
    const detail::StopSignals stop_signals;
    Progress progress(plan.progress, plan.seeds.size(), static_cast<std::size_t>(report.resumed));
    detail::Workers workers(paths);
    const std::string io_failure =
        detail::run_pool(plan, fn, paths, pending, workers, progress, report);
    workers.kill_all();
    progress.finish();
    report.signal = detail::g_stop_signal;
    report.interrupted = report.signal != 0 || !io_failure.empty();
    if (!io_failure.empty()) {
      try {
        write_manifest(plan, "failed", started, utc_now(), 0, Json::object(), {});
      } catch (const IoError&) {
        // the disk that failed the worker may fail this too; the old manifest stays
      }
      throw IoError(io_failure);
    }
  }

  // stream the records in seed order into the assembled files (written only when the run
  // is complete); the report keeps just the fields the table needs
  std::optional<Tables> tables;
  if (!report.interrupted) {
    tables.emplace(plan.out);
  }
  report.records.reserve(plan.seeds.size());
  for (const std::uint64_t s : plan.seeds) {
    auto rec = load_record(paths, s);
    if (rec) {
      if (tables) {
        tables->append(*rec);
      }
      report.records.push_back(table_fields(std::move(*rec)));
    } else if (!report.interrupted) {
      throw IoError("seed " + std::to_string(s) + " has no complete record in " +
                    paths.seeds.string());
    }
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json extra = Json::object();
  Json counts = Json::object();
  counts["seeds"] = Json(plan.seeds.size());
  counts["done"] = Json(report.records.size());
  counts["resumed"] = Json(report.resumed);
  counts["crashed"] = Json(report.crashed);
  extra["counts"] = counts;
  if (report.interrupted) {
    write_manifest(plan, "interrupted", started, utc_now(), report.wall_s, extra, report.records);
    return report;
  }
  // all three or none: a full disk must not leave a new summary.csv beside an old robots.csv
  // (scripts take a summary.csv for a finished run)
  std::string failure;
  try {
    Json done = extra;
    done["outputs"] = tables->hashes();
    const auto manifest = manifest_file(plan, report.crashed > 0 ? "crashed" : "complete", started,
                                        utc_now(), report.wall_s, done, report.records);
    commit_together({&tables->summary, &tables->robots, manifest.get()});
  } catch (const IoError& e) {
    failure = e.what();
  }
  if (!failure.empty()) {
    // the tables' temporaries are gone now, which frees the space a full disk needs for a
    // manifest that says so rather than one still saying "running"
    tables.reset();
    extra["error"] = Json(failure);
    try {
      write_manifest(plan, "failed", started, utc_now(), report.wall_s, extra, report.records);
    } catch (const IoError&) {
      // the disk is still full: the old "running" manifest stays, resumable all the same
    }
    throw IoError(failure + "; every seed is kept in " + paths.seeds.string() +
                  ": free some space and continue with --resume");
  }
  lock.remove_on_release(true);
  return report;
}

}  // namespace vpfsim
