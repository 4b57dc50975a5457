// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/shape_rules.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <box2d/box2d.h>

#include "scenario/geometry.hpp"

namespace vpf::sim {

namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

bool finite2(const Vec2d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

/// b2PolygonShape::Set of Box2D 2.4.1 (src/collision/b2_polygon_shape.cpp) replayed step by
/// step in the same single-precision arithmetic (the inline b2Vec2 operators of its headers),
/// returning why it would weld, drop a vertex or assert instead of doing so. Welding or
/// dropping is refused too: Box2D would then ray-cast a different polygon than the one the
/// clearance check and the fast scanner use.
std::string box2d_polygon_problem(const b2Vec2* vs, int count) {
  // welding: Box2D merges vertices closer than 0.5 * linearSlop
  const float weld = 0.5f * b2_linearSlop;
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < i; ++j) {
      if (b2DistanceSquared(vs[i], vs[j]) < weld * weld) {
        return "vertices " + std::to_string(j) + " and " + std::to_string(i) + " are " +
               num(static_cast<double>(b2Distance(vs[i], vs[j]))) +
               " m apart in single precision, closer than Box2D's weld distance " +
               num(static_cast<double>(weld)) + " m (it would merge them)";
      }
    }
  }
  // gift wrapping from the right-most (then lowest) point, as b2PolygonShape::Set does
  int i0 = 0;
  float x0 = vs[0].x;
  for (int i = 1; i < count; ++i) {
    const float x = vs[i].x;
    if (x > x0 || (x == x0 && vs[i].y < vs[i0].y)) {
      i0 = i;
      x0 = x;
    }
  }
  int hull[b2_maxPolygonVertices];
  int m = 0;
  int ih = i0;
  for (;;) {
    if (m >= b2_maxPolygonVertices) {
      return "Box2D's convex hull of the vertices does not close in single precision";
    }
    hull[m] = ih;
    int ie = 0;
    for (int j = 1; j < count; ++j) {
      if (ie == ih) {
        ie = j;
        continue;
      }
      const b2Vec2 r = vs[ie] - vs[hull[m]];
      const b2Vec2 v = vs[j] - vs[hull[m]];
      const float c = b2Cross(r, v);
      if (c < 0.0f) {
        ie = j;
      }
      // collinear: Box2D keeps the farther point and drops the nearer one
      if (c == 0.0f && v.LengthSquared() > r.LengthSquared()) {
        ie = j;
      }
    }
    ++m;
    ih = ie;
    if (ie == i0) {
      break;
    }
  }
  if (m != count) {
    return "Box2D's convex hull keeps only " + std::to_string(m) + " of the " +
           std::to_string(count) +
           " vertices (a vertex is collinear with its neighbours, or on the wrong side, in "
           "single precision)";
  }
  b2Vec2 hv[b2_maxPolygonVertices];
  for (int i = 0; i < m; ++i) {
    hv[i] = vs[hull[i]];
  }
  for (int i = 0; i < m; ++i) {
    const b2Vec2 edge = hv[i + 1 < m ? i + 1 : 0] - hv[i];
    if (!(edge.LengthSquared() > b2_epsilon * b2_epsilon)) {
      return "an edge is shorter than Box2D's b2_epsilon";
    }
  }
  // ComputeCentroid: the area of the triangle fan from the first hull vertex
  const b2Vec2 s = hv[0];
  float area = 0.0f;
  for (int i = 0; i < m; ++i) {
    const b2Vec2 p1 = hv[0] - s;
    const b2Vec2 p2 = hv[i] - s;
    const b2Vec2 p3 = i + 1 < m ? hv[i + 1] - s : hv[0] - s;
    const float d = b2Cross(p2 - p1, p3 - p1);
    area += 0.5f * d;
  }
  if (!(area > b2_epsilon)) {
    return "area " + num(static_cast<double>(area)) +
           " m^2 in single precision is not above Box2D's b2_epsilon " +
           num(static_cast<double>(b2_epsilon)) + " m^2 (a sliver)";
  }
  return "";
}

}  // namespace

Vec2d body_origin(const Shape& s) {
  if (s.kind == Shape::Kind::kBox || s.kind == Shape::Kind::kCircle) {
    return s.center;
  }
  Vec2d sum(0, 0);
  for (const auto& p : s.points) {
    sum += p;
  }
  return s.points.empty() ? sum : Vec2d(sum / static_cast<double>(s.points.size()));
}

std::string shape_problem(const Shape& s) {
  const std::string min_size = num(kMinShapeSize) + " m";
  switch (s.kind) {
    case Shape::Kind::kBox:
      if (!finite2(s.center) || !finite2(s.half_extents) || !std::isfinite(s.angle)) {
        return "non-finite box";
      }
      if (!(s.half_extents.x() > kMinShapeSize && s.half_extents.y() > kMinShapeSize)) {
        return "box half sizes [" + num(s.half_extents.x()) + ", " + num(s.half_extents.y()) +
               "] m: the world builds boxes with half sizes > " + min_size;
      }
      return "";
    case Shape::Kind::kCircle:
      if (!finite2(s.center) || !std::isfinite(s.radius)) {
        return "non-finite circle";
      }
      if (!(s.radius > kMinShapeSize)) {
        return "circle radius " + num(s.radius) + " m: the world builds circles of radius > " +
               min_size;
      }
      return "";
    case Shape::Kind::kSegment: {
      if (s.points.size() != 2) {
        return "a segment needs exactly 2 points, got " + std::to_string(s.points.size());
      }
      if (!finite2(s.points[0]) || !finite2(s.points[1])) {
        return "non-finite segment end point";
      }
      const double len = (s.points[1] - s.points[0]).norm();
      if (!(len > kMinShapeSize)) {
        return "segment length " + num(len) + " m: the world builds segments longer than " +
               min_size;
      }
      return "";
    }
    case Shape::Kind::kPolygon: {
      const std::size_t n = s.points.size();
      if (n < 3 || n > static_cast<std::size_t>(b2_maxPolygonVertices)) {
        return "a polygon needs 3 to 8 vertices, got " + std::to_string(n) +
               " (split larger shapes into several convex polygons)";
      }
      for (const Vec2d& p : s.points) {
        if (!finite2(p)) {
          return "non-finite polygon vertex";
        }
      }
      std::string problem = scenario_geom::polygon_problem(s.points);
      if (!problem.empty()) {
        return problem;
      }
      // the vertices exactly as World hands them to Box2D: relative to the body, in float
      const Vec2d c = body_origin(s);
      b2Vec2 v[b2_maxPolygonVertices];
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2d local = s.points[k] - c;
        v[k] = b2Vec2(static_cast<float>(local.x()), static_cast<float>(local.y()));
      }
      problem = box2d_polygon_problem(v, static_cast<int>(n));
      return problem.empty() ? "" : "polygon Box2D cannot build: " + problem;
    }
  }
  return "unknown shape kind";
}

std::string world_bounds_problem(const Vec2d& lo, const Vec2d& hi) {
  if (!finite2(lo) || !finite2(hi)) {
    return "non-finite world bounds";
  }
  if (!(hi.x() - lo.x() > 0.01 && hi.y() - lo.y() > 0.01)) {
    return "the world with boundary walls must be more than 1 cm wide and high, got " +
           num(hi.x() - lo.x()) + " x " + num(hi.y() - lo.y()) + " m";
  }
  // b2ChainShape::CreateLoop asserts that consecutive corners are more than linearSlop apart
  const b2Vec2 c[4] = {b2Vec2(static_cast<float>(lo.x()), static_cast<float>(lo.y())),
                       b2Vec2(static_cast<float>(hi.x()), static_cast<float>(lo.y())),
                       b2Vec2(static_cast<float>(hi.x()), static_cast<float>(hi.y())),
                       b2Vec2(static_cast<float>(lo.x()), static_cast<float>(hi.y()))};
  for (int k = 1; k < 4; ++k) {
    if (!(b2DistanceSquared(c[k - 1], c[k]) > b2_linearSlop * b2_linearSlop)) {
      return "the world's corners are closer than Box2D's b2_linearSlop (" +
             num(static_cast<double>(b2_linearSlop)) +
             " m) in single precision: make the world larger or move it nearer the origin";
    }
  }
  return "";
}

}  // namespace vpf::sim
