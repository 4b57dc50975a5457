// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: following a polyline route by its look-ahead point, for the AGV's floor trace
/// (vpf/agv.hpp) and the simulator's AMR path (issue #23). Not API: may change without notice.

#include <cstddef>

#include <vpf/config.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// The segment of route[0..count) the robot at `pos` is on: from `segment`, the next one
/// once its projection has passed the end of the current one (never back, never the last
/// point). count >= 2.
template <class T>
int advance_segment(const Vec2<T>* route, int count, int segment, const Vec2<T>& pos) noexcept {
  while (segment < count - 2) {
    const Vec2<T>& a = route[static_cast<std::size_t>(segment)];
    const Vec2<T>& b = route[static_cast<std::size_t>(segment + 1)];
    const Vec2<T> ab = b - a;
    const T l2 = ab.squaredNorm();
    if (l2 > T(0) && (pos - a).dot(ab) / l2 < T(1)) {
      break;
    }
    ++segment;
  }
  return segment;
}

/// The point `distance` further along the route from the projection of `pos` on `segment`
/// (the route's end when less is left).
template <class T>
Vec2<T> route_lookahead(const Vec2<T>* route, int count, int segment, const Vec2<T>& pos,
                        T distance) noexcept {
  const Vec2<T>& a0 = route[static_cast<std::size_t>(segment)];
  const Vec2<T>& b0 = route[static_cast<std::size_t>(segment + 1)];
  const Vec2<T> ab = b0 - a0;
  const T l2 = ab.squaredNorm();
  const T u = l2 > T(0) ? clamp((pos - a0).dot(ab) / l2, T(0), T(1)) : T(1);
  Vec2<T> at = a0 + u * ab;
  T left = distance;
  for (int s = segment; s < count - 1; ++s) {
    const Vec2<T>& b = route[static_cast<std::size_t>(s + 1)];
    const T len = (b - at).norm();
    if (len >= left) {
      return at + (b - at) * (left / len);
    }
    left -= len;
    at = b;
  }
  return route[static_cast<std::size_t>(count - 1)];
}

}  // namespace vpf::detail
