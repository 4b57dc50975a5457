// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A fixed-capacity range scan: the input of every controller.

#include <array>
#include <cstdint>

#include <vpf/config.hpp>

namespace vpf {

/// What a ray hit.
enum class HitClass : std::uint8_t {
  kNone = 0,    ///< no return within range (range is +inf)
  kStatic = 1,  ///< static geometry: walls, stations, obstacles
  kRobot = 2,   ///< another robot (robot_id says which)
};

/// A range scan with at most MaxRays rays, stored inline (no heap).
///
/// Ray k has angle[k] [rad] in the robot frame (sorted increasing, in (-pi, pi]), range[k] [m]
/// from the robot centre and a hit class. REP-117 semantics: +inf = no return within range_max,
/// -inf = too close to measure, NaN = invalid reading. Controllers treat -inf as range 0 and
/// ignore NaN rays. full_circle says the rays cover 360 degrees (clusters wrap across the seam).
/// @tparam MaxRays compile-time capacity; push_back beyond it fails and sets `overflow`.
template <class T, int MaxRays>
struct RayScan {
  static_assert(MaxRays > 0, "MaxRays must be positive");
  static constexpr int kCapacity = MaxRays;

  int count = 0;                                 ///< rays in use, 0..MaxRays
  bool overflow = false;                         ///< a push_back was refused
  bool full_circle = true;                       ///< rays cover 360 degrees
  T range_max = T(5);                            ///< sensor range [m], > 0
  std::array<T, MaxRays> angle{};                ///< ray angle in the robot frame [rad]
  std::array<T, MaxRays> range{};                ///< measured range [m] (REP-117)
  std::array<HitClass, MaxRays> hit{};           ///< class of the return
  std::array<std::int32_t, MaxRays> robot_id{};  ///< id of the robot hit (kRobot), else -1

  /// Removes every ray (keeps range_max and full_circle).
  void clear() noexcept {
    count = 0;
    overflow = false;
  }

  /// Appends a ray; returns false (and sets overflow) when the scan is full.
  [[nodiscard]] bool push_back(T angle_R, T range_m, HitClass c, std::int32_t id = -1) noexcept {
    if (count >= MaxRays) {
      overflow = true;
      return false;
    }
    const auto k = static_cast<std::size_t>(count);
    angle[k] = angle_R;
    range[k] = range_m;
    hit[k] = c;
    robot_id[k] = id;
    ++count;
    return true;
  }
};

}  // namespace vpf
