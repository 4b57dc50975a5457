// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Seed specifications (`A:B`, `7`, `1,5,9`, and mixtures such as `0:10,20,30:40`), shards
/// (`K/N`, strided over the sorted seed list) and the Slurm job-array defaults of --shard.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "csv.hpp"

namespace vpfsim {

/// A bad command-line value (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Refuse seed lists that would not fit in memory comfortably (10 million seeds).
inline constexpr std::uint64_t kMaxSeeds = 10'000'000;

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
    s.remove_suffix(1);
  }
  return s;
}

/// Parses a seed specification into a sorted list without duplicates. Items are separated by
/// commas; each is a seed `N` or a half-open range `A:B` (A..B-1, B > A). Throws UsageError.
inline std::vector<std::uint64_t> parse_seed_spec(std::string_view spec) {
  const std::string_view whole = trim(spec);
  if (whole.empty()) {
    throw UsageError("--seeds: empty seed specification (expected e.g. 0:100, 7 or 1,5,9)");
  }
  std::vector<std::uint64_t> seeds;
  std::size_t start = 0;
  while (start <= whole.size()) {
    const std::size_t comma = std::min(whole.find(',', start), whole.size());
    const std::string_view item = trim(whole.substr(start, comma - start));
    const auto bad = [&](const std::string& why) {
      return UsageError("--seeds '" + std::string(whole) + "': " + why);
    };
    if (item.empty()) {
      throw bad("empty item (stray comma?)");
    }
    const std::size_t colon = item.find(':');
    if (colon == std::string_view::npos) {
      const auto s = parse_u64(item);
      if (!s) {
        throw bad("'" + std::string(item) + "' is not a non-negative integer");
      }
      seeds.push_back(*s);
    } else {
      const auto a = parse_u64(trim(item.substr(0, colon)));
      const auto b = parse_u64(trim(item.substr(colon + 1)));
      if (!a || !b) {
        throw bad("'" + std::string(item) + "' is not a range A:B of non-negative integers");
      }
      if (*b <= *a) {
        throw bad("range '" + std::string(item) + "' is empty (A:B means A..B-1, needs B > A)");
      }
      if (*b - *a > kMaxSeeds || seeds.size() + (*b - *a) > kMaxSeeds) {
        throw bad("more than " + std::to_string(kMaxSeeds) + " seeds");
      }
      for (std::uint64_t s = *a; s < *b; ++s) {
        seeds.push_back(s);
      }
    }
    if (seeds.size() > kMaxSeeds) {
      throw bad("more than " + std::to_string(kMaxSeeds) + " seeds");
    }
    start = comma + 1;
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return seeds;
}

/// Compact text of a sorted seed list: runs of consecutive seeds as `A:B`, joined by commas.
/// parse_seed_spec(format_seed_list(s)) == s.
inline std::string format_seed_list(const std::vector<std::uint64_t>& seeds) {
  std::string out;
  std::size_t i = 0;
  while (i < seeds.size()) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) {
      ++j;
    }
    if (!out.empty()) {
      out += ',';
    }
    if (j == i) {
      out += format_int(seeds[i]);
    } else {
      out += format_int(seeds[i]) + ":" + format_int(seeds[j] + 1);
    }
    i = j + 1;
  }
  return out;
}

/// Shard K of N (0 <= K < N).
struct Shard {
  std::uint64_t index = 0;
  std::uint64_t count = 1;
};

/// Parses `K/N`. Throws UsageError.
inline Shard parse_shard(std::string_view text) {
  const std::string_view t = trim(text);
  const std::size_t slash = t.find('/');
  const auto bad = [&](const std::string& why) {
    return UsageError("--shard '" + std::string(t) + "': " + why);
  };
  if (slash == std::string_view::npos) {
    throw bad("expected K/N, e.g. 0/4 (K = 0..N-1)");
  }
  const auto k = parse_u64(trim(t.substr(0, slash)));
  const auto n = parse_u64(trim(t.substr(slash + 1)));
  if (!k || !n) {
    throw bad("K and N must be non-negative integers");
  }
  if (*n == 0) {
    throw bad("N must be at least 1");
  }
  if (*k >= *n) {
    throw bad("K must be in 0.." + std::to_string(*n - 1));
  }
  return Shard{*k, *n};
}

/// The seeds of shard `shard`: the seed at position i of the sorted list belongs to shard
/// i mod N (strided, so every shard gets an even mix of the list). The union over K = 0..N-1
/// is the list, the shards are disjoint, and the result depends only on (seeds, K, N).
inline std::vector<std::uint64_t> shard_seeds(const std::vector<std::uint64_t>& seeds,
                                              const Shard& shard) {
  std::vector<std::uint64_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index); i < seeds.size();
       i += static_cast<std::size_t>(shard.count)) {
    out.push_back(seeds[i]);
  }
  return out;
}

/// Environment lookup (injectable for tests).
using EnvFn = std::function<const char*(const char*)>;

inline const char* real_getenv(const char* name) {
  return std::getenv(name);
}

/// The shard implied by a Slurm job array: index SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN,
/// count SLURM_ARRAY_TASK_COUNT. nullopt outside an array task. Throws UsageError for stepped or
/// sparse arrays (MAX - MIN + 1 != COUNT, or STEP != 1), which would otherwise mis-shard.
inline std::optional<Shard> shard_from_slurm(const EnvFn& env = real_getenv) {
  const char* id = env("SLURM_ARRAY_TASK_ID");
  if (id == nullptr || *id == '\0') {
    return std::nullopt;
  }
  const auto get = [&](const char* name) -> std::uint64_t {
    const char* v = env(name);
    const auto x = v != nullptr ? parse_u64(trim(v)) : std::nullopt;
    if (!x) {
      throw UsageError(
          std::string("inside a Slurm job array but ") + name +
          (v == nullptr ? " is not set" : " is not an integer: '" + std::string(v) + "'") +
          "; pass --shard K/N explicitly");
    }
    return *x;
  };
  const std::uint64_t task = get("SLURM_ARRAY_TASK_ID");
  const std::uint64_t lo = get("SLURM_ARRAY_TASK_MIN");
  const std::uint64_t hi = get("SLURM_ARRAY_TASK_MAX");
  const std::uint64_t count = get("SLURM_ARRAY_TASK_COUNT");
  const char* step = env("SLURM_ARRAY_TASK_STEP");
  if (hi < lo || hi - lo + 1 != count ||
      (step != nullptr && *step != '\0' && std::string_view(trim(step)) != "1")) {
    throw UsageError("the Slurm job array is stepped or sparse (MIN=" + std::to_string(lo) +
                     " MAX=" + std::to_string(hi) + " COUNT=" + std::to_string(count) +
                     (step != nullptr ? " STEP=" + std::string(step) : std::string()) +
                     "); use a contiguous --array=0-(N-1) or pass --shard K/N explicitly");
  }
  if (task < lo || task > hi) {
    throw UsageError("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " is outside MIN..MAX");
  }
  return Shard{task - lo, count};
}

/// File stem of a seed: `seed_` and at least six digits.
inline std::string seed_stem(std::uint64_t seed) {
  std::string digits = format_int(seed);
  if (digits.size() < 6) {
    digits.insert(0, 6 - digits.size(), '0');
  }
  return "seed_" + digits;
}

/// Inverse of seed_stem on a file name `seed_NNNNNN<suffix>`; nullopt if it does not match
/// exactly (so seed_stem(*parse) == the stem).
inline std::optional<std::uint64_t> parse_seed_file_name(std::string_view name,
                                                         std::string_view suffix) {
  if (name.size() <= 5 + suffix.size() || name.substr(0, 5) != "seed_" ||
      name.substr(name.size() - suffix.size()) != suffix) {
    return std::nullopt;
  }
  const auto s = parse_u64(name.substr(5, name.size() - 5 - suffix.size()));
  if (!s || seed_stem(*s) + std::string(suffix) != name) {
    return std::nullopt;
  }
  return s;
}

}  // namespace vpfsim
