// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The one set of rules for what the world can build (private to src/). The scenario loader
/// rejects a shape that breaks them at the shape's file:line:col; World checks the same rules
/// again before it hands a shape to Box2D, so the two cannot disagree (issue #16: the loader
/// used to accept shapes that World refused or that tripped a Box2D assertion).

#include <string>

#include <vpf/sim/scenario.hpp>

namespace vpf::sim {

/// Smallest box half size, circle radius and segment length the world builds [m]: strictly
/// larger than this. Far below Box2D's contact tolerance (b2_linearSlop, 5 mm), so a thinner
/// shape would be an input mistake rather than geometry anyone means.
inline constexpr double kMinShapeSize = 0.001;

/// The point World puts a static body at: box and circle centre, mean of polygon and segment
/// points. Box2D gets the vertices relative to it, in single precision.
Vec2d body_origin(const Shape& s);

/// Why World cannot build `s` as a static body, or "" when it can. Boxes, circles, segments:
/// finite and larger than kMinShapeSize. Polygons: 3..8 finite vertices, the exact rules of
/// scenario_geom::polygon_problem() (convex, counter-clockwise, simple, no repeated or
/// collinear vertex), then Box2D 2.4.1's b2PolygonShape::Set replayed in single precision on
/// the vertices World hands it: no two closer than the weld distance 0.5 * b2_linearSlop, a
/// convex hull that keeps every vertex, edges longer than b2_epsilon and an area (as
/// ComputeCentroid sums it) above b2_epsilon.
std::string shape_problem(const Shape& s);

/// Why World cannot build boundary walls around [lo, hi], or "" when it can: both sizes above
/// 1 cm, and the corners (in single precision) farther apart than b2_linearSlop, which
/// b2ChainShape::CreateLoop asserts.
std::string world_bounds_problem(const Vec2d& lo, const Vec2d& hi);

}  // namespace vpf::sim
