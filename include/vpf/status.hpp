// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Status codes of every fallible core function. On any status that is not kOk or kDelivered,
/// the command produced alongside is a stop (v = omega = 0).

#include <cstdint>

namespace vpf {

/// Result of a core step.
enum class Status : std::uint8_t {
  kOk = 0,             ///< command computed
  kDelivered,          ///< goal reached (rho_G < eps_G): stopped on purpose
  kInvalidParams,      ///< validate(params) failed: stop
  kNonFiniteInput,     ///< NaN/inf pose, goal or leader data: stop
  kInvalidDt,          ///< dt <= 0 or not finite: stop
  kScanOverflow,       ///< the scan claims more rays than the compile-time capacity: stop
  kClusterOverflow,    ///< more obstacle clusters than capacity: the closest ones are used
  kInvalidScan,        ///< scan angles not finite or not sorted: stop
  kLeaderUnknown,      ///< follower has never observed its leader: stop
  kInvalidMessage,     ///< a neighbour message with a non-finite field, id < 0 or radius < 0
  kNeighbourOverflow,  ///< neighbour table full: the farthest entry gave way or the message did
};

/// Short lower-case name of a status, for logs and CSV (no allocation).
constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kDelivered:
      return "delivered";
    case Status::kInvalidParams:
      return "invalid_params";
    case Status::kNonFiniteInput:
      return "non_finite_input";
    case Status::kInvalidDt:
      return "invalid_dt";
    case Status::kScanOverflow:
      return "scan_overflow";
    case Status::kClusterOverflow:
      return "cluster_overflow";
    case Status::kInvalidScan:
      return "invalid_scan";
    case Status::kLeaderUnknown:
      return "leader_unknown";
    case Status::kInvalidMessage:
      return "invalid_message";
    case Status::kNeighbourOverflow:
      return "neighbour_overflow";
  }
  return "unknown";
}

/// True when the command that came with `s` is a real command rather than a forced stop.
constexpr bool is_usable(Status s) noexcept {
  return s == Status::kOk || s == Status::kDelivered || s == Status::kClusterOverflow;
}

}  // namespace vpf
