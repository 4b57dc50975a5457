// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Small exact 2-D geometry used by the scenario loader's checks (private to src/scenario/):
/// point-to-shape distance, bounding boxes, and the polygon validity rules of Shape.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/scenario.hpp>

namespace vpf::sim::scenario_geom {

inline double cross(const Vec2d& a, const Vec2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Distance from p to the segment [a, b] [m].
inline double segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Distance from p to the shape, 0 inside it [m].
inline double shape_distance(const Shape& s, const Vec2d& p) {
  switch (s.kind) {
    case Shape::Kind::kBox: {
      const Vec2d q = vpf::rotate<double>(p - s.center, -s.angle);
      const double dx = std::max(std::fabs(q.x()) - s.half_extents.x(), 0.0);
      const double dy = std::max(std::fabs(q.y()) - s.half_extents.y(), 0.0);
      return std::hypot(dx, dy);
    }
    case Shape::Kind::kCircle:
      return std::max((p - s.center).norm() - s.radius, 0.0);
    case Shape::Kind::kSegment:
      return segment_distance(p, s.points[0], s.points[1]);
    case Shape::Kind::kPolygon: {
      bool inside = true;
      double d = 1e300;
      const std::size_t n = s.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Vec2d& a = s.points[i];
        const Vec2d& b = s.points[(i + 1) % n];
        if (cross(b - a, p - a) < 0) {
          inside = false;  // CCW convex: outside of one edge's half-plane
        }
        d = std::min(d, segment_distance(p, a, b));
      }
      return inside ? 0.0 : d;
    }
  }
  return 0.0;
}

/// Axis-aligned bounds of a shape [m].
inline std::pair<Vec2d, Vec2d> shape_bounds(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: {
      const double c = std::fabs(std::cos(s.angle));
      const double sn = std::fabs(std::sin(s.angle));
      const Vec2d h(c * s.half_extents.x() + sn * s.half_extents.y(),
                    sn * s.half_extents.x() + c * s.half_extents.y());
      return {s.center - h, s.center + h};
    }
    case Shape::Kind::kCircle:
      return {s.center - Vec2d(s.radius, s.radius), s.center + Vec2d(s.radius, s.radius)};
    default: {
      Vec2d lo = s.points.front();
      Vec2d hi = s.points.front();
      for (const Vec2d& q : s.points) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      return {lo, hi};
    }
  }
}

/// The shape translated so that its centre (box, circle: `center`; polygon, segment: the mean of
/// the points) is at `to` (a move event).
inline Shape moved(const Shape& s, const Vec2d& to) {
  Shape out = s;
  Vec2d c = s.center;
  if (s.kind == Shape::Kind::kPolygon || s.kind == Shape::Kind::kSegment) {
    c = Vec2d(0, 0);
    for (const Vec2d& p : s.points) {
      c += p;
    }
    c /= static_cast<double>(s.points.size());
  }
  const Vec2d d = to - c;
  out.center += d;
  for (Vec2d& p : out.points) {
    p += d;
  }
  return out;
}

inline bool segments_cross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

/// Why `pts` is not a valid polygon (convex, CCW, no repeated or collinear vertex, simple), or
/// "" when it is. Expects 3..8 finite points.
inline std::string polygon_problem(const std::vector<Vec2d>& pts) {
  const std::size_t n = pts.size();
  double scale = 0;
  for (const Vec2d& p : pts) {
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const double eps = 1e-12 * std::max(1.0, scale * scale);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((pts[i] - pts[j]).norm() <= 1e-9 * std::max(1.0, scale)) {
        return "degenerate polygon: vertices " + std::to_string(i) + " and " + std::to_string(j) +
               " coincide";
      }
    }
  }
  // self-intersection: any two non-adjacent edges cross
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) {
        continue;
      }
      if (segments_cross(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])) {
        return "self-intersecting polygon: edge " + std::to_string(i) + " crosses edge " +
               std::to_string(j);
      }
    }
  }
  double area2 = 0;
  int left = 0;
  int right = 0;
  double turning = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d& a = pts[i];
    const Vec2d& b = pts[(i + 1) % n];
    const Vec2d& c = pts[(i + 2) % n];
    area2 += cross(a, b);
    const double k = cross(b - a, c - b);
    if (std::fabs(k) <= eps) {
      return "degenerate polygon: vertex " + std::to_string((i + 1) % n) +
             " is collinear with its neighbours";
    }
    (k > 0 ? left : right) += 1;
    turning += std::atan2(k, (b - a).dot(c - b));
  }
  if (std::fabs(area2) <= eps) {
    return "degenerate polygon: zero area";
  }
  if (right == static_cast<int>(n)) {
    return "clockwise polygon: list the vertices counter-clockwise";
  }
  if (left != static_cast<int>(n)) {
    return "polygon is not convex (split it into convex pieces)";
  }
  if (std::fabs(turning - 2 * 3.141592653589793) > 1e-6) {
    return "self-intersecting polygon: its boundary winds more than once";
  }
  return "";
}

}  // namespace vpf::sim::scenario_geom
