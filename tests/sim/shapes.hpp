// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shape builders shared by the simulator tests.
#include <vpf/sim/scenario.hpp>

namespace vpf::sim::test {

/// A box centred at (cx, cy) with half sizes (hx, hy), rotated by angle [rad].
inline Shape box(double cx, double cy, double hx, double hy, double angle = 0) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.center = Vec2d(cx, cy);
  s.half_extents = Vec2d(hx, hy);
  s.angle = angle;
  return s;
}

inline Shape circle(double cx, double cy, double r) {
  Shape s;
  s.kind = Shape::Kind::kCircle;
  s.center = Vec2d(cx, cy);
  s.radius = r;
  return s;
}

inline Shape segment(Vec2d a, Vec2d b) {
  Shape s;
  s.kind = Shape::Kind::kSegment;
  s.points = {a, b};
  return s;
}

}  // namespace vpf::sim::test
