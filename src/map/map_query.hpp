// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Free-space queries on a traced map (issue #22; private to src/): the distance from a point
/// to the traced geometry (a grid index over its segments) and whether the point lies in an
/// occupied cell (grid maps) or inside a closed shape (SVG plans).

#include <cstdint>
#include <vector>

#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"

namespace vpf::sim::map {

/// The segments of a map as static shapes (loops closed, polylines open), world frame.
std::vector<StaticGeom> map_segments(const MapData& m);

/// Distance and inside queries on one map; built once, then read-only.
class MapQuery {
 public:
  explicit MapQuery(const MapData& m);

  /// Distance from p to the nearest traced segment [m] (+inf without any).
  [[nodiscard]] double distance(const Vec2d& p) const;

  /// True when p is inside the map's obstacles: an occupied cell of a grid map, or inside an
  /// odd number of the closed shapes of an SVG plan.
  [[nodiscard]] bool inside(const Vec2d& p) const;

  /// Clearance of the disc (p, r): distance - r, negative when it touches or lies inside.
  [[nodiscard]] double clearance(const Vec2d& p, double r) const {
    return inside(p) ? -r : distance(p) - r;
  }

 private:
  const MapData* m_;
  std::vector<StaticGeom> geoms_;
  StaticIndex index_;
};

}  // namespace vpf::sim::map
