// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Exact 2-D clearance between disc robots and the static geometry or each other, with a
/// uniform-grid broad phase. Clearance = distance between the bodies [m]; negative when they
/// overlap (then its magnitude is the penetration depth: the distance the disc has to move
/// along the separating direction to touch without overlap).

#include <cstdint>
#include <limits>
#include <vector>

#include <vpf/sim/scenario.hpp>

namespace vpf::sim {

/// Signed distance from point p to a segment [a, b] (never negative: a segment has no inside).
double point_segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) noexcept;

/// Clearance of the disc (c, r) to the segment [a, b] [m]; negative: penetration depth.
double disc_segment(const Vec2d& c, double r, const Vec2d& a, const Vec2d& b) noexcept;

/// Clearance of the disc (c, r) to a box (centre, half sizes, rotation angle) [m].
double disc_box(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half,
                double angle) noexcept;

/// The same, for a box rotated by the angle whose cosine and sine are cs and sn (a shape's
/// are kept: a clearance query per robot and sub-step paid a sine and a cosine per box).
double disc_box(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half, double cs,
                double sn) noexcept;

/// Clearance of the disc (c, r) to a convex CCW polygon [m].
double disc_polygon(const Vec2d& c, double r, const std::vector<Vec2d>& pts) noexcept;

/// Clearance of the disc (c, r) to a circle (center, radius) [m] (also disc-disc).
double disc_circle(const Vec2d& c, double r, const Vec2d& center, double radius) noexcept;

/// Clearance between two discs [m].
inline double disc_disc(const Vec2d& c1, double r1, const Vec2d& c2, double r2) noexcept {
  return disc_circle(c1, r1, c2, r2);
}

/// A static shape prepared for distance queries (world frame).
struct StaticGeom {
  Shape::Kind kind = Shape::Kind::kBox;
  Vec2d center{0, 0};
  Vec2d half{0, 0};
  double angle = 0;
  double cos_angle = 1;  ///< cos(angle), sin(angle): set with it (make_geom)
  double sin_angle = 0;
  double radius = 0;
  std::vector<Vec2d> points;  ///< polygon vertices or segment ends
  Vec2d aabb_min{0, 0}, aabb_max{0, 0};
  bool active = true;  ///< false: removed by an event (kept for stable indices)
  /// A segment of a traced map contour (points[0] -> points[1], the occupied side on its
  /// left): the fast scanner tests it only for rays from its right (free) side, as a polygon
  /// edge. Distances are unaffected.
  bool one_sided = false;
};

/// Prepares a validated shape.
StaticGeom make_geom(const Shape& shape);

/// Signed distance from p to the shape (negative inside; segments are never negative) [m].
double signed_distance(const StaticGeom& g, const Vec2d& p) noexcept;

/// Clearance of the disc (c, r) to the shape [m].
inline double disc_clearance(const StaticGeom& g, const Vec2d& c, double r) noexcept {
  return signed_distance(g, c) - r;
}

/// Result of a nearest query.
struct Nearest {
  double clearance = std::numeric_limits<double>::infinity();  ///< [m]
  int index = -1;  ///< shape or robot index, -1 when there is none
};

/// Uniform-grid broad phase over static shapes with an exact nearest-shape query.
class StaticIndex {
 public:
  /// Indexes `geoms` (inactive ones are skipped). cell [m] > 0.
  void build(const std::vector<StaticGeom>& geoms, double cell = 1.0);

  /// The nearest active shape to the disc (c, r); exact (ring search with a distance bound).
  /// Writes nothing: safe from several threads at once.
  Nearest nearest(const std::vector<StaticGeom>& geoms, const Vec2d& c, double r) const;

 private:
  double cell_ = 1.0;
  Vec2d origin_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<int> all_;        ///< every active shape (fallback for queries outside the grid)
  std::size_t built_size_ = 0;  ///< geoms.size() at build(): a query on another set scans all_
};

/// Uniform-grid broad phase over robot discs, rebuilt every sub-step.
class RobotIndex {
 public:
  /// Indexes the discs (positions c, radii r); NaN positions are skipped.
  void build(const std::vector<Vec2d>& c, const std::vector<double>& r);

  /// The robot nearest to robot i (body clearance), exact.
  Nearest nearest(int i) const;

 private:
  const std::vector<Vec2d>* c_ = nullptr;
  const std::vector<double>* r_ = nullptr;
  double cell_ = 1.0, r_max_ = 0;
  Vec2d origin_{0, 0};
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_, items_;
  std::vector<int> cell_of_;
};

/// Distance between a sphere and a box computed by FCL's narrow phase (GJK/libccd), the
/// one FCL pair dependencies.md §2.3 found exact; the box is extruded to height 1 m and the
/// sphere sits in its mid-plane. Used by tests to cross-check disc_box. Returns -1 on overlap
/// (FCL's convention).
double fcl_sphere_box_distance(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half,
                               double angle);

}  // namespace vpf::sim
