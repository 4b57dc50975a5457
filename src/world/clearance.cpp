// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

namespace vpf::sim {

namespace {

/// Calls visit(x, y) for every cell of the square ring at Chebyshev distance k around
/// (ix, iy) (k = 0: the cell itself). The grids' nearest queries search ring by ring.
template <class Visit>
void visit_ring(int ix, int iy, int k, Visit& visit) {
  if (k == 0) {
    visit(ix, iy);
    return;
  }
  for (int x = ix - k; x <= ix + k; ++x) {
    visit(x, iy - k);
    visit(x, iy + k);
  }
  for (int y = iy - k + 1; y <= iy + k - 1; ++y) {
    visit(ix - k, y);
    visit(ix + k, y);
  }
}

double cross(const Vec2d& a, const Vec2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double point_segment_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) noexcept {
  const Vec2d e = b - a;
  const double l2 = e.squaredNorm();
  double u = l2 > 0 ? (p - a).dot(e) / l2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return (p - (a + u * e)).norm();
}

double disc_segment(const Vec2d& c, double r, const Vec2d& a, const Vec2d& b) noexcept {
  return point_segment_distance(c, a, b) - r;
}

double disc_box(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half,
                double angle) noexcept {
  return disc_box(c, r, center, half, std::cos(angle), std::sin(angle));
}

double disc_box(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half, double cs,
                double sn) noexcept {
  // point in the box frame, then the exact signed distance of an axis-aligned box
  const Vec2d d = c - center;
  const Vec2d p(cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y());
  const double qx = std::abs(p.x()) - half.x();
  const double qy = std::abs(p.y()) - half.y();
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  const double inside = std::min(std::max(qx, qy), 0.0);
  return outside + inside - r;
}

double disc_polygon(const Vec2d& c, double r, const std::vector<Vec2d>& pts) noexcept {
  const std::size_t n = pts.size();
  if (n == 0) {
    return std::numeric_limits<double>::infinity();
  }
  double dmin = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d& a = pts[i];
    const Vec2d& b = pts[(i + 1) % n];
    dmin = std::min(dmin, point_segment_distance(c, a, b));
    if (cross(b - a, c - a) < 0) {
      inside = false;
    }
  }
  return (inside ? -dmin : dmin) - r;
}

double disc_circle(const Vec2d& c, double r, const Vec2d& center, double radius) noexcept {
  return (c - center).norm() - radius - r;
}

StaticGeom make_geom(const Shape& shape) {
  StaticGeom g;
  g.kind = shape.kind;
  g.center = shape.center;
  g.half = shape.half_extents;
  g.angle = shape.angle;
  g.cos_angle = std::cos(shape.angle);
  g.sin_angle = std::sin(shape.angle);
  g.radius = shape.radius;
  g.points = shape.points;
  switch (shape.kind) {
    case Shape::Kind::kBox: {
      const double cs = std::abs(std::cos(shape.angle));
      const double sn = std::abs(std::sin(shape.angle));
      const Vec2d ext(cs * g.half.x() + sn * g.half.y(), sn * g.half.x() + cs * g.half.y());
      g.aabb_min = g.center - ext;
      g.aabb_max = g.center + ext;
      break;
    }
    case Shape::Kind::kCircle:
      g.aabb_min = g.center - Vec2d(g.radius, g.radius);
      g.aabb_max = g.center + Vec2d(g.radius, g.radius);
      break;
    case Shape::Kind::kPolygon:
    case Shape::Kind::kSegment: {
      if (g.points.empty()) {
        throw std::invalid_argument("make_geom: polygon or segment without points");
      }
      g.aabb_min = g.aabb_max = g.points.front();
      for (const auto& p : g.points) {
        g.aabb_min = g.aabb_min.cwiseMin(p);
        g.aabb_max = g.aabb_max.cwiseMax(p);
      }
      Vec2d sum(0, 0);
      for (const auto& p : g.points) {
        sum += p;
      }
      g.center = sum / static_cast<double>(g.points.size());
      break;
    }
  }
  return g;
}

double signed_distance(const StaticGeom& g, const Vec2d& p) noexcept {
  switch (g.kind) {
    case Shape::Kind::kBox:
      return disc_box(p, 0.0, g.center, g.half, g.cos_angle, g.sin_angle);
    case Shape::Kind::kCircle:
      return disc_circle(p, 0.0, g.center, g.radius);
    case Shape::Kind::kPolygon:
      return disc_polygon(p, 0.0, g.points);
    case Shape::Kind::kSegment:
      return g.points.size() >= 2 ? point_segment_distance(p, g.points[0], g.points[1])
                                  : std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

// ---- StaticIndex --------------------------------------------------------------------------

void StaticIndex::build(const std::vector<StaticGeom>& geoms, double cell) {
  all_.clear();
  cells_.clear();
  built_size_ = geoms.size();
  Vec2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2d hi = -lo;
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    if (!geoms[i].active) {
      continue;
    }
    all_.push_back(static_cast<int>(i));
    lo = lo.cwiseMin(geoms[i].aabb_min);
    hi = hi.cwiseMax(geoms[i].aabb_max);
  }
  if (all_.empty()) {
    nx_ = ny_ = 0;
    return;
  }
  cell_ = cell > 0 ? cell : 1.0;
  // keep the grid at most ~1M cells
  const Vec2d span = hi - lo;
  while ((span.x() / cell_ + 3) * (span.y() / cell_ + 3) > 1e6) {
    cell_ *= 2;
  }
  origin_ = lo - Vec2d(cell_, cell_);
  nx_ = static_cast<int>(std::floor(span.x() / cell_)) + 3;
  ny_ = static_cast<int>(std::floor(span.y() / cell_)) + 3;
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  for (int i : all_) {
    const auto& g = geoms[static_cast<std::size_t>(i)];
    const int x0 = static_cast<int>(std::floor((g.aabb_min.x() - origin_.x()) / cell_));
    const int x1 = static_cast<int>(std::floor((g.aabb_max.x() - origin_.x()) / cell_));
    const int y0 = static_cast<int>(std::floor((g.aabb_min.y() - origin_.y()) / cell_));
    const int y1 = static_cast<int>(std::floor((g.aabb_max.y() - origin_.y()) / cell_));
    for (int y = std::max(y0, 0); y <= std::min(y1, ny_ - 1); ++y) {
      for (int x = std::max(x0, 0); x <= std::min(x1, nx_ - 1); ++x) {
        cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
               static_cast<std::size_t>(x)]
            .push_back(i);
      }
    }
  }
}

Nearest StaticIndex::nearest(const std::vector<StaticGeom>& geoms, const Vec2d& c, double r) const {
  Nearest best;
  if (all_.empty() || !std::isfinite(c.x()) || !std::isfinite(c.y())) {
    return best;
  }
  double best_sd = std::numeric_limits<double>::infinity();
  auto consider = [&](int i) {
    const double sd = signed_distance(geoms[static_cast<std::size_t>(i)], c);
    if (sd < best_sd) {
      best_sd = sd;
      best.index = i;
    }
  };
  const int ix = static_cast<int>(std::floor((c.x() - origin_.x()) / cell_));
  const int iy = static_cast<int>(std::floor((c.y() - origin_.y()) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_ || built_size_ != geoms.size()) {
    for (int i : all_) {
      consider(i);
    }
    best.clearance = best_sd - r;
    return best;
  }
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) {
      return;
    }
    for (int i : cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                        static_cast<std::size_t>(x)]) {
      // a shape listed in several cells is considered again: the minimum and the first
      // index reaching it (strict <) stay the same, and no per-query scratch is written, so
      // the seed's workers can query at once
      consider(i);
    }
  };
  const int kmax = std::max(nx_, ny_);
  for (int k = 0; k <= kmax; ++k) {
    visit_ring(ix, iy, k, visit);
    // every shape not seen yet lies in rings > k, at least k cells away
    if (best_sd <= static_cast<double>(k) * cell_) {
      break;
    }
  }
  best.clearance = best_sd - r;
  return best;
}

// ---- RobotIndex ---------------------------------------------------------------------------

void RobotIndex::build(const std::vector<Vec2d>& c, const std::vector<double>& r) {
  c_ = &c;
  r_ = &r;
  const std::size_t n = c.size();
  Vec2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2d hi = -lo;
  r_max_ = 0;
  std::size_t finite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!c[i].allFinite()) {
      continue;
    }
    ++finite;
    lo = lo.cwiseMin(c[i]);
    hi = hi.cwiseMax(c[i]);
    r_max_ = std::max(r_max_, r[i]);
  }
  cell_of_.assign(n, -1);
  if (finite == 0) {
    nx_ = ny_ = 0;
    return;
  }
  const Vec2d span = hi - lo;
  // about one robot per cell, never smaller than a robot diameter
  cell_ = std::max({2.0 * r_max_, 0.1,
                    std::sqrt(std::max(span.x() * span.y(), 1e-6) / static_cast<double>(finite))});
  while ((span.x() / cell_ + 1) * (span.y() / cell_ + 1) > 4.0 * static_cast<double>(finite) + 16) {
    cell_ *= 1.5;
  }
  origin_ = lo;
  nx_ = static_cast<int>(std::floor(span.x() / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(span.y() / cell_)) + 1;
  const std::size_t ncell = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!c[i].allFinite()) {
      continue;
    }
    const int x = std::min(nx_ - 1, static_cast<int>(std::floor((c[i].x() - lo.x()) / cell_)));
    const int y = std::min(ny_ - 1, static_cast<int>(std::floor((c[i].y() - lo.y()) / cell_)));
    cell_of_[i] = y * nx_ + x;
    ++start_[static_cast<std::size_t>(cell_of_[i]) + 1];
  }
  for (std::size_t k = 0; k < ncell; ++k) {
    start_[k + 1] += start_[k];
  }
  items_.assign(finite, 0);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (cell_of_[i] >= 0) {
      items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_[i])]++)] =
          static_cast<int>(i);
    }
  }
}

Nearest RobotIndex::nearest(int i) const {
  Nearest best;
  const auto ui = static_cast<std::size_t>(i);
  if (c_ == nullptr || ui >= cell_of_.size() || cell_of_[ui] < 0) {
    return best;
  }
  const auto& c = *c_;
  const auto& r = *r_;
  const int ix = cell_of_[ui] % nx_;
  const int iy = cell_of_[ui] / nx_;
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) {
      return;
    }
    const auto k = static_cast<std::size_t>(y * nx_ + x);
    for (int q = start_[k]; q < start_[k + 1]; ++q) {
      const int j = items_[static_cast<std::size_t>(q)];
      if (j == i) {
        continue;
      }
      const auto uj = static_cast<std::size_t>(j);
      const double cl = disc_disc(c[ui], r[ui], c[uj], r[uj]);
      if (cl < best.clearance || (cl == best.clearance && j < best.index)) {
        best.clearance = cl;
        best.index = j;
      }
    }
  };
  const int kmax = std::max(nx_, ny_);
  for (int k = 0; k <= kmax; ++k) {
    visit_ring(ix, iy, k, visit);
    if (best.clearance <= static_cast<double>(k) * cell_ - r[ui] - r_max_) {
      break;
    }
  }
  return best;
}

// ---- FCL cross-check --------------------------------------------------------------------------

double fcl_sphere_box_distance(const Vec2d& c, double r, const Vec2d& center, const Vec2d& half,
                               double angle) {
  if (!c.allFinite() || !center.allFinite() || !half.allFinite() || !std::isfinite(r) ||
      !std::isfinite(angle)) {
    throw std::invalid_argument("fcl_sphere_box_distance: non-finite input");
  }
  const fcl::Sphered sphere(r);
  const fcl::Boxd box(2 * half.x(), 2 * half.y(), 1.0);
  fcl::Transform3d tf_s = fcl::Transform3d::Identity();
  tf_s.translation() = fcl::Vector3d(c.x(), c.y(), 0.0);
  fcl::Transform3d tf_b = fcl::Transform3d::Identity();
  tf_b.linear() = fcl::AngleAxisd(angle, fcl::Vector3d::UnitZ()).toRotationMatrix();
  tf_b.translation() = fcl::Vector3d(center.x(), center.y(), 0.0);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  return fcl::distance(&sphere, tf_s, &box, tf_b, request, result);
}

}  // namespace vpf::sim
