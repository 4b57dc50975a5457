// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Taking a run directory: the lock first, then the checks (new or empty, --resume of the same
/// configuration and binary, --overwrite of a vpfsim run), and --overwrite removing only what the
/// recorded run wrote (issue #16).

#include <algorithm>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fsutil.hpp"
#include "identity.hpp"
#include "json.hpp"
#include "manifest.hpp"
#include "records.hpp"
#include "run_plan.hpp"
#include "seeds.hpp"

namespace vpfsim {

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

/// Where two canonical scenario texts first differ, line by line: the setting's key path and
/// both values, e.g. `robots[1].params.k_t = 0.2 there, 0.3 now`; "" when no line differs.
/// The path follows the [table] and [[array]] headers above the line (the same in both texts up
/// to there).
inline std::string canonical_difference(std::string_view there, std::string_view now) {
  const auto a = split_lines(there, nullptr);
  const auto b = split_lines(now, nullptr);
  std::map<std::string, int> elements;  // [[array]] name -> elements so far
  std::string table;
  // "robots.params" under [[robots]] is robots[<its element>].params
  const auto path_of = [&elements](const std::string& dotted) {
    std::string path, prefix;
    std::size_t start = 0;
    while (start <= dotted.size()) {
      const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
      const std::string part = dotted.substr(start, dot - start);
      prefix += (prefix.empty() ? "" : ".") + part;
      path += (path.empty() ? "" : ".") + part;
      if (const auto it = elements.find(prefix); it != elements.end()) {
        path += "[" + std::to_string(it->second - 1) + "]";
      }
      start = dot + 1;
    }
    return path;
  };
  const auto header = [](std::string_view l) {
    return l.size() > 2 && l.front() == '[' && l.back() == ']';
  };
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string_view la = i < a.size() ? a[i] : std::string_view("(nothing)");
    const std::string_view lb = i < b.size() ? b[i] : std::string_view("(nothing)");
    if (la != lb) {
      if (header(la) || header(lb)) {
        return "the tables differ under " + (table.empty() ? std::string("the top level") : table) +
               ": " + std::string(la) + " there, " + std::string(lb) + " now";
      }
      const auto key_of = [](std::string_view l) {
        return std::string(l.substr(0, std::min(l.find(" = "), l.size())));
      };
      const auto value_of = [](std::string_view l) {
        const std::size_t eq = l.find(" = ");
        return std::string(eq == std::string_view::npos ? l : l.substr(eq + 3));
      };
      const std::string key = key_of(la) == key_of(lb) ? key_of(la) : key_of(la) + "/" + key_of(lb);
      return (table.empty() ? key : table + "." + key) + " = " + value_of(la) + " there, " +
             value_of(lb) + " now";
    }
    if (header(la)) {
      const bool array = la.size() > 4 && la[1] == '[';
      const std::string name(la.substr(array ? 2 : 1, la.size() - (array ? 4 : 2)));
      if (array) {
        ++elements[name];
      }
      table = path_of(name);
    }
  }
  return "";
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
    const Show period = [](const Json* v) -> std::string {
      return v == nullptr || !v->is_number_integer() ? "?"
             : v->get<long long>() == 1              ? "every tick"
                                                     : "every " + json_text(*v) + " ticks";
    };
    const auto diff = [&](const char* key, const std::string& what, Show show) {
      const auto a = identity_field(id, key);
      const auto b = identity_field(&want, key);
      const std::string there = show(a ? &*a : nullptr);
      const std::string now = show(b ? &*b : nullptr);
      if (there != now) {
        throw UsageError("--resume: " + what + " differs from the run in " + plan.out.string() +
                         " (there: " + there + ", now: " + now +
                         "); use the same options or a new --out");
      }
    };
    // which setting differs, with both values, rather than two hashes
    if (plain(json_find(id, "scenario_hash")) != plan.hash) {
      const auto canonical = json_string(json_find(m, "scenario"), "canonical");
      const std::string where = canonical ? canonical_difference(*canonical, plan.canonical) : "";
      if (!where.empty()) {
        throw UsageError("--resume: the scenario (after --set overrides) differs from the run in " +
                         plan.out.string() + ": " + where +
                         "; use the same options or a new --out");
      }
    }
    diff("scenario_hash", "the scenario (after --set overrides; canonical-text hash)", plain);
    diff("controller", "--controller", plain);
    diff("trajectories", "--no-trajectories", trajectories);
    diff("all_seeds", "--seeds", plain);
    diff("shard", "--shard", plain);
    diff("trajectory_every_ticks", "--trajectory-period", period);
    diff("trajectory_compression", "--compress", plain);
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
  clear(paths.trajectories, {".csv", ".csv.zst"});
  clear(paths.pictures, {".svg"});
}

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
  const RunPaths paths(plan);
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
  remove_tmp_files(paths.pictures);  // a picture's, when the run was killed while drawing it
  fs::create_directories(paths.seeds);
  if (plan.trajectories) {
    fs::create_directories(paths.trajectories);
  }
  write_manifest(plan, "running", started, "", 0, Json::object(), {});
}

}  // namespace vpfsim
