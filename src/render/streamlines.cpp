// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The streamlines of streamlines.hpp.
#include "render/streamlines.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <vpf/flows.hpp>

namespace vpf::sim::draw {

void jacobian(const std::vector<FlowElement>& el, const Vec2d& p, Vec2d& ux, Vec2d& uy) {
  const double e = 1e-6;
  ux = (flow_velocity(el, p + Vec2d(e, 0)) - flow_velocity(el, p - Vec2d(e, 0))) / (2 * e);
  uy = (flow_velocity(el, p + Vec2d(0, e)) - flow_velocity(el, p - Vec2d(0, e))) / (2 * e);
}

Vec2d newton_stagnation(const std::vector<FlowElement>& el, Vec2d p) {
  for (int it = 0; it < 30; ++it) {
    const Vec2d u = flow_velocity(el, p);
    Vec2d ux, uy;
    jacobian(el, p, ux, uy);
    const double det = ux.x() * uy.y() - uy.x() * ux.y();
    if (!(std::abs(det) > 1e-14)) {
      break;
    }
    const Vec2d dp((-u.x() * uy.y() + uy.x() * u.y()) / det,
                   (-ux.x() * u.y() + ux.y() * u.x()) / det);
    p += dp;
    if (dp.norm() < 1e-12) {
      break;
    }
  }
  return p;
}

std::vector<Vec2d> stagnation_points(const std::vector<FlowElement>& el, const Vec2d& lo,
                                     const Vec2d& hi, double scale) {
  SpeedGrid g{lo, hi, {}};
  for (int j = 0; j <= SpeedGrid::kNy; ++j) {
    for (int i = 0; i <= SpeedGrid::kNx; ++i) {
      g.speed.push_back(flow_velocity(el, g.at(i, j)).norm());
    }
  }
  std::vector<Vec2d> near;  // singular points and accepted stagnation points
  for (const auto& e : el) {
    if (e.kind != FlowElement::Kind::kUniform) {
      near.push_back(e.center);
    }
  }
  const std::size_t singular = near.size();
  for (int j = 1; j < SpeedGrid::kNy; ++j) {
    for (int i = 1; i < SpeedGrid::kNx; ++i) {
      if (!(g.s(i, j) < 0.3 * scale) || !g.local_minimum(i, j)) {
        continue;
      }
      const Vec2d p = newton_stagnation(el, g.at(i, j));
      const bool inside = p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y();
      const bool fresh = std::none_of(near.begin(), near.end(), [&](const Vec2d& q) {
        return (p - q).norm() < 0.05;
      });
      if (inside && fresh && flow_velocity(el, p).norm() < 1e-7 * std::max(scale, 1.0)) {
        near.push_back(p);
      }
    }
  }
  return {near.begin() + static_cast<std::ptrdiff_t>(singular), near.end()};
}

std::vector<std::vector<Vec2d>> dividing_streamlines(const std::vector<FlowElement>& el,
                                                     const std::vector<Vec2d>& stag,
                                                     Streamlines& sl, double spacing) {
  std::vector<std::vector<Vec2d>> out;
  for (const auto& s : stag) {
    Vec2d ux, uy;
    jacobian(el, s, ux, uy);
    // symmetric traceless Jacobian of an irrotational, solenoidal flow: [[a, b], [b, -a]]
    const double a = ux.x(), b = 0.5 * (ux.y() + uy.x());
    const double phi = 0.5 * std::atan2(b, a);
    for (int k = 0; k < 4; ++k) {
      out.push_back(sl.trace(s + 0.02 * spacing * vpf::unit(phi + 0.5 * kPi * k), false));
      sl.commit_pending();
    }
  }
  return out;
}

double arc_length(const std::vector<Vec2d>& line) {
  double len = 0;
  for (std::size_t k = 1; k < line.size(); ++k) {
    len += (line[k] - line[k - 1]).norm();
  }
  return len;
}

std::vector<std::vector<Vec2d>> even_streamlines(Streamlines& sl, const Vec2d& lo, const Vec2d& hi,
                                                 double spacing) {
  std::vector<std::vector<Vec2d>> lines;
  std::vector<Vec2d> queue;
  std::size_t qhead = 0;
  const int gx = static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing)) + 1;
  const int gy = static_cast<int>(std::ceil((hi.y() - lo.y()) / spacing)) + 1;
  int gnext = 0;
  auto next_seed = [&](Vec2d& seed) {
    while (qhead < queue.size()) {
      seed = queue[qhead++];
      if (sl.seed_ok(seed, 0.99 * spacing)) {
        return true;
      }
    }
    while (gnext < gx * gy) {
      const int i = gnext % gx, j = gnext / gx;
      ++gnext;
      seed = lo + Vec2d((i + 0.5) * (hi.x() - lo.x()) / gx, (j + 0.5) * (hi.y() - lo.y()) / gy);
      if (sl.seed_ok(seed, 0.99 * spacing)) {
        return true;
      }
    }
    return false;
  };
  Vec2d seed;
  while (next_seed(seed)) {
    auto line = sl.trace(seed, true);
    if (arc_length(line) < 0.8 * spacing) {
      sl.discard_pending();
      continue;
    }
    sl.commit_pending();
    for (std::size_t k = 0; k + 1 < line.size(); k += 4) {
      const Vec2d t = line[k + 1] - line[k];
      if (t.norm() > 1e-12) {
        const Vec2d nrm = vpf::perp(Vec2d(t / t.norm()));
        queue.push_back(line[k] + spacing * nrm);
        queue.push_back(line[k] - spacing * nrm);
      }
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

SpeedScale speed_scale(const std::vector<FlowElement>& el,
                       const std::vector<std::vector<Vec2d>>& lines) {
  std::vector<double> speeds;
  for (const auto& l : lines) {
    for (const auto& p : l) {
      const double s = flow_velocity(el, p).norm();
      if (s > 0 && std::isfinite(s)) {
        speeds.push_back(s);
      }
    }
  }
  SpeedScale sc;
  if (!speeds.empty()) {
    std::sort(speeds.begin(), speeds.end());
    sc.lo = speeds[speeds.size() / 50];
    sc.hi = speeds[speeds.size() - 1 - speeds.size() / 50];
    if (!(sc.hi > sc.lo * 1.05)) {
      sc.lo /= 1.5;
      sc.hi *= 1.5;
    }
  }
  sc.log = sc.hi > 4 * sc.lo;
  return sc;
}

Path polyline_px(const View& v, const std::vector<Vec2d>& l, std::size_t a, std::size_t b) {
  Path d(2);
  d.move(v.px(l[a].x()), v.py(l[a].y()));
  for (std::size_t k = a + 1; k <= b; ++k) {
    d.line(v.px(l[k].x()), v.py(l[k].y()));
  }
  return d;
}

void draw_streamlines(Writer& w, const View& v, const std::vector<FlowElement>& el,
                      const std::vector<std::vector<Vec2d>>& lines,
                      const std::vector<std::vector<Vec2d>>& dividing, const SpeedScale& scale) {
  w.open("g", {{"id", "streamlines"},
               {"fill", "none"},
               {"stroke-width", "1.5"},
               {"stroke-linecap", "round"},
               {"stroke-linejoin", "round"}});
  for (const auto& l : lines) {
    for (std::size_t a = 0; a + 1 < l.size(); a += 6) {
      const std::size_t b = std::min(a + 6, l.size() - 1);
      const double s = flow_velocity(el, l[(a + b) / 2]).norm();
      w.leaf("path", {{"d", polyline_px(v, l, a, b).str()},
                      {"stroke", svg::hex(svg::viridis(kFlowTop * scale.t(s)))}});
    }
  }
  w.close("g");
  w.open("g", {{"id", "dividing"},
               {"fill", "none"},
               {"stroke", "#000000"},
               {"stroke-width", "2.6"},
               {"stroke-linejoin", "round"}});
  for (const auto& l : dividing) {
    if (l.size() >= 2) {
      w.leaf("path", {{"d", polyline_px(v, l, 0, l.size() - 1).str()}});
    }
  }
  w.close("g");
}

void arrowheads(Writer& w, const View& v, const std::vector<FlowElement>& el,
                const std::vector<Vec2d>& l, double every) {
  double s = 0, next = 0.5 * every;
  for (std::size_t k = 1; k < l.size(); ++k) {
    s += (l[k] - l[k - 1]).norm();
    if (s < next) {
      continue;
    }
    next += every;
    const Vec2d u = flow_velocity(el, l[k]);
    if (!(u.norm() > 0)) {
      continue;
    }
    const double ux = u.x() / u.norm(), uy = -u.y() / u.norm();
    const double x = v.px(l[k].x()), y = v.py(l[k].y()), hs = 9;
    Path tip(2);
    tip.move(x + ux * hs * 0.6, y + uy * hs * 0.6)
        .line(x - ux * hs * 0.4 - uy * hs * 0.4, y - uy * hs * 0.4 + ux * hs * 0.4)
        .line(x - ux * hs * 0.4 + uy * hs * 0.4, y - uy * hs * 0.4 - ux * hs * 0.4)
        .close();
    w.leaf("path", {{"d", tip.str()}});
  }
}

}  // namespace vpf::sim::draw
