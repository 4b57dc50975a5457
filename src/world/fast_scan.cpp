// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "world/fast_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace vpf::sim {

namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kTwoPi = 2 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// angular intervals are widened by this much: several times the error of fast_atan2, so
// that no ray the exact test would accept is left out (the exact test rejects the extras)
constexpr double kAngleMargin = 1e-5;

// grids never get more cells than this per axis (the cell grows instead)
constexpr int kMaxCellsPerAxis = 512;

// owner codes of a ray: kNoHit, a static shape index >= 0, or robot i as -(i + 2)
constexpr std::int32_t kNoHit = -1;

std::int32_t robot_owner(int i) noexcept {
  return -(i + 2);
}

bool finite2(double x, double y) noexcept {
  return std::isfinite(x) && std::isfinite(y);
}

int clamp_cell(double v, int n) noexcept {
  if (!(v > 0)) {
    return 0;
  }
  if (v >= static_cast<double>(n - 1)) {
    return n - 1;
  }
  return static_cast<int>(v);
}

/// dst[ord[k]] = f(k) for k < n (ord == nullptr: identity); nothing when dst is nullptr.
template <class T, class F>
void scatter(T* dst, const int* ord, std::size_t n, F f) {
  if (dst == nullptr) {
    return;
  }
  if (ord == nullptr) {
    for (std::size_t k = 0; k < n; ++k) {
      dst[k] = f(k);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      dst[static_cast<std::size_t>(ord[k])] = f(k);
    }
  }
}

}  // namespace

double fast_atan2(double y, double x) noexcept {
  // minimax polynomial for atan on [0, 1], then octant reconstruction
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const double mx = std::max(ax, ay);
  const double mn = std::min(ax, ay);
  if (!(mx > 0)) {
    return 0.0;
  }
  const double a = mn / mx;
  const double s = a * a;
  double r = a * (0.99997726 +
                  s * (-0.33262347 +
                       s * (0.19354346 + s * (-0.11643287 + s * (0.05265332 + s * -0.01172120)))));
  if (ay > ax) {
    r = 0.5 * kPi - r;
  }
  if (x < 0) {
    r = kPi - r;
  }
  return y < 0 ? -r : r;
}

// ---- static scene --------------------------------------------------------------------------

void FastScanner::prepare(const StaticGeom& g, Prepared& p) {
  p.active = g.active;
  p.circle = g.kind == Shape::Kind::kCircle;
  const bool segment = g.kind == Shape::Kind::kSegment;
  p.two_sided = segment && !g.one_sided;
  // the polygon outline (counter-clockwise) or the segment
  Vec2d v[8];
  for (auto& w : v) {
    w.setZero();
  }
  int nv = 0;
  switch (g.kind) {
    case Shape::Kind::kCircle:
      p.cx = g.center.x();
      p.cy = g.center.y();
      p.radius = g.radius;
      p.br = g.radius;
      p.ne = 0;
      return;
    case Shape::Kind::kBox: {
      const double cs = std::cos(g.angle);
      const double sn = std::sin(g.angle);
      const double hx = g.half.x();
      const double hy = g.half.y();
      const double lx[4] = {-hx, hx, hx, -hx};
      const double ly[4] = {-hy, -hy, hy, hy};
      for (int k = 0; k < 4; ++k) {
        v[k] = g.center + Vec2d(cs * lx[k] - sn * ly[k], sn * lx[k] + cs * ly[k]);
      }
      nv = 4;
      break;
    }
    case Shape::Kind::kPolygon:
    case Shape::Kind::kSegment:
      nv = static_cast<int>(std::min<std::size_t>(g.points.size(), 8));
      for (int k = 0; k < nv; ++k) {
        v[k] = g.points[static_cast<std::size_t>(k)];
      }
      break;
  }
  const int ne = segment ? (nv >= 2 ? 1 : 0) : (nv >= 3 ? nv : 0);
  if (ne == 0) {
    p.active = false;  // degenerate input (World never holds one): never hit
  }
  if (ne > p.cap) {
    // new slots at the end (the old ones, if any, are simply abandoned)
    p.e0 = static_cast<int>(edges_.size());
    p.cap = ne;
    edges_.resize(edges_.size() + static_cast<std::size_t>(ne));
  }
  p.ne = ne;
  Vec2d lo = v[0];
  Vec2d hi = v[0];
  for (int k = 0; k < nv; ++k) {
    lo = lo.cwiseMin(v[k]);
    hi = hi.cwiseMax(v[k]);
  }
  const Vec2d c = 0.5 * (lo + hi);
  p.cx = c.x();
  p.cy = c.y();
  p.br = 0.5 * (hi - lo).norm();
  for (int k = 0; k < ne; ++k) {
    const Vec2d& a = v[k];
    const Vec2d& b = v[(k + 1) % nv];
    edges_[static_cast<std::size_t>(p.e0) + static_cast<std::size_t>(k)] = make_edge(a, b);
  }
}

void FastScanner::prepare_chain(const std::vector<StaticGeom>& geoms, std::size_t i,
                                std::size_t j) {
  Prepared& p = shapes_[i];
  p = Prepared{};
  p.active = true;
  p.chain = true;
  p.ne = p.cap = static_cast<int>(j - i);
  p.e0 = static_cast<int>(edges_.size());
  Vec2d lo = geoms[i].points[0];
  Vec2d hi = lo;
  for (std::size_t k = i; k < j; ++k) {
    const Vec2d& a = geoms[k].points[0];
    const Vec2d& b = geoms[k].points[1];
    edges_.push_back(make_edge(a, b));
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
    if (k > i) {
      shapes_[k] = Prepared{};
      shapes_[k].chained_to = static_cast<int>(i);
    }
  }
  const Vec2d c = 0.5 * (lo + hi);
  p.cx = c.x();
  p.cy = c.y();
  p.br = 0.5 * (hi - lo).norm();
}

void FastScanner::cell_range(double x0, double y0, double x1, double y1, int& gx0, int& gy0,
                             int& gx1, int& gy1) const noexcept {
  gx0 = clamp_cell((x0 - gx_) / cell_, nx_);
  gy0 = clamp_cell((y0 - gy_) / cell_, ny_);
  gx1 = clamp_cell((x1 - gx_) / cell_, nx_);
  gy1 = clamp_cell((y1 - gy_) / cell_, ny_);
}

void FastScanner::insert_cells(int index) {
  Prepared& p = shapes_[static_cast<std::size_t>(index)];
  p.gx0 = 0;
  p.gy0 = 0;
  p.gx1 = -1;
  p.gy1 = -1;
  if (!p.active || !finite2(p.cx, p.cy) || !std::isfinite(p.br)) {
    return;
  }
  cell_range(p.cx - p.br, p.cy - p.br, p.cx + p.br, p.cy + p.br, p.gx0, p.gy0, p.gx1, p.gy1);
  for (int y = p.gy0; y <= p.gy1; ++y) {
    for (int x = p.gx0; x <= p.gx1; ++x) {
      cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
             static_cast<std::size_t>(x)]
          .push_back(index);
    }
  }
}

void FastScanner::erase_cells(int index) {
  Prepared& p = shapes_[static_cast<std::size_t>(index)];
  for (int y = p.gy0; y <= p.gy1; ++y) {
    for (int x = p.gx0; x <= p.gx1; ++x) {
      auto& cell = cells_[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(x)];
      cell.erase(std::remove(cell.begin(), cell.end(), index), cell.end());
    }
  }
  p.gx1 = -1;
  p.gy1 = -1;
}

void FastScanner::set_static(const std::vector<StaticGeom>& geoms, double cell) {
  shapes_.assign(geoms.size(), Prepared{});
  edges_.clear();
  for (std::size_t i = 0; i < geoms.size();) {
    // a traced map's contours: runs of consecutive chained segments become one shape each,
    // so that the broad phase handles a few edges at once, as for a box
    std::size_t j = i;
    const auto chainable = [&](std::size_t k) {
      const StaticGeom& g = geoms[k];
      return g.one_sided && g.active && g.kind == Shape::Kind::kSegment && g.points.size() == 2;
    };
    while (j < geoms.size() && j - i < static_cast<std::size_t>(kChainEdges) && chainable(j) &&
           (j == i || geoms[j].points[0] == geoms[j - 1].points[1])) {
      ++j;
    }
    if (j - i >= 2) {
      prepare_chain(geoms, i, j);
      i = j;
    } else {
      prepare(geoms[i], shapes_[i]);
      ++i;
    }
  }
  // grid over the bounding circles of the active shapes
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (const auto& p : shapes_) {
    if (p.active && finite2(p.cx, p.cy) && std::isfinite(p.br)) {
      x0 = std::min(x0, p.cx - p.br);
      y0 = std::min(y0, p.cy - p.br);
      x1 = std::max(x1, p.cx + p.br);
      y1 = std::max(y1, p.cy + p.br);
    }
  }
  if (!(x0 <= x1)) {
    x0 = y0 = 0;
    x1 = y1 = 1;
  }
  cell_ = (std::isfinite(cell) && cell > 0) ? cell : 2.0;
  const double span = std::max(x1 - x0, y1 - y0);
  cell_ = std::max(cell_, span / kMaxCellsPerAxis);
  gx_ = x0;
  gy_ = y0;
  nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_)));
  cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    insert_cells(static_cast<int>(i));
  }
  stamp_.assign(shapes_.size(), 0);
  epoch_ = 0;
}

bool FastScanner::update_static(const std::vector<StaticGeom>& geoms, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= geoms.size() ||
      static_cast<std::size_t>(index) > shapes_.size()) {
    return false;
  }
  const auto ui = static_cast<std::size_t>(index);
  if (ui < shapes_.size() && (shapes_[ui].chain || shapes_[ui].chained_to >= 0)) {
    set_static(geoms, cell_);  // a map contour (never moved by World): rebuild all
    return true;
  }
  if (ui == shapes_.size()) {
    shapes_.emplace_back();
    stamp_.push_back(0);
  } else {
    erase_cells(index);
  }
  prepare(geoms[ui], shapes_[ui]);
  insert_cells(index);
  return true;
}

// ---- robots ---------------------------------------------------------------------------------

void FastScanner::set_robots(const std::vector<Vec2d>& c, const std::vector<double>& r) {
  const std::size_t n = std::min(c.size(), r.size());
  rx_.resize(n);
  ry_.resize(n);
  rr_.resize(n);
  r_max_ = 0;
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = finite2(c[i].x(), c[i].y()) && std::isfinite(r[i]) && r[i] > 0;
    rx_[i] = c[i].x();
    ry_[i] = c[i].y();
    rr_[i] = ok ? r[i] : -1.0;  // radius -1: never hit
    if (ok) {
      r_max_ = std::max(r_max_, r[i]);
      x0 = std::min(x0, rx_[i]);
      y0 = std::min(y0, ry_[i]);
      x1 = std::max(x1, rx_[i]);
      y1 = std::max(y1, ry_[i]);
    }
  }
  if (!(x0 <= x1)) {
    x0 = y0 = 0;
    x1 = y1 = 1;
  }
  // counting sort of the centres into cells (CSR)
  rcell_ = std::max({1.0, 4.0 * r_max_, std::max(x1 - x0, y1 - y0) / kMaxCellsPerAxis});
  rgx_ = x0;
  rgy_ = y0;
  rnx_ = std::max(1, static_cast<int>(std::floor((x1 - x0) / rcell_)) + 1);
  rny_ = std::max(1, static_cast<int>(std::floor((y1 - y0) / rcell_)) + 1);
  const std::size_t ncell = static_cast<std::size_t>(rnx_) * static_cast<std::size_t>(rny_);
  rstart_.assign(ncell + 1, 0);
  std::vector<int>& items = ritems_;
  items.assign(n, -1);
  auto cell_of = [&](std::size_t i) {
    return static_cast<std::size_t>(clamp_cell((ry_[i] - rgy_) / rcell_, rny_)) *
               static_cast<std::size_t>(rnx_) +
           static_cast<std::size_t>(clamp_cell((rx_[i] - rgx_) / rcell_, rnx_));
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (rr_[i] > 0) {
      ++rstart_[cell_of(i) + 1];
    }
  }
  std::partial_sum(rstart_.begin(), rstart_.end(), rstart_.begin());
  std::vector<int> fill(rstart_.begin(), rstart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (rr_[i] > 0) {
      items[static_cast<std::size_t>(fill[cell_of(i)]++)] = static_cast<int>(i);
    }
  }
}

// ---- scan -----------------------------------------------------------------------------------

void FastScanner::set_rays(const double* angle_R, int n) {
  const auto un = static_cast<std::size_t>(n);
  if (ray_angle_.size() == un &&
      std::memcmp(angle_R, ray_angle_.data(), un * sizeof(double)) == 0) {
    return;  // cached
  }
  ray_angle_.assign(angle_R, angle_R + n);
  order_.clear();
  if (!std::is_sorted(angle_R, angle_R + n)) {
    order_.resize(un);
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
      return angle_R[a] < angle_R[b];
    });
  }
  dx_.resize(un);
  dy_.resize(un);
  best_.resize(un);
  owner_.resize(un);

  // unit vectors (input order, in dx_/dy_ as scratch). Angle noise moves each ray a little
  // off a base set: then rotate the base vectors by the offset (Taylor series, exact to
  // rounding for |offset| <= kMaxOffset) instead of calling sin and cos per ray
  constexpr double kMaxOffset = 0.05;
  bool near = base_angle_.size() == un;
  for (std::size_t k = 0; near && k < un; ++k) {
    near = std::abs(angle_R[k] - base_angle_[k]) <= kMaxOffset;
  }
  if (!near) {
    base_angle_.assign(angle_R, angle_R + n);
    base_cos_.resize(un);
    base_sin_.resize(un);
    for (std::size_t k = 0; k < un; ++k) {
      base_cos_[k] = std::cos(angle_R[k]);
      base_sin_[k] = std::sin(angle_R[k]);
    }
  }
  {
    const double* __restrict ba = base_angle_.data();
    const double* __restrict bc = base_cos_.data();
    const double* __restrict bs = base_sin_.data();
    double* __restrict uc = dx_.data();
    double* __restrict us = dy_.data();
    for (std::size_t k = 0; k < un; ++k) {
      const double d = angle_R[k] - ba[k];
      const double d2 = d * d;
      // the next terms, d^9/9! and d^10/10!, are below 1e-17 for |d| <= 0.05
      const double c = 1.0 - d2 / 2 * (1.0 - d2 / 12 * (1.0 - d2 / 30 * (1.0 - d2 / 56)));
      const double sn = d * (1.0 - d2 / 6 * (1.0 - d2 / 20 * (1.0 - d2 / 42)));
      uc[k] = bc[k] * c - bs[k] * sn;
      us[k] = bs[k] * c + bc[k] * sn;
    }
  }
  sa_.resize(un);
  ucos_.resize(un);
  usin_.resize(un);
  for (std::size_t k = 0; k < un; ++k) {
    const std::size_t i = order_.empty() ? k : static_cast<std::size_t>(order_[k]);
    sa_[k] = angle_R[i];
    ucos_[k] = dx_[i];
    usin_[k] = dy_[i];
  }
  // evenly spaced rays (a laser): the index of an angle is a division, not a search
  ray_step_ = 0;
  inv_ray_step_ = 0;
  if (n >= 2) {
    const double step = (sa_[un - 1] - sa_[0]) / static_cast<double>(n - 1);
    bool even = step > 0;
    for (std::size_t k = 0; even && k < un; ++k) {
      even = std::abs(sa_[k] - (sa_[0] + static_cast<double>(k) * step)) <= 1e-6 * step;
    }
    ray_step_ = even ? step : 0;
    inv_ray_step_ = even ? 1.0 / step : 0;
  }
}

int FastScanner::first_at_least(double x, int a, int b) const noexcept {
  // the first k in [a, b) with sa_[k] >= x (b if none), or for evenly spaced rays at most one
  // less: a ray too many is harmless (every ray is tested exactly), a missed one is not, and
  // the exact index costs a search with mispredicted branches in the innermost loop
  const double* sa = sa_.data();
  if (ray_step_ > 0) {
    // sa[k] = sa[0] + k step within 1e-6 step, so floor(g) <= the exact index
    const double g = (x - sa[0]) * inv_ray_step_;
    return g <= a ? a : (g >= b ? b : static_cast<int>(g));
  }
  return static_cast<int>(std::lower_bound(sa + a, sa + b, x) - sa);
}

int FastScanner::first_above(double x, int a, int b) const noexcept {
  // the first k in [a, b) with sa_[k] > x (b if none), or for evenly spaced rays at most one
  // more (see first_at_least)
  const double* sa = sa_.data();
  if (ray_step_ > 0) {
    const double g = (x - sa[0]) * inv_ray_step_ + 2;
    return g <= a ? a : (g >= b ? b : static_cast<int>(g));
  }
  return static_cast<int>(std::upper_bound(sa + a, sa + b, x) - sa);
}

void FastScanner::interval(double lo, double hi, int& k0, int& k1, int& k2,
                           int& k3) const noexcept {
  // rays with angle in [lo, hi] + 2 pi j: at most two index ranges when the ray angles span
  // less than 2 pi; wider ray sets (or intervals) fall back to "all rays"
  const auto n = static_cast<int>(sa_.size());
  k0 = k1 = k2 = k3 = 0;
  if (n == 0) {
    return;
  }
  const double first = sa_.front();
  if (hi - lo >= kTwoPi || sa_.back() - first >= kTwoPi) {
    k1 = n;
    return;
  }
  // move lo into [first, first + 2 pi)
  const double shift = kTwoPi * std::floor((lo - first) * (1 / kTwoPi));
  lo -= shift;
  hi -= shift;
  k0 = first_at_least(lo, 0, n);
  k1 = first_above(hi, k0, n);
  if (hi - kTwoPi >= first) {
    k3 = first_above(hi - kTwoPi, 0, k0);
  }
}

void FastScanner::cast_edge(double px, double py, double ex, double ey, std::int32_t owner) {
  // p = a - o; the rays crossing the segment lie between the directions of a and b
  const double qx = px + ex;
  const double qy = py + ey;
  const double cpe = px * ey - py * ex;  // cross(p, e) = cross(p, q)
  int k0 = 0, k1 = 0, k2 = 0, k3 = 0;
  if (cpe == 0) {
    if (px * qx + py * qy > 0) {
      return;  // origin on the line beyond the segment: only parallel rays, which miss
    }
    k1 = static_cast<int>(sa_.size());  // origin on the segment: every ray hits it at 0
  } else {
    const double span = fast_atan2(std::abs(cpe), px * qx + py * qy);
    const double start = cpe > 0 ? fast_atan2(py, px) : fast_atan2(qy, qx);
    interval(start - heading_ - kAngleMargin, start - heading_ + span + kAngleMargin, k0, k1, k2,
             k3);
  }
  cast_rays(px, py, ex, ey, cpe, k0, k1, k2, k3, owner);
}

void FastScanner::cast_rays(double px, double py, double ex, double ey, double cpe, int k0, int k1,
                            int k2, int k3, std::int32_t owner) {
  double* best = best_.data();
  std::int32_t* own = owner_.data();
  const double* dx = dx_.data();
  const double* dy = dy_.data();
  auto run = [&](int ka, int kb) {
    for (int k = ka; k < kb; ++k) {
      // o + t d = a + s e (Cramer's rule); parallel rays give inf/NaN and fail the tests
      const double inv = 1.0 / (dx[k] * ey - dy[k] * ex);
      const double t = cpe * inv;
      const double s = (px * dy[k] - py * dx[k]) * inv;
      // non-short-circuit & keeps the loop branch-free, so that it vectorizes
      const bool ok = (t >= 0) & (s >= 0) & (s <= 1) & (t <= best[k]);  // NOLINT
      best[k] = ok ? t : best[k];
      own[k] = ok ? owner : own[k];
    }
  };
  run(k0, k1);
  run(k2, k3);
}

void FastScanner::cast_circle(double sx, double sy, double r, std::int32_t owner) {
  // s = centre - o, origin outside (cc > 0): t = cc / (proj + sqrt(proj^2 - cc)), the stable
  // root of |o + t d - c| = r
  const double d2 = sx * sx + sy * sy;
  const double cc = d2 - r * r;
  if (!(cc > 0)) {
    return;  // origin inside or on the circle: no hit (Box2D)
  }
  const double phi = fast_atan2(sy, sx) - heading_;
  const double half = fast_atan2(r, std::sqrt(cc));
  int k0 = 0, k1 = 0, k2 = 0, k3 = 0;
  interval(phi - half - kAngleMargin, phi + half + kAngleMargin, k0, k1, k2, k3);
  double* best = best_.data();
  std::int32_t* own = owner_.data();
  const double* dx = dx_.data();
  const double* dy = dy_.data();
  auto run = [&](int ka, int kb) {
    for (int k = ka; k < kb; ++k) {
      const double proj = dx[k] * sx + dy[k] * sy;
      const double disc = proj * proj - cc;
      const double t = cc / (proj + std::sqrt(std::max(disc, 0.0)));
      const bool ok = (disc >= 0) & (proj > 0) & (t <= best[k]);  // NOLINT (as in cast_edge)
      best[k] = ok ? t : best[k];
      own[k] = ok ? owner : own[k];
    }
  };
  run(k0, k1);
  run(k2, k3);
}

void FastScanner::cast_shape(int index, double ox, double oy, double max_range) {
  const Prepared& p = shapes_[static_cast<std::size_t>(index)];
  const double sx = p.cx - ox;
  const double sy = p.cy - oy;
  const double reach = max_range + p.br;
  if (!p.active || sx * sx + sy * sy > reach * reach) {
    return;
  }
  if (p.circle) {
    cast_circle(sx, sy, p.radius, index);
    return;
  }
  const double r2 = max_range * max_range;
  if (p.chain) {
    cast_chain(p, index, ox, oy, r2);
    return;
  }
  for (int k = 0; k < p.ne; ++k) {
    const Edge& e = edges_[static_cast<std::size_t>(p.e0) + static_cast<std::size_t>(k)];
    const double px = e.ax - ox;
    const double py = e.ay - oy;
    // a polygon edge can be the entry only if the origin is strictly outside it
    if (!p.two_sided && px * e.ey - py * e.ex >= 0) {
      continue;
    }
    // edges farther than max_range
    const double u = std::clamp(-(px * e.ex + py * e.ey) * e.inv_l2, 0.0, 1.0);
    const double cx = px + u * e.ex;
    const double cy = py + u * e.ey;
    if (cx * cx + cy * cy <= r2) {
      cast_edge(px, py, e.ex, e.ey, index);
    }
  }
}

void FastScanner::cast_chain(const Prepared& p, int index, double ox, double oy, double r2) {
  // one-sided chained edges: edge k ends where edge k + 1 starts, so the direction of a
  // shared vertex is computed once for two front-facing neighbours
  double next_a = 0;  // direction of the start of edge k, when edge k - 1 computed it
  bool have = false;
  for (int k = 0; k < p.ne; ++k) {
    const Edge& e = edges_[static_cast<std::size_t>(p.e0) + static_cast<std::size_t>(k)];
    const double px = e.ax - ox;
    const double py = e.ay - oy;
    const double cpe = px * e.ey - py * e.ex;
    // the entry only from the free (right) side, and not farther than max_range
    const double u = std::clamp(-(px * e.ex + py * e.ey) * e.inv_l2, 0.0, 1.0);
    const double cx = px + u * e.ex;
    const double cy = py + u * e.ey;
    if (cpe >= 0 || cx * cx + cy * cy > r2) {
      have = false;
      continue;
    }
    // the rays between the directions of b and a (counter-clockwise, less than pi)
    const double ang_b = fast_atan2(py + e.ey, px + e.ex);
    const double ang_a = have ? next_a : fast_atan2(py, px);
    double span = ang_a - ang_b;
    span += span < 0 ? kTwoPi : 0.0;
    int k0 = 0, k1 = 0, k2 = 0, k3 = 0;
    interval(ang_b - heading_ - kAngleMargin, ang_b - heading_ + span + kAngleMargin, k0, k1, k2,
             k3);
    cast_rays(px, py, e.ex, e.ey, cpe, k0, k1, k2, k3, index + k);
    next_a = ang_b;
    have = true;
  }
}

void FastScanner::cast_static(double ox, double oy, double max_range) {
  if (cells_.empty()) {
    return;  // no set_static yet
  }
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  int gx0 = 0, gy0 = 0, gx1 = 0, gy1 = 0;
  cell_range(ox - max_range, oy - max_range, ox + max_range, oy + max_range, gx0, gy0, gx1, gy1);
  const double r2 = max_range * max_range;
  for (int y = gy0; y <= gy1; ++y) {
    // cells wholly beyond max_range hold only shapes listed also in nearer cells, or none
    // within range (border cells, which also hold shapes outside the grid, are never skipped)
    const double cy0 = gy_ + y * cell_;
    const double ddy = y == 0 || y == ny_ - 1 ? 0.0 : std::max({cy0 - oy, oy - cy0 - cell_, 0.0});
    for (int x = gx0; x <= gx1; ++x) {
      const double cx0 = gx_ + x * cell_;
      const double ddx = x == 0 || x == nx_ - 1 ? 0.0 : std::max({cx0 - ox, ox - cx0 - cell_, 0.0});
      if (ddx * ddx + ddy * ddy > r2) {
        continue;
      }
      const std::size_t cell =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (const int i : cells_[cell]) {
        // a shape spans several cells: test it once
        if (stamp_[static_cast<std::size_t>(i)] != epoch_) {
          stamp_[static_cast<std::size_t>(i)] = epoch_;
          cast_shape(i, ox, oy, max_range);
        }
      }
    }
  }
}

void FastScanner::cast_robots(double ox, double oy, double max_range, int ignore_robot) {
  if (rr_.empty()) {
    return;
  }
  const double reach = max_range + r_max_;
  const int x0 = clamp_cell((ox - reach - rgx_) / rcell_, rnx_);
  const int x1 = clamp_cell((ox + reach - rgx_) / rcell_, rnx_);
  const int y0 = clamp_cell((oy - reach - rgy_) / rcell_, rny_);
  const int y1 = clamp_cell((oy + reach - rgy_) / rcell_, rny_);
  for (int y = y0; y <= y1; ++y) {
    // the cells x0..x1 of a row are contiguous in the CSR arrays
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(rnx_);
    const int a = rstart_[row + static_cast<std::size_t>(x0)];
    const int b = rstart_[row + static_cast<std::size_t>(x1) + 1];
    for (int j = a; j < b; ++j) {
      const int i = ritems_[static_cast<std::size_t>(j)];
      const auto ui = static_cast<std::size_t>(i);
      const double sx = rx_[ui] - ox;
      const double sy = ry_[ui] - oy;
      const double rch = max_range + rr_[ui];
      if (i != ignore_robot && sx * sx + sy * sy <= rch * rch) {
        cast_circle(sx, sy, rr_[ui], robot_owner(i));
      }
    }
  }
}

void FastScanner::write_out(const FastScanOut& out) const {
  const std::size_t n = best_.size();
  const std::int32_t* own = owner_.data();
  const double* best = best_.data();
  const int* ord = order_.empty() ? nullptr : order_.data();
  const double inf = kInf;
  scatter(out.range, ord, n, [&](std::size_t k) {
    return own[k] == kNoHit ? inf : best[k];
  });
  scatter(out.hit, ord, n, [&](std::size_t k) {
    if (own[k] == kNoHit) {
      return vpf::HitClass::kNone;
    }
    return own[k] >= 0 ? vpf::HitClass::kStatic : vpf::HitClass::kRobot;
  });
  scatter(out.robot_id, ord, n, [&](std::size_t k) {
    return own[k] <= -2 ? -(own[k] + 2) : std::int32_t{-1};
  });
  scatter(out.geom, ord, n, [&](std::size_t k) {
    return own[k] >= 0 ? own[k] : std::int32_t{-1};
  });
}

void FastScanner::scan(const Vec2d& origin_W, double heading, const double* angle_R, int n,
                       double max_range, int ignore_robot, const FastScanOut& out) {
  if (n <= 0) {
    return;
  }
  const auto un = static_cast<std::size_t>(n);
  bool valid = finite2(origin_W.x(), origin_W.y()) && std::isfinite(heading) &&
               std::isfinite(max_range) && max_range > 0;
  for (int k = 0; valid && k < n; ++k) {
    valid = std::isfinite(angle_R[k]);
  }
  if (!valid) {
    std::fill(out.range, out.range + n, kNaN);
    if (out.hit != nullptr) {
      std::fill(out.hit, out.hit + n, vpf::HitClass::kNone);
    }
    if (out.robot_id != nullptr) {
      std::fill(out.robot_id, out.robot_id + n, -1);
    }
    if (out.geom != nullptr) {
      std::fill(out.geom, out.geom + n, -1);
    }
    return;
  }
  set_rays(angle_R, n);
  heading_ = heading;

  // world-frame ray directions; every ray starts at "nothing within max_range"
  const double ch = std::cos(heading);
  const double sh = std::sin(heading);
  const double* __restrict uc = ucos_.data();
  const double* __restrict us = usin_.data();
  double* __restrict dx = dx_.data();
  double* __restrict dy = dy_.data();
  double* __restrict best = best_.data();
  for (std::size_t k = 0; k < un; ++k) {
    dx[k] = ch * uc[k] - sh * us[k];
    dy[k] = sh * uc[k] + ch * us[k];
    best[k] = max_range;
  }
  std::fill(owner_.begin(), owner_.end(), kNoHit);

  // one broad-phase query each for the static shapes and the robots, then the results
  cast_static(origin_W.x(), origin_W.y(), max_range);
  cast_robots(origin_W.x(), origin_W.y(), max_range, ignore_robot);
  write_out(out);
}

}  // namespace vpf::sim
