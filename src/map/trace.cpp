// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Contour tracing of trace.hpp: every closed boundary of the occupied cells is followed once
/// along the cell edges (start: an unvisited bottom edge of an occupied cell; each boundary has
/// one), turning left where two are possible, and only its corners are kept; then
/// Douglas-Peucker on the closed loop. Our own ~150 lines: a clipping or simplification
/// library (Clipper, Boost.Geometry) would need the same tracing first, and DP is 40 lines.
#include "map/trace.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace vpf::sim::map {

namespace {

// directions: 0 east, 1 north, 2 west, 3 south
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};

/// The occupancy with a free border of one cell, so that vertex queries need no bounds checks.
class Padded {
 public:
  Padded(const std::vector<std::uint8_t>& occ, int w, int h)
      : w2_(static_cast<std::size_t>(w) + 2), p_(w2_ * (static_cast<std::size_t>(h) + 2), 0) {
    for (int j = 0; j < h; ++j) {
      const std::size_t src = static_cast<std::size_t>(j) * static_cast<std::size_t>(w);
      for (int i = 0; i < w; ++i) {
        p_[idx(i, j)] = occ[src + static_cast<std::size_t>(i)] != 0 ? 1 : 0;
      }
    }
  }

  /// Cell (i, j), -1 <= i <= w, -1 <= j <= h.
  bool at(int i, int j) const noexcept { return p_[idx(i, j)] != 0; }

  /// Whether the boundary edge leaving vertex (x, y) in direction d exists (occupied on its
  /// left, free on its right).
  bool has(int x, int y, int d) const noexcept {
    switch (d) {
      case 0:
        return at(x, y) && !at(x, y - 1);
      case 1:
        return at(x - 1, y) && !at(x, y);
      case 2:
        return at(x - 1, y - 1) && !at(x - 1, y);
      default:
        return at(x, y - 1) && !at(x - 1, y - 1);
    }
  }

 private:
  std::size_t idx(int i, int j) const noexcept {
    return static_cast<std::size_t>(j + 1) * w2_ + static_cast<std::size_t>(i + 1);
  }

  std::size_t w2_;
  std::vector<std::uint8_t> p_;
};

double point_line_distance(const Vec2d& p, const Vec2d& a, const Vec2d& b) noexcept {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0) {
    return (p - a).norm();
  }
  const double t = std::fmax(0.0, std::fmin(1.0, (p - a).dot(ab) / len2));
  return (p - (a + t * ab)).norm();
}

// Douglas-Peucker on pts[a..b] (indices modulo n), marking the kept vertices
void douglas_peucker(const LatticeLoop& pts, std::size_t a, std::size_t b, double tol,
                     std::vector<std::uint8_t>& keep) {
  const std::size_t n = pts.size();
  std::vector<std::pair<std::size_t, std::size_t>> stack{{a, b}};
  while (!stack.empty()) {
    const auto [s, e] = stack.back();
    stack.pop_back();
    double worst = -1;
    std::size_t at = s;
    for (std::size_t k = s + 1; k < e; ++k) {
      const double d = point_line_distance(pts[k % n], pts[s % n], pts[e % n]);
      if (d > worst) {
        worst = d;
        at = k;
      }
    }
    if (worst > tol) {
      keep[at % n] = 1;
      stack.emplace_back(s, at);
      stack.emplace_back(at, e);
    }
  }
}

LatticeLoop simplify(const LatticeLoop& loop, double tol) {
  const std::size_t n = loop.size();
  if (tol <= 0 || n <= 4) {
    return loop;
  }
  // anchors: vertex 0 and the vertex farthest from it
  std::size_t far = 0;
  double best = -1;
  for (std::size_t k = 1; k < n; ++k) {
    const double d = (loop[k] - loop[0]).squaredNorm();
    if (d > best) {
      best = d;
      far = k;
    }
  }
  std::vector<std::uint8_t> keep(n, 0);
  keep[0] = keep[far] = 1;
  douglas_peucker(loop, 0, far, tol, keep);
  douglas_peucker(loop, far, n, tol, keep);
  LatticeLoop out;
  for (std::size_t k = 0; k < n; ++k) {
    if (keep[k] != 0) {
      out.push_back(loop[k]);
    }
  }
  return out.size() >= 3 ? out : loop;
}

}  // namespace

std::vector<std::uint8_t> classify(const GrayImage& img, const MapSpec& spec) {
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  std::vector<std::uint8_t> out(w * h, 0);
  const std::uint8_t unknown = spec.unknown_occupied ? 1 : 0;
  // one decision per grey level; `between`: neither free nor occupied (scale mode)
  std::uint8_t table[256];
  bool between[256];
  for (int c = 0; c < 256; ++c) {
    const int v = spec.negate ? 255 - c : c;
    std::uint8_t cls = unknown;
    between[c] = false;
    if (spec.mode == MapSpec::Mode::kRaw) {
      if (v <= 100) {
        const double p = v / 100.0;
        cls = p > spec.occupied_thresh ? 1 : p < spec.free_thresh ? 0 : unknown;
      }
    } else {
      const double p = (255 - v) / 255.0;
      if (p > spec.occupied_thresh) {
        cls = 1;
      } else if (p < spec.free_thresh) {
        cls = 0;
      } else if (spec.mode == MapSpec::Mode::kScale) {
        cls = 1;
        between[c] = true;
      }
    }
    table[c] = cls;
  }
  const bool alpha = !img.alpha.empty() && spec.mode == MapSpec::Mode::kScale;
  for (std::size_t row = 0; row < h; ++row) {
    const std::size_t src = row * w, dst = (h - 1 - row) * w;  // image row 0 is the top
    for (std::size_t i = 0; i < w; ++i) {
      const std::uint8_t c = img.pixels[src + i];
      // scale mode: a transparent in-between pixel is unknown
      out[dst + i] = alpha && between[c] && img.alpha[src + i] == 0 ? unknown : table[c];
    }
  }
  return out;
}

std::vector<LatticeLoop> trace_cells(const std::vector<std::uint8_t>& occ, int w, int h,
                                     double tol_cells) {
  if (w <= 0 || h <= 0 || occ.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    throw std::invalid_argument("trace_cells: occupancy of the wrong size");
  }
  const Padded p(occ, w, h);
  const std::size_t vw = static_cast<std::size_t>(w) + 1;
  std::vector<std::uint8_t> east_done(vw * (static_cast<std::size_t>(h) + 1), 0);
  std::vector<LatticeLoop> loops;
  LatticeLoop loop;
  for (int j = 0; j <= h; ++j) {
    for (int i = 0; i < w; ++i) {
      const std::size_t start = static_cast<std::size_t>(j) * vw + static_cast<std::size_t>(i);
      if (east_done[start] != 0 || !p.at(i, j) || p.at(i, j - 1)) {
        continue;
      }
      // follow the boundary from the bottom edge of cell (i, j), heading east
      loop.clear();
      int x = i, y = j, d = 0;
      for (;;) {
        if (d == 0) {
          east_done[static_cast<std::size_t>(y) * vw + static_cast<std::size_t>(x)] = 1;
        }
        x += kDx[d];
        y += kDy[d];
        const int left = (d + 1) & 3, right = (d + 3) & 3;
        const int nd = p.has(x, y, left) ? left : p.has(x, y, d) ? d : right;
        if (nd != d) {
          loop.emplace_back(x, y);
        }
        d = nd;
        if (x == i && y == j && d == 0) {
          break;
        }
      }
      loops.push_back(simplify(loop, tol_cells));
    }
  }
  return loops;
}

std::shared_ptr<MapData> build_grid_map(const GrayImage& img, const MapSpec& spec,
                                        const Vec2d& world_min, const Vec2d& world_max) {
  auto m = std::make_shared<MapData>();
  m->width = img.width;
  m->height = img.height;
  m->resolution = spec.resolution;
  m->origin = spec.origin;
  m->occupied = classify(img, spec);
  const auto w = static_cast<std::size_t>(img.width);
  const auto h = static_cast<std::size_t>(img.height);
  const double c = std::cos(spec.origin.theta), s = std::sin(spec.origin.theta);
  const auto to_world = [&](double u, double v) {
    const double x = u * spec.resolution, y = v * spec.resolution;
    return Vec2d(spec.origin.x + c * x - s * y, spec.origin.y + s * x + c * y);
  };
  // cells whose centre is outside the world are ignored
  for (std::size_t j = 0; j < h; ++j) {
    for (std::size_t i = 0; i < w; ++i) {
      std::uint8_t& o = m->occupied[j * w + i];
      if (o == 0) {
        continue;
      }
      const Vec2d q = to_world(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5);
      if (q.x() < world_min.x() || q.x() > world_max.x() || q.y() < world_min.y() ||
          q.y() > world_max.y()) {
        o = 0;
      }
    }
  }
  if (spec.draw_image) {
    m->gray.resize(w * h);
    for (std::size_t row = 0; row < h; ++row) {
      for (std::size_t i = 0; i < w; ++i) {
        m->gray[(h - 1 - row) * w + i] = img.pixels[row * w + i];
      }
    }
  }
  const std::vector<LatticeLoop> loops =
      trace_cells(m->occupied, img.width, img.height, spec.tolerance / spec.resolution);
  m->loops.reserve(loops.size());
  for (const LatticeLoop& l : loops) {
    std::vector<Vec2d> out;
    out.reserve(l.size());
    for (const Vec2d& q : l) {
      out.push_back(to_world(q.x(), q.y()));
    }
    m->loops.push_back(std::move(out));
  }
  return m;
}

}  // namespace vpf::sim::map
