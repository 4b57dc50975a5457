// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a controller did in its last step: the Mode it was in and the StepInfo diagnostics that
/// GoalController, FollowerController and AgvController report (the states of method.md §2.8
/// and §4.6: free, avoiding, circulating (§2.7), delivered, following).

#include <cstdint>
#include <limits>

#include <vpf/status.hpp>

namespace vpf {

/// What a controller is doing this tick.
enum class Mode : std::uint8_t {
  kStopped = 0,  ///< unusable input: stop
  kFree,         ///< nothing inside a safety window
  kAvoid,        ///< obstacle or robot terms active
  kCirculate,    ///< trap escape: boundary following (§2.7)
  kDelivered,    ///< at the goal, latched stop
  kFollow,       ///< follower tracking its slot
  kWaiting,      ///< AGV: stopped because something is within its safety distance ahead
};

/// Lower-case name of a mode for CSV.
constexpr const char* to_string(Mode m) noexcept {
  switch (m) {
    case Mode::kStopped:
      return "stopped";
    case Mode::kFree:
      return "free";
    case Mode::kAvoid:
      return "avoid";
    case Mode::kCirculate:
      return "circulate";
    case Mode::kDelivered:
      return "delivered";
    case Mode::kFollow:
      return "follow";
    case Mode::kWaiting:
      return "waiting";
  }
  return "unknown";
}

/// Diagnostics of the last step.
template <class T>
struct StepInfo {
  Status status = Status::kOk;
  Mode mode = Mode::kStopped;
  T clearance_static = std::numeric_limits<T>::infinity();  ///< min clearance to static returns [m]
  T clearance_robot = std::numeric_limits<T>::infinity();   ///< min clearance to robot returns [m]
  int clusters = 0;                                         ///< obstacle clusters in the window
  int circulation_episodes = 0;                             ///< trap-escape episodes since reset()
  bool circulation_failed = false;  ///< an episode ended by T_circ timeout (a failure, §2.7)
  bool engaged = false;             ///< an obstacle has been inside the window recently
  T formation_error_l = T(0);       ///< follower: l - l_d [m]
  T formation_error_psi = T(0);     ///< follower: wrap(psi_d - psi) [rad]
  bool leader_visible = false;      ///< follower: the leader was observed this tick
};

}  // namespace vpf
