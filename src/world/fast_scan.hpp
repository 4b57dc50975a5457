// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// A fast exact range scanner (issue #9): the closest hit of every ray of a scan against the
/// static geometry of a World and the robot discs, in double precision, with the semantics of
/// World::cast (dependencies.md §2.2): segments are two-sided; boxes, polygons, circles and
/// robot discs are solid only from outside (a ray starting inside or on one of them does not
/// hit it); the scanning robot's own disc is ignored; no hit within max_range is +inf. The
/// segments of a traced grid map (StaticGeom::one_sided) are hit only from their free side:
/// from free space the first crossing of a contour always enters the occupied side, so this
/// changes nothing there and halves the edges tested (Box2D's chains would also report the
/// exit for a ray that starts inside an occupied region).
///
/// Per scan there is one broad-phase query (a uniform grid over the static shapes and one over
/// the robots, cells within max_range of the origin), and each candidate is tested only
/// against the rays inside its angular interval as seen from the origin (binary search for
/// the first ray, then a branch-free loop over the covered rays). A convex shape is reduced to
/// the edges that face the origin, which also makes "inside: no hit" automatic.
///
/// Usage: set_static(world.geoms()) once; update_static(world.geoms(), i) (or set_static
/// again) whenever shape i appears, moves or disappears; set_robots(...) once per tick after
/// the robots moved; then scan(...) per robot. Not thread-safe (scan uses scratch buffers):
/// one scanner per thread.

#include <cstdint>
#include <vector>

#include <vpf/scan.hpp>
#include <vpf/sim/scenario.hpp>

#include "world/clearance.hpp"

namespace vpf::sim {

/// atan2(y, x) [rad] in [-pi, pi] to within 2e-6 rad (polynomial; used only to pick the rays
/// a shape may cover, with a margin), 0 for (0, 0).
[[nodiscard]] double fast_atan2(double y, double x) noexcept;

/// Where scan() writes its results: `n` entries each (n = number of rays), in ray order.
struct FastScanOut {
  double* range = nullptr;           ///< distance from the origin [m]; +inf: nothing in range
  vpf::HitClass* hit = nullptr;      ///< kNone, kStatic or kRobot (may be nullptr)
  std::int32_t* robot_id = nullptr;  ///< robot hit (kRobot), else -1 (may be nullptr)
  std::int32_t* geom = nullptr;      ///< static shape hit (kStatic), else -1 (may be nullptr)
};

/// Exact closest-hit ray casting for whole scans (value type: a few vectors).
class FastScanner {
 public:
  /// Indexes the static shapes (inactive ones are kept but never hit). `cell` is the grid
  /// cell size [m], > 0; about half the usual max range is a good choice.
  void set_static(const std::vector<StaticGeom>& geoms, double cell = 2.0);

  /// Re-reads shape `index` of `geoms` after it appeared (index == previous size), moved,
  /// changed or became inactive; cost O(cells it covers). Shapes outside the grid built by
  /// set_static are still found (they go to the border cells), only less efficiently.
  /// Returns false (and changes nothing) for an index outside geoms or beyond the next new one.
  bool update_static(const std::vector<StaticGeom>& geoms, int index);

  /// Sets the robot discs for the next scans: centre c[i] (world) [m] and radius r[i] [m] of
  /// robot i. Non-finite centres or radii <= 0 are never hit. Call once per tick.
  void set_robots(const std::vector<Vec2d>& c, const std::vector<double>& r);

  /// Number of static shapes indexed (active or not).
  [[nodiscard]] int static_count() const noexcept { return static_cast<int>(shapes_.size()); }

  /// Casts `n` rays from `origin_W` [m] in the world directions heading + angle_R[k] [rad]
  /// up to `max_range` [m] (> 0), ignoring robot `ignore_robot` (-1: none), and writes the
  /// closest hit of each ray to `out`. Fastest with angles sorted increasing and spanning
  /// less than 2 pi (a laser; evenly spaced is faster still); unsorted angles are sorted
  /// internally, and a span of 2 pi or more tests every candidate against every ray (both
  /// give the same, exact, results).
  /// The unit vectors of the last angle set are cached, so a fixed ray set costs no sin/cos,
  /// and a set within 0.05 rad of it ray by ray (angle noise) only a short polynomial per ray.
  /// A non-finite origin, heading or angle, or max_range <= 0, gives NaN ranges (invalid).
  void scan(const Vec2d& origin_W, double heading, const double* angle_R, int n, double max_range,
            int ignore_robot, const FastScanOut& out);

 private:
  /// One static shape: bounding circle, its edges (polygon/box/segment) or a circle.
  struct Prepared {
    bool active = false;
    bool circle = false;
    bool two_sided = false;                    ///< a segment (hit from both sides)
    double cx = 0, cy = 0, br = 0;             ///< bounding circle (centre [m], radius [m])
    double radius = 0;                         ///< circle radius [m]
    int e0 = 0, ne = 0, cap = 0;               ///< edges_[e0, e0 + ne), slots reserved
    int gx0 = 0, gy0 = 0, gx1 = -1, gy1 = -1;  ///< grid cells it is listed in
    /// a run of chained one-sided map segments (geoms index .. index + ne - 1, edge k is
    /// segment index + k) held by its first segment; the others have chained_to = that index
    bool chain = false;
    int chained_to = -1;
  };

  /// Most segments of a traced map contour tested as one shape.
  static constexpr int kChainEdges = 8;

  /// Edge a -> a + e (polygon edges are counter-clockwise: inside on the left).
  struct Edge {
    double ax = 0, ay = 0, ex = 0, ey = 0;
    double inv_l2 = 0;  ///< 1 / |e|^2 (the range test needs no division)
  };

  static Edge make_edge(const Vec2d& a, const Vec2d& b) {
    const Vec2d e = b - a;
    return Edge{a.x(), a.y(), e.x(), e.y(), 1.0 / e.squaredNorm()};
  }

  void prepare(const StaticGeom& g, Prepared& p);
  /// One shape for geoms[i, j): chained one-sided segments (j - i <= kChainEdges).
  void prepare_chain(const std::vector<StaticGeom>& geoms, std::size_t i, std::size_t j);
  void insert_cells(int index);
  void erase_cells(int index);
  void cell_range(double x0, double y0, double x1, double y1, int& gx0, int& gy0, int& gx1,
                  int& gy1) const noexcept;
  void set_rays(const double* angle_R, int n);

  // per-candidate narrow phase over the rays of its angular interval
  void cast_static(double ox, double oy, double max_range);
  void cast_shape(int index, double ox, double oy, double max_range);
  void cast_robots(double ox, double oy, double max_range, int ignore_robot);
  void write_out(const FastScanOut& out) const;
  void cast_edge(double px, double py, double ex, double ey, std::int32_t owner);
  void cast_rays(double px, double py, double ex, double ey, double cpe, int k0, int k1, int k2,
                 int k3, std::int32_t owner);
  void cast_chain(const Prepared& p, int index, double ox, double oy, double r2);
  void cast_circle(double sx, double sy, double r, std::int32_t owner);
  void interval(double lo, double hi, int& k0, int& k1, int& k2, int& k3) const noexcept;
  [[nodiscard]] int first_at_least(double x, int a, int b) const noexcept;
  [[nodiscard]] int first_above(double x, int a, int b) const noexcept;

  // static scene
  std::vector<Prepared> shapes_;
  std::vector<Edge> edges_;
  double cell_ = 2.0;
  double gx_ = 0, gy_ = 0;  ///< grid origin [m]
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;

  // robots (CSR grid rebuilt per set_robots)
  std::vector<double> rx_, ry_, rr_;
  double r_max_ = 0;
  double rcell_ = 2.0, rgx_ = 0, rgy_ = 0;
  int rnx_ = 0, rny_ = 0;
  std::vector<int> rstart_, ritems_;

  // ray set (cached) and per-scan scratch, in sorted ray order
  std::vector<double> ray_angle_;                         ///< the angles as given
  std::vector<double> base_angle_, base_cos_, base_sin_;  ///< last set with exact sin/cos
  std::vector<int> order_;                ///< sorted position -> input index (empty: identity)
  std::vector<double> sa_, ucos_, usin_;  ///< sorted angles and their unit vectors (robot frame)
  double ray_step_ = 0;                   ///< > 0: sa_ is evenly spaced by this (index guess)
  double inv_ray_step_ = 0;               ///< 1 / ray_step_ (0 with it)
  std::vector<double> dx_, dy_, best_;
  std::vector<std::int32_t> owner_;
  double heading_ = 0;
};

}  // namespace vpf::sim
