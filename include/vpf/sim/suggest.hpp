// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// "Did you mean ...?" for a mistyped name: the one edit-distance helper behind the suggestions
/// of vpfsim (options, subcommands, scenario names) and of the scenario loader (keys in a file
/// and in `--set`). Header-only; host code (not the firmware core).

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vpf::sim {

/// Optimal-string-alignment distance between `a` and `b`: the fewest insertions, deletions,
/// substitutions and swaps of two neighbouring characters that turn one into the other
/// (`kt` -> `k_t` is 1, `scenaro` -> `scenario` is 1, `contorller` -> `controller` is 1).
/// ASCII letters compare case-insensitively.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) {
    return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
  };
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  // three rows of the dynamic-programming table: i-2, i-1, i
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) {
    prev[j] = j;
  }
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      }
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

/// The candidate nearest to `word`, if one is near enough to be what was meant: at most
/// max(1, |word| / 3) edits away (3 at most), or one that starts with `word` (3 characters or
/// more). Ties go to the first candidate in the given order; `word` itself is never suggested.
inline std::optional<std::string> closest_match(std::string_view word,
                                                const std::vector<std::string>& candidates) {
  const std::size_t limit = std::min<std::size_t>(3, std::max<std::size_t>(1, word.size() / 3));
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    if (c == word) {
      continue;
    }
    std::size_t d = edit_distance(word, c);
    if (word.size() >= 3 && c.size() > word.size() && c.compare(0, word.size(), word) == 0) {
      d = std::min(d, limit);  // a prefix: `--scen` for `--scenario`
    }
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// "; did you mean 'x'?" when closest_match() finds one, else "". `quote` goes around the
/// suggestion (e.g. "'" or "`").
inline std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates,
                                std::string_view quote = "'") {
  const auto m = closest_match(word, candidates);
  if (!m) {
    return "";
  }
  return "; did you mean " + std::string(quote) + *m + std::string(quote) + "?";
}

}  // namespace vpf::sim
