// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The drawing primitives of canvas.hpp.
#include "render/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/kinematics.hpp>

namespace vpf::sim::draw {

View make_view(const Vec2d& lo, const Vec2d& hi, double width_px, double max_height_px, double left,
               double top) {
  View v;
  v.x0 = lo.x();
  v.y0 = lo.y();
  v.x1 = std::max(hi.x(), lo.x() + 1e-3);
  v.y1 = std::max(hi.y(), lo.y() + 1e-3);
  const double w = std::max(width_px, 200.0);
  const double h = std::max(max_height_px, 150.0);
  v.s = std::min(w / (v.x1 - v.x0), h / (v.y1 - v.y0));
  v.left = left;
  v.top = top;
  return v;
}

double nice_step(double range, double count) {
  const double raw = std::max(range / std::max(count, 1.0), 1e-9);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  const double m = f < 1.5 ? 1 : (f < 3.5 ? 2 : (f < 7.5 ? 5 : 10));
  return m * p;
}

double wrap_angle(double a) {
  return vpf::wrap(a);
}

void text(Writer& w, double x, double y, std::string_view s, double size, const char* anchor,
          const char* weight, const std::string& fill, bool halo, const char* style) {
  w.text("text",
         {{"x", num(x)},
          {"y", num(y)},
          {"font-size", num(size, 1)},
          {"text-anchor", anchor},
          {"font-weight", weight},
          {"font-style", style},
          {"fill", fill},
          {"stroke", halo ? "#ffffff" : "none"},
          {"stroke-width", halo ? "3.5" : "0"},
          {"stroke-linejoin", "round"},
          {"paint-order", "stroke"}},
         s);
}

void svg_begin(Writer& w, double width, double height, std::string_view title) {
  w.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  w.open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                 {"version", "1.1"},
                 {"width", num(width, 0)},
                 {"height", num(height, 0)},
                 {"viewBox", "0 0 " + num(width, 0) + " " + num(height, 0)},
                 {"font-family", kFont}});
  w.text("title", {}, title);
  w.leaf("rect", {{"x", "0"},
                  {"y", "0"},
                  {"width", num(width, 0)},
                  {"height", num(height, 0)},
                  {"fill", "#ffffff"}});
}

Vec2d shape_center(const Shape& s) {
  if (s.kind == Shape::Kind::kPolygon || s.kind == Shape::Kind::kSegment) {
    Vec2d c(0, 0);
    for (const auto& p : s.points) {
      c += p;
    }
    return s.points.empty() ? c : Vec2d(c / static_cast<double>(s.points.size()));
  }
  return s.center;
}

Vec2d shape_size(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: {
      const double c = std::abs(std::cos(s.angle)), sn = std::abs(std::sin(s.angle));
      const double hx = s.half_extents.x(), hy = s.half_extents.y();
      return {2 * (c * hx + sn * hy), 2 * (sn * hx + c * hy)};
    }
    case Shape::Kind::kCircle:
      return {2 * s.radius * 0.75, 2 * s.radius * 0.75};
    case Shape::Kind::kPolygon:
    case Shape::Kind::kSegment: {
      Vec2d lo(kInf, kInf), hi(-kInf, -kInf);
      for (const auto& p : s.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      return s.points.empty() ? Vec2d(0, 0) : Vec2d(0.7 * (hi - lo));
    }
  }
  return {0, 0};
}

void draw_shape(Writer& w, const View& v, const Shape& s, const Style& st) {
  const std::string sw = num(st.stroke_width);
  const std::string op = num(st.opacity);
  switch (s.kind) {
    case Shape::Kind::kCircle:
      w.leaf("circle", {{"cx", num(v.px(s.center.x()))},
                        {"cy", num(v.py(s.center.y()))},
                        {"r", num(s.radius * v.s)},
                        {"fill", st.fill},
                        {"fill-opacity", op},
                        {"stroke", st.stroke},
                        {"stroke-width", sw},
                        {"stroke-dasharray", st.dash}});
      return;
    case Shape::Kind::kSegment:
      if (s.points.size() >= 2) {
        w.leaf("line", {{"x1", num(v.px(s.points[0].x()))},
                        {"y1", num(v.py(s.points[0].y()))},
                        {"x2", num(v.px(s.points[1].x()))},
                        {"y2", num(v.py(s.points[1].y()))},
                        {"stroke", st.stroke},
                        {"stroke-width", num(st.stroke_width + 2)},
                        {"stroke-linecap", "round"},
                        {"stroke-dasharray", st.dash}});
      }
      return;
    case Shape::Kind::kBox:
    case Shape::Kind::kPolygon: {
      std::vector<Vec2d> pts;
      if (s.kind == Shape::Kind::kBox) {
        const double hx = s.half_extents.x(), hy = s.half_extents.y();
        for (const auto& c : {Vec2d(-hx, -hy), Vec2d(hx, -hy), Vec2d(hx, hy), Vec2d(-hx, hy)}) {
          pts.push_back(s.center + vpf::rotate(c, s.angle));
        }
      } else {
        pts = s.points;
      }
      Path d;
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (k == 0) {
          d.move(v.px(pts[k].x()), v.py(pts[k].y()));
        } else {
          d.line(v.px(pts[k].x()), v.py(pts[k].y()));
        }
      }
      d.close();
      w.leaf("path", {{"d", d.str()},
                      {"fill", st.fill},
                      {"fill-opacity", op},
                      {"stroke", st.stroke},
                      {"stroke-width", sw},
                      {"stroke-linejoin", "round"},
                      {"stroke-dasharray", st.dash}});
      return;
    }
  }
}

void shape_label(Writer& w, const View& v, const Shape& s, const std::string& name, double max_font,
                 const char* weight, const std::string& fill, const char* style) {
  if (name.empty()) {
    return;
  }
  const Vec2d size = shape_size(s) * v.s;
  const double chars = static_cast<double>(name.size());
  const double font = std::min({max_font, 0.8 * size.y(), 0.95 * size.x() / (0.62 * chars)});
  if (font < 9) {
    return;
  }
  const Vec2d c = shape_center(s);
  text(w, v.px(c.x()), v.py(c.y()) + 0.35 * font, name, font, "middle", weight, fill, false, style);
}

void colour_bar(Writer& w, double x, double y, double h, double lo, double hi,
                const std::string& label, bool log_scale, double t_top) {
  const std::string id = "cbar";
  w.open("defs");
  w.open("linearGradient", {{"id", id}, {"x1", "0"}, {"y1", "1"}, {"x2", "0"}, {"y2", "0"}});
  for (int k = 0; k <= 10; ++k) {
    const double t = k / 10.0;
    w.leaf("stop", {{"offset", num(t, 2)}, {"stop-color", svg::hex(svg::viridis(t * t_top))}});
  }
  w.close("linearGradient");
  w.close("defs");
  w.leaf("rect", {{"x", num(x)},
                  {"y", num(y)},
                  {"width", "18"},
                  {"height", num(h)},
                  {"fill", "url(#" + id + ")"},
                  {"stroke", "#333333"},
                  {"stroke-width", "1"}});
  // ticks at round values (1-2-5 decades on a log scale), the ends when too few fall inside
  std::vector<double> ticks;
  if (log_scale) {
    for (int e = -6; e <= 6; ++e) {
      for (const double m : {1.0, 2.0, 5.0}) {
        const double t = m * std::pow(10.0, e);
        if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) {
          ticks.push_back(t);
        }
      }
    }
  } else {
    const double step = nice_step(hi - lo, 4);
    const int k0 = static_cast<int>(std::ceil(lo / step - 1e-9));
    const int k1 = static_cast<int>(std::floor(hi / step + 1e-9));
    for (int k = k0; k <= k1; ++k) {
      ticks.push_back(k * step);
    }
  }
  if (ticks.size() < 2) {
    ticks = {lo, hi};
  }
  for (const double val : ticks) {
    const double t = log_scale ? std::log(val / lo) / std::log(hi / lo) : (val - lo) / (hi - lo);
    const double yy = y + h * (1 - t);
    w.leaf("line", {{"x1", num(x + 18)},
                    {"y1", num(yy)},
                    {"x2", num(x + 23)},
                    {"y2", num(yy)},
                    {"stroke", "#333333"},
                    {"stroke-width", "1"}});
    const int dec = std::abs(val) < 0.095 ? 3 : (std::abs(val) < 10 ? 2 : 1);
    text(w, x + 27, yy + 4.5, num(val, dec), 13, "start", "normal", "#333333");
  }
  const double ly = y + h / 2;
  w.text("text",
         {{"x", num(x + 78)},
          {"y", num(ly)},
          {"font-size", "14"},
          {"text-anchor", "middle"},
          {"fill", "#333333"},
          {"transform", "rotate(-90 " + num(x + 78) + " " + num(ly) + ")"}},
         label);
}

void arrow(Writer& w, double ax, double ay, double bx, double by, double head,
           const std::string& colour, double width) {
  const double dx = bx - ax, dy = by - ay;
  const double len = std::hypot(dx, dy);
  if (len < 1e-6) {
    return;
  }
  const double ux = dx / len, uy = dy / len;
  const double hb = std::min(head, 0.6 * len);
  const double sx = bx - ux * hb, sy = by - uy * hb;
  Path shaft(2);
  shaft.move(ax, ay).line(sx, sy);
  Path tip(2);
  tip.move(bx, by)
      .line(sx - uy * 0.5 * hb, sy + ux * 0.5 * hb)
      .line(sx + uy * 0.5 * hb, sy - ux * 0.5 * hb)
      .close();
  w.leaf("path", {{"d", shaft.str()},
                  {"stroke", colour},
                  {"stroke-width", num(width)},
                  {"fill", "none"},
                  {"stroke-linecap", "round"}});
  w.leaf("path", {{"d", tip.str()}, {"fill", colour}, {"stroke", "none"}});
}

}  // namespace vpf::sim::draw
