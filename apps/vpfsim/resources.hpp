// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Memory planning before a run (issue #16): a run whose seed cannot fit the address-space
/// limit (RLIMIT_AS, `ulimit -v`) or the machine is refused with the estimate in the message,
/// rather than ending in bad_alloc or the OOM killer in every worker; too many parallel
/// workers for the machine's memory are reduced (outputs do not depend on --jobs).

#include <cstdint>
#include <optional>
#include <string>

#include "seeds.hpp"

#include <sys/resource.h>
#include <unistd.h>

namespace vpfsim {

/// "1.2 GB" (decimal units, one decimal).
inline std::string format_bytes(std::uint64_t bytes) {
  const double gb = static_cast<double>(bytes) / 1e9;
  if (gb >= 1) {
    return std::to_string(static_cast<long long>(gb)) + "." +
           std::to_string(static_cast<long long>(gb * 10) % 10) + " GB";
  }
  return std::to_string(static_cast<long long>(static_cast<double>(bytes) / 1e6)) + " MB";
}

/// What the machine allows: the soft address-space limit (nullopt = unlimited) and the
/// physical memory (nullopt = unknown).
struct MemoryLimits {
  std::optional<std::uint64_t> address_space;
  std::optional<std::uint64_t> physical;

  static MemoryLimits of_this_process() {
    MemoryLimits m;

    struct rlimit rl {};

    if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
      m.address_space = static_cast<std::uint64_t>(rl.rlim_cur);
    }
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) {
      m.physical = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
    }
    return m;
  }
};

/// The number of workers that fit: `jobs`, or fewer when `jobs` seeds at once would not fit in
/// the physical memory. Throws UsageError (exit 2, before anything is written) when one seed
/// alone does not fit the address-space limit or the machine. `note` says why jobs were cut.
inline int plan_workers(std::uint64_t seed_bytes, int jobs, const MemoryLimits& limits,
                        std::string& note) {
  const std::string need = "one seed of this scenario needs about " + format_bytes(seed_bytes);
  if (limits.address_space && seed_bytes > *limits.address_space) {
    throw UsageError(need + " of memory, more than the address-space limit of " +
                     format_bytes(*limits.address_space) +
                     " (ulimit -v); raise the limit or run fewer robots");
  }
  if (limits.physical && seed_bytes > *limits.physical) {
    throw UsageError(need + " of memory, more than this machine's " +
                     format_bytes(*limits.physical) + "; run fewer robots");
  }
  if (limits.physical && jobs > 1 &&
      seed_bytes * static_cast<std::uint64_t>(jobs) > *limits.physical) {
    const int fit = static_cast<int>(*limits.physical / seed_bytes);
    note = need + ", so " + std::to_string(fit) + " of the " + std::to_string(jobs) +
           " jobs fit in this machine's " + format_bytes(*limits.physical) + "; running " +
           std::to_string(fit) + " at a time";
    return fit;
  }
  return jobs;
}

}  // namespace vpfsim
