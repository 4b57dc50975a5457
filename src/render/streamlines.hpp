// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Streamlines of superposed elementary flows (private to src/render/): evenly spaced lines
/// (Jobard and Lefer), stagnation points, dividing streamlines, the speed scale and drawing.
#include <cstddef>
#include <string>
#include <vector>

#include <vpf/sim/render.hpp>

#include "render/canvas.hpp"

namespace vpf::sim::draw {

inline constexpr double kFlowTop = 0.9;

/// Evenly spaced streamlines (after Jobard and Lefer 1997) of a superposed flow.
class Streamlines {
 public:
  Streamlines(const std::vector<FlowElement>& el, const Vec2d& lo, const Vec2d& hi, double dsep)
      : el_(el), lo_(lo), hi_(hi), dsep_(dsep), dtest_(0.4 * dsep), h_(dsep / 8) {
    for (const auto& e : el_) {
      if (e.kind != FlowElement::Kind::kUniform) {
        centers_.push_back(e.center);
      }
    }
    cell_ = dtest_;
    nx_ = std::max(1, static_cast<int>(std::ceil((hi_.x() - lo_.x()) / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil((hi_.y() - lo_.y()) / cell_)) + 1);
    grid_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), {});
    // a speed scale: the median over a coarse grid
    std::vector<double> sp;
    for (int j = 0; j <= 20; ++j) {
      for (int i = 0; i <= 20; ++i) {
        const Vec2d p = lo_ + Vec2d((hi_.x() - lo_.x()) * i / 20.0, (hi_.y() - lo_.y()) * j / 20.0);
        sp.push_back(flow_velocity(el_, p).norm());
      }
    }
    std::nth_element(sp.begin(), sp.begin() + static_cast<std::ptrdiff_t>(sp.size() / 2), sp.end());
    scale_ = std::max(sp[sp.size() / 2], 1e-9);
    r_stop_ = std::max(0.6 * dtest_, 2 * h_);
  }

  [[nodiscard]] double speed_scale() const { return scale_; }

  /// Traces a line through `seed` in both directions; returns it in flow direction.
  std::vector<Vec2d> trace(const Vec2d& seed, bool check_others) {
    const int id = next_id_++;
    std::vector<Vec2d> back = half(seed, -1, id, check_others);
    std::vector<Vec2d> fwd = half(seed, +1, id, check_others);
    std::vector<Vec2d> line(back.rbegin(), back.rend());
    line.push_back(seed);
    line.insert(line.end(), fwd.begin(), fwd.end());
    return line;
  }

  /// Forgets the points of the line traced last (rejected as too short).
  void discard_pending() {
    for (auto& c : grid_) {
      c.erase(std::remove_if(c.begin(), c.end(),
                             [](const Pt& p) {
                               return p.pending;
                             }),
              c.end());
    }
  }

  /// True when no accepted point is closer than `d` and the point is usable as a seed.
  [[nodiscard]] bool seed_ok(const Vec2d& p, double d) const {
    if (!inside(p) || near_center(p) || flow_velocity(el_, p).norm() < 1e-3 * scale_) {
      return false;
    }
    return !occupied(p, d, -1, 0, 0);
  }

  void commit_pending() {
    for (auto& c : grid_) {
      for (auto& p : c) {
        p.pending = false;
      }
    }
  }

 private:
  struct Pt {
    Vec2d p;
    int line;
    int idx;
    bool pending;
  };

  [[nodiscard]] bool inside(const Vec2d& p) const {
    return p.x() >= lo_.x() && p.x() <= hi_.x() && p.y() >= lo_.y() && p.y() <= hi_.y();
  }

  [[nodiscard]] bool near_center(const Vec2d& p) const {
    for (const auto& c : centers_) {
      if ((p - c).norm() < r_stop_) {
        return true;
      }
    }
    return false;
  }

  std::size_t cell_of(const Vec2d& p, int& ci, int& cj) const {
    ci = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / cell_)), 0, nx_ - 1);
    cj = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / cell_)), 0, ny_ - 1);
    return static_cast<std::size_t>(cj) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(ci);
  }

  void insert(const Vec2d& p, int line, int idx, bool pending = false) {
    int ci = 0, cj = 0;
    grid_[cell_of(p, ci, cj)].push_back({p, line, idx, pending});
  }

  /// A point of another line within d, or of line `self` more than `gap` indices away.
  [[nodiscard]] bool occupied(const Vec2d& p, double d, int self, int idx, int gap) const {
    int ci = 0, cj = 0;
    cell_of(p, ci, cj);
    const int reach = static_cast<int>(std::ceil(d / cell_));
    for (int j = std::max(0, cj - reach); j <= std::min(ny_ - 1, cj + reach); ++j) {
      for (int i = std::max(0, ci - reach); i <= std::min(nx_ - 1, ci + reach); ++i) {
        for (const auto& q : grid_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                                   static_cast<std::size_t>(i)]) {
          if ((q.p - p).squaredNorm() >= d * d) {
            continue;
          }
          if (q.line != self || std::abs(q.idx - idx) > gap) {
            return true;
          }
        }
      }
    }
    return false;
  }

  bool direction(const Vec2d& p, double sign, Vec2d& d) const {
    const Vec2d u = flow_velocity(el_, p);
    const double n = u.norm();
    if (!(n > 1e-3 * scale_) || !std::isfinite(n)) {
      return false;
    }
    d = sign * u / n;
    return true;
  }

  std::vector<Vec2d> half(const Vec2d& seed, double sign, int id, bool check_others) {
    std::vector<Vec2d> out;
    Vec2d p = seed;
    const int gap = static_cast<int>(std::ceil(2.5 * dsep_ / h_));
    const int max_steps =
        static_cast<int>(std::ceil(4 * ((hi_ - lo_).norm() + (hi_ - lo_).sum()) / h_));
    for (int step = 1; step <= max_steps; ++step) {
      Vec2d k1, k2, k3, k4;
      if (!direction(p, sign, k1) || !direction(p + 0.5 * h_ * k1, sign, k2) ||
          !direction(p + 0.5 * h_ * k2, sign, k3) || !direction(p + h_ * k3, sign, k4)) {
        break;
      }
      const Vec2d q = p + (h_ / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
      if (!inside(q)) {
        // end exactly on the border so lines reach the frame
        out.push_back(q.cwiseMax(lo_).cwiseMin(hi_));
        break;
      }
      if (near_center(q)) {
        break;
      }
      const int idx = static_cast<int>(sign) * step;
      if (check_others && occupied(q, dtest_, id, idx, gap)) {
        break;
      }
      if (!check_others && occupied(q, 0.5 * h_, id, idx, gap)) {
        break;  // a dividing line closing on itself
      }
      out.push_back(q);
      insert(q, id, idx, true);
      p = q;
    }
    return out;
  }

  const std::vector<FlowElement>& el_;
  Vec2d lo_, hi_;
  double dsep_, dtest_, h_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<Pt>> grid_;
  std::vector<Vec2d> centers_;
  double scale_ = 1, r_stop_ = 0.1;
  int next_id_ = 0;
};

/// Velocity gradient of the flow at p by central differences: columns d/dx and d/dy.
void jacobian(const std::vector<FlowElement>& el, const Vec2d& p, Vec2d& ux, Vec2d& uy);

/// Newton's method on u(p) = 0 from p.
Vec2d newton_stagnation(const std::vector<FlowElement>& el, Vec2d p);

/// Speeds on a regular grid over [lo, hi] and local minima of it.
struct SpeedGrid {
  static constexpr int kNx = 120, kNy = 90;
  Vec2d lo, hi;
  std::vector<double> speed;

  [[nodiscard]] Vec2d at(int i, int j) const {
    return lo + Vec2d((hi.x() - lo.x()) * i / kNx, (hi.y() - lo.y()) * j / kNy);
  }

  [[nodiscard]] double s(int i, int j) const {
    return speed[static_cast<std::size_t>(j) * (kNx + 1) + static_cast<std::size_t>(i)];
  }

  [[nodiscard]] bool local_minimum(int i, int j) const {
    const double c = s(i, j);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di != 0 || dj != 0) && s(i + di, j + dj) < c) {
          return false;
        }
      }
    }
    return true;
  }
};

/// Stagnation points (|u| = 0 away from the singular points) inside [lo, hi]: Newton from
/// every local minimum of the speed on a grid.
std::vector<Vec2d> stagnation_points(const std::vector<FlowElement>& el, const Vec2d& lo,
                                     const Vec2d& hi, double scale);

/// Dividing streamlines: from just off each stagnation point along its eigen-directions.
std::vector<std::vector<Vec2d>> dividing_streamlines(const std::vector<FlowElement>& el,
                                                     const std::vector<Vec2d>& stag,
                                                     Streamlines& sl, double spacing);

double arc_length(const std::vector<Vec2d>& line);

/// Evenly spaced streamlines: seeds beside accepted lines first (Jobard-Lefer), then a grid.
std::vector<std::vector<Vec2d>> even_streamlines(Streamlines& sl, const Vec2d& lo, const Vec2d& hi,
                                                 double spacing);

/// Colour scale of a flow picture: speeds between the 2nd and 98th percentiles of the lines.
struct SpeedScale {
  double lo = 0.1, hi = 10;
  bool log = true;

  [[nodiscard]] double t(double s) const {
    return log ? std::log(std::max(s, 1e-12) / lo) / std::log(hi / lo) : (s - lo) / (hi - lo);
  }
};

SpeedScale speed_scale(const std::vector<FlowElement>& el,
                       const std::vector<std::vector<Vec2d>>& lines);

Path polyline_px(const View& v, const std::vector<Vec2d>& l, std::size_t a, std::size_t b);

/// Streamlines in pieces of six steps coloured by speed, dividing lines bold on top.
void draw_streamlines(Writer& w, const View& v, const std::vector<FlowElement>& el,
                      const std::vector<std::vector<Vec2d>>& lines,
                      const std::vector<std::vector<Vec2d>>& dividing, const SpeedScale& scale);

/// Arrowheads every `every` metres along a line, in the flow direction.
void arrowheads(Writer& w, const View& v, const std::vector<FlowElement>& el,
                const std::vector<Vec2d>& l, double every);

}  // namespace vpf::sim::draw
