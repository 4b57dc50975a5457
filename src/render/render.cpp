// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include <vpf/controller.hpp>
#include <vpf/flows.hpp>
#include <vpf/sim/render.hpp>

#include "render/svg.hpp"
#include "run/mission.hpp"
#include "world/world.hpp"

namespace vpf::sim {

namespace {

using svg::num;
using svg::Path;
using svg::Writer;

constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kFont = "DejaVu Sans, Helvetica, Arial, sans-serif";

// ---- layout -------------------------------------------------------------------------------

/// World box mapped to pixels (y up in the world, down in SVG).
struct View {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  ///< world box [m]
  double s = 1;                           ///< px per m
  double left = 0, top = 0;               ///< px position of the world box's top-left corner

  [[nodiscard]] double px(double x) const { return left + (x - x0) * s; }

  [[nodiscard]] double py(double y) const { return top + (y1 - y) * s; }

  [[nodiscard]] double width() const { return (x1 - x0) * s; }

  [[nodiscard]] double height() const { return (y1 - y0) * s; }
};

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

/// 1, 2 or 5 times a power of ten, close to range/count.
double nice_step(double range, double count) {
  const double raw = std::max(range / std::max(count, 1.0), 1e-9);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  const double m = f < 1.5 ? 1 : (f < 3.5 ? 2 : (f < 7.5 ? 5 : 10));
  return m * p;
}

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a) {
  return vpf::wrap(a);
}

/// Text with optional white halo (paint-order keeps the glyphs crisp on top of lines).
void text(Writer& w, double x, double y, std::string_view s, double size,
          const char* anchor = "start", const char* weight = "normal",
          const std::string& fill = "#222222", bool halo = false, const char* style = "normal") {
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

// ---- shapes -------------------------------------------------------------------------------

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

/// Axis-aligned size of a shape [m] (for fitting its label).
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

struct Style {
  const char* fill = "#bdbdbd";
  const char* stroke = "#555555";
  double stroke_width = 1.2;
  const char* dash = "none";
  double opacity = 1;
};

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

/// A name inside its shape when it fits (font between 9 and `max_font` px), else nothing.
void shape_label(Writer& w, const View& v, const Shape& s, const std::string& name, double max_font,
                 const char* weight, const std::string& fill, const char* style = "normal") {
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

// ---- the world ----------------------------------------------------------------------------

constexpr Style kObstacleStyle{"#bdbdbd", "#4d4d4d", 1.2, "none", 1};
constexpr Style kStationStyle{"#f3e1b6", "#8c6d1f", 1.6, "none", 1};
constexpr Style kClutterStyle{"#cfcfcf", "#6e6e6e", 1.0, "none", 1};
constexpr Style kEventStyle{"#bdbdbd", "#4d4d4d", 1.4, "6 4", 0.35};
constexpr const char* kStationText = "#5a4510";

void draw_frame(Writer& w, const View& v, const Scenario& sc) {
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(v.top)},
                  {"width", num(v.width())},
                  {"height", num(v.height())},
                  {"fill", "#ffffff"},
                  {"stroke", sc.boundary_walls ? "#333333" : "#999999"},
                  {"stroke-width", sc.boundary_walls ? "4" : "1"},
                  {"stroke-dasharray", sc.boundary_walls ? "none" : "4 3"}});
}

/// Metre grid, tick labels and axis names around the map.
void draw_axes(Writer& w, const View& v) {
  const double step = nice_step(std::max(v.x1 - v.x0, v.y1 - v.y0), 10);
  Path grid(2);
  std::vector<std::pair<double, double>> xt, yt;
  const int ix0 = static_cast<int>(std::ceil(v.x0 / step - 1e-9));
  const int ix1 = static_cast<int>(std::floor(v.x1 / step + 1e-9));
  for (int i = ix0; i <= ix1; ++i) {
    const double x = i * step;
    grid.move(v.px(x), v.py(v.y0)).line(v.px(x), v.py(v.y1));
    xt.emplace_back(x, v.px(x));
  }
  const int iy0 = static_cast<int>(std::ceil(v.y0 / step - 1e-9));
  const int iy1 = static_cast<int>(std::floor(v.y1 / step + 1e-9));
  for (int j = iy0; j <= iy1; ++j) {
    const double y = j * step;
    grid.move(v.px(v.x0), v.py(y)).line(v.px(v.x1), v.py(y));
    yt.emplace_back(y, v.py(y));
  }
  w.leaf("path",
         {{"d", grid.str()}, {"stroke", "#e8e8e8"}, {"stroke-width", "1"}, {"fill", "none"}});
  const int dec = step < 1 ? (step < 0.1 ? 2 : 1) : 0;
  Path ticks(2);
  for (const auto& [x, p] : xt) {
    ticks.move(p, v.py(v.y0)).line(p, v.py(v.y0) + 5);
    text(w, p, v.py(v.y0) + 20, num(x, dec), 13, "middle", "normal", "#444444");
  }
  for (const auto& [y, p] : yt) {
    ticks.move(v.px(v.x0), p).line(v.px(v.x0) - 5, p);
    text(w, v.px(v.x0) - 8, p + 4.5, num(y, dec), 13, "end", "normal", "#444444");
  }
  w.leaf("path",
         {{"d", ticks.str()}, {"stroke", "#444444"}, {"stroke-width", "1"}, {"fill", "none"}});
  text(w, v.px(v.x1), v.py(v.y0) + 38, "x [m]", 14, "end", "normal", "#444444");
  const double ly = v.py(v.y1) + 4;
  w.text("text",
         {{"x", num(v.left - 44)},
          {"y", num(ly)},
          {"font-size", "14"},
          {"text-anchor", "end"},
          {"fill", "#444444"},
          {"transform", "rotate(-90 " + num(v.left - 44) + " " + num(ly) + ")"}},
         "y [m]");
}

/// A scale bar of a round length below the map, left-aligned.
void draw_scale_bar(Writer& w, const View& v, double y_px) {
  const double len = nice_step(v.x1 - v.x0, 6);
  const double x = v.left, bar_px = len * v.s;
  Path bar(2);
  bar.move(x, y_px - 5)
      .line(x, y_px + 5)
      .move(x, y_px)
      .line(x + bar_px, y_px)
      .move(x + bar_px, y_px - 5)
      .line(x + bar_px, y_px + 5);
  w.leaf("path",
         {{"d", bar.str()}, {"stroke", "#000000"}, {"stroke-width", "2.5"}, {"fill", "none"}});
  w.leaf("rect", {{"x", num(x)},
                  {"y", num(y_px - 3)},
                  {"width", num(bar_px / 2)},
                  {"height", "6"},
                  {"fill", "#000000"}});
  const int dec = len < 1 ? (len < 0.1 ? 2 : 1) : 0;
  text(w, x + bar_px + 8, y_px + 5, num(len, dec) + " m", 15, "start", "bold", "#000000");
}

void draw_delivery_points(Writer& w, const View& v, const Station& st) {
  const double a = std::clamp(0.12 * v.s, 3.0, 6.0);
  for (const auto& p : st.delivery_points) {
    const double x = v.px(p.x()), y = v.py(p.y());
    Path d(2);
    d.move(x, y - a).line(x + a, y).line(x, y + a).line(x - a, y).close();
    w.leaf(
        "path",
        {{"d", d.str()}, {"fill", "#ffffff"}, {"stroke", kStationText}, {"stroke-width", "1.4"}});
  }
}

/// A named shape of the world as it is drawn.
struct Drawn {
  std::string name;
  Shape shape;
  enum class Kind : std::uint8_t { kObstacle, kStation, kClutter, kEvent } kind = Kind::kObstacle;
  std::string label;  ///< text inside (default: name)
  const Station* station = nullptr;
};

void draw_world(Writer& w, const View& v, const std::vector<Drawn>& items) {
  for (const auto& it : items) {
    const Style& st = it.kind == Drawn::Kind::kStation   ? kStationStyle
                      : it.kind == Drawn::Kind::kClutter ? kClutterStyle
                      : it.kind == Drawn::Kind::kEvent   ? kEventStyle
                                                         : kObstacleStyle;
    draw_shape(w, v, it.shape, st);
  }
  for (const auto& it : items) {
    if (it.station != nullptr) {
      draw_delivery_points(w, v, *it.station);
    }
    if (it.kind == Drawn::Kind::kClutter) {
      continue;
    }
    const bool station = it.kind == Drawn::Kind::kStation;
    shape_label(w, v, it.shape, it.label.empty() ? it.name : it.label, station ? 17 : 14,
                station ? "bold" : "normal", station ? kStationText : "#333333",
                station ? "normal" : "italic");
  }
}

std::string seconds(double t) {
  return num(t, t < 10 ? 1 : 0) + " s";
}

/// The initial world of a seed plus world events as dashed outlines with their times.
std::vector<Drawn> initial_world(const Scenario& sc, const std::vector<Obstacle>& clutter) {
  std::vector<Drawn> out;
  std::map<std::string, std::string> notes;
  for (const auto& ev : sc.events) {
    std::string& n = notes[ev.obstacle];
    const char* what = ev.kind == WorldEvent::Kind::kAppear ? "appears"
                       : ev.kind == WorldEvent::Kind::kMove ? "moves"
                                                            : "removed";
    n += (n.empty() ? "" : ", ") + std::string(what) + " " + seconds(ev.time_s);
  }
  auto label_of = [&](const std::string& name) {
    const auto it = notes.find(name);
    return it == notes.end() ? name : name + " (" + it->second + ")";
  };
  for (const auto& o : sc.obstacles) {
    out.push_back({o.name, o.shape, Drawn::Kind::kObstacle, label_of(o.name), nullptr});
  }
  for (const auto& c : clutter) {
    out.push_back({c.name, c.shape, Drawn::Kind::kClutter, "", nullptr});
  }
  for (const auto& s : sc.stations) {
    out.push_back({s.name, s.shape, Drawn::Kind::kStation, label_of(s.name), &s});
  }
  // where events put obstacles (appear: its shape; move: the moved shape)
  std::map<std::string, Shape> current;
  for (const auto& o : sc.obstacles) {
    current[o.name] = o.shape;
  }
  for (const auto& s : sc.stations) {
    current[s.name] = s.shape;
  }
  for (const auto& ev : sc.events) {
    if (ev.kind == WorldEvent::Kind::kAppear) {
      current[ev.obstacle] = ev.shape;
      out.push_back({ev.obstacle, ev.shape, Drawn::Kind::kEvent, label_of(ev.obstacle), nullptr});
    } else if (ev.kind == WorldEvent::Kind::kMove) {
      const auto it = current.find(ev.obstacle);
      if (it != current.end()) {
        it->second = World::moved(it->second, ev.to);
        out.push_back({ev.obstacle, it->second, Drawn::Kind::kEvent,
                       ev.obstacle + " at " + seconds(ev.time_s), nullptr});
      }
    }
  }
  return out;
}

/// Procedural clutter of this seed exactly as run_seed draws it (empty when disabled).
std::vector<Obstacle> seed_clutter(const Scenario& sc, std::uint64_t seed) {
  if (!sc.clutter.enabled) {
    return {};
  }
  return generate_clutter(sc, randomized_starts(sc, seed), seed);
}

// ---- robots ---------------------------------------------------------------------------------

/// Index of the robot named `name`, -1 if none.
int robot_index(const Scenario& sc, const std::string& name) {
  for (std::size_t j = 0; j < sc.robots.size(); ++j) {
    if (sc.robots[j].name == name) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

/// Samples of each robot, sorted by time (stable).
std::vector<std::vector<const TrajectorySample*>> by_robot(
    const Scenario& sc, const std::vector<TrajectorySample>& samples) {
  std::vector<std::vector<const TrajectorySample*>> out(sc.robots.size());
  for (const auto& s : samples) {
    if (s.robot >= 0 && static_cast<std::size_t>(s.robot) < out.size() && std::isfinite(s.x_m) &&
        std::isfinite(s.y_m) && std::isfinite(s.time_s)) {
      out[static_cast<std::size_t>(s.robot)].push_back(&s);
    }
  }
  for (auto& v : out) {
    std::stable_sort(v.begin(), v.end(), [](const TrajectorySample* a, const TrajectorySample* b) {
      return a->time_s < b->time_s;
    });
  }
  return out;
}

/// The last sample at or before t (the first one before the robot's first sample).
const TrajectorySample* at_time(const std::vector<const TrajectorySample*>& v, double t) {
  if (v.empty()) {
    return nullptr;
  }
  auto it = std::upper_bound(v.begin(), v.end(), t + 1e-9, [](double x, const TrajectorySample* s) {
    return x < s->time_s;
  });
  return it == v.begin() ? v.front() : *(it - 1);
}

const RobotResult* result_of(const std::vector<RobotResult>& robots, int i) {
  for (const auto& r : robots) {
    if (r.robot == i) {
      return &r;
    }
  }
  return nullptr;
}

double end_time(const std::vector<std::vector<const TrajectorySample*>>& by) {
  double t = 0;
  for (const auto& v : by) {
    if (!v.empty()) {
      t = std::max(t, v.back()->time_s);
    }
  }
  return t;
}

std::string robot_colour(std::size_t i) {
  return svg::palette(static_cast<int>(i));
}

/// Disc of radius r with a heading tick.
void footprint(Writer& w, const View& v, double x, double y, double theta, double r,
               const std::string& colour, double fill_opacity, double stroke_width) {
  const double cx = v.px(x), cy = v.py(y), rp = r * v.s;
  w.leaf("circle", {{"cx", num(cx)},
                    {"cy", num(cy)},
                    {"r", num(rp)},
                    {"fill", colour},
                    {"fill-opacity", num(fill_opacity)},
                    {"stroke", colour},
                    {"stroke-width", num(stroke_width)}});
  w.leaf("line", {{"x1", num(cx)},
                  {"y1", num(cy)},
                  {"x2", num(cx + rp * std::cos(theta))},
                  {"y2", num(cy - rp * std::sin(theta))},
                  {"stroke", colour},
                  {"stroke-width", num(stroke_width + 0.4)},
                  {"stroke-linecap", "round"}});
}

void pallet(Writer& w, const View& v, double x, double y, double side_m, double stroke) {
  const double a = std::max(side_m * v.s, 4.0);
  w.leaf("rect", {{"x", num(v.px(x) - a / 2)},
                  {"y", num(v.py(y) - a / 2)},
                  {"width", num(a)},
                  {"height", num(a)},
                  {"fill", "#a0522d"},
                  {"stroke", "#4a2208"},
                  {"stroke-width", num(stroke)}});
}

void goal_marker(Writer& w, double x, double y, const std::string& colour) {
  Path d(2);
  d.move(x - 7, y - 7).line(x + 7, y + 7).move(x - 7, y + 7).line(x + 7, y - 7);
  w.leaf("path", {{"d", d.str()},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "6"},
                  {"stroke-linecap", "round"},
                  {"fill", "none"}});
  w.leaf("path", {{"d", d.str()},
                  {"stroke", colour},
                  {"stroke-width", "3"},
                  {"stroke-linecap", "round"},
                  {"fill", "none"}});
}

void collision_marker(Writer& w, double x, double y, double size) {
  Path d(2);
  for (int k = 0; k < 16; ++k) {
    const double a = kPi * static_cast<double>(k) / 8.0;
    const double r = (k % 2 == 0) ? size : 0.45 * size;
    const double px = x + r * std::cos(a), py = y + r * std::sin(a);
    if (k == 0) {
      d.move(px, py);
    } else {
      d.line(px, py);
    }
  }
  d.close();
  w.leaf("path", {{"d", d.str()},
                  {"fill", "#e41a1c"},
                  {"stroke", "#000000"},
                  {"stroke-width", "1.2"},
                  {"stroke-linejoin", "round"}});
}

constexpr const char* kCirculationColour = "#f0e442";

/// Polyline through the samples [a, b), decimated to steps of at least min_px.
Path polyline(const View& v, const std::vector<const TrajectorySample*>& s, std::size_t a,
              std::size_t b, double min_px) {
  Path d(2);
  double lx = 0, ly = 0;
  for (std::size_t k = a; k < b; ++k) {
    const double x = v.px(s[k]->x_m), y = v.py(s[k]->y_m);
    if (k == a) {
      d.move(x, y);
    } else if (k + 1 == b || std::hypot(x - lx, y - ly) >= min_px) {
      d.line(x, y);
    } else {
      continue;
    }
    lx = x;
    ly = y;
  }
  return d;
}

/// Outcome text of a seed for the title.
std::string seed_outcome(const RenderOptions& o, const std::vector<RobotResult>& robots) {
  if (!o.outcome.empty()) {
    return o.outcome;
  }
  if (robots.empty()) {
    return "";
  }
  std::map<std::string, int> count;
  for (const auto& r : robots) {
    ++count[r.outcome];
  }
  if (count.size() == 1 && count.begin()->first == "success") {
    return "success";
  }
  std::string s;
  for (const auto& [k, n] : count) {
    if (k != "success") {
      s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + k;
    }
  }
  return "failure (" + s + ")";
}

/// What the renderer knows about a robot for labels.
std::string robot_task(const Scenario& sc, std::size_t i) {
  const RobotSpec& r = sc.robots[i];
  if (r.role == RobotSpec::Role::kFollower) {
    return "follows " + r.leader;
  }
  if (!r.has_goal) {
    return "no goal";
  }
  return r.station.empty() ? "to (" + num(r.goal.x(), 2) + ", " + num(r.goal.y(), 2) + ")"
                           : "to " + r.station;
}

// ---- the legend ---------------------------------------------------------------------------

struct LegendCtx {
  Writer& w;
  double x = 0;
  double y = 0;
  bool started = false;
};

void legend_heading(LegendCtx& c, std::string_view s) {
  c.y += c.y > 0 && c.started ? 30 : 8;
  c.started = true;
  text(c.w, c.x, c.y, s, 16, "start", "bold", "#000000");
  c.y += 10;
}

/// One entry per robot: colour, name, role, task, outcome and metrics.
void legend_robot(LegendCtx& c, const Scenario& sc, const std::vector<RobotResult>& robots,
                  std::size_t i) {
  Writer& w = c.w;
  const std::string col = robot_colour(i);
  c.y += 20;
  w.leaf("line", {{"x1", num(c.x)},
                  {"y1", num(c.y - 5)},
                  {"x2", num(c.x + 28)},
                  {"y2", num(c.y - 5)},
                  {"stroke", col},
                  {"stroke-width", "3"}});
  w.leaf("circle", {{"cx", num(c.x + 14)}, {"cy", num(c.y - 5)}, {"r", "4.5"}, {"fill", col}});
  const RobotSpec& r = sc.robots[i];
  text(w, c.x + 36, c.y, r.name + " · " + to_string(r.role) + " · " + robot_task(sc, i), 15,
       "start", "bold", col);
  c.y += 4;
  const RobotResult* res = result_of(robots, static_cast<int>(i));
  if (res == nullptr) {
    return;
  }
  c.y += 14;
  const bool ok = res->outcome == "success";
  const double clear = std::min(res->min_clearance_static_m, res->min_clearance_robot_m);
  text(w, c.x + 36, c.y,
       res->outcome + " at " + seconds(res->time_s) + " · path " + num(res->path_length_m, 1) +
           " m · min clear " + num(clear, 2) + " m",
       13, "start", ok ? "normal" : "bold", ok ? "#333333" : "#b00000");
  std::vector<std::string> extra;
  if (res->pallets_delivered > 0) {
    extra.push_back(std::to_string(res->pallets_delivered) + " pallet(s) delivered");
  }
  if (res->circulation_episodes > 0) {
    extra.push_back(std::to_string(res->circulation_episodes) + " circulation episode(s)");
  }
  if (res->collisions > 0) {
    extra.push_back(std::to_string(res->collisions) + " collision(s)");
  }
  if (!extra.empty()) {
    std::string line = extra[0];
    for (std::size_t k = 1; k < extra.size(); ++k) {
      line += " · ";
      line += extra[k];
    }
    c.y += 17;
    text(w, c.x + 36, c.y, line, 13, "start", "normal", "#333333");
  }
}

/// Outcome counts instead of one entry per robot (large scenarios).
void legend_counts(LegendCtx& c, const Scenario& sc, const std::vector<RobotResult>& robots) {
  legend_heading(c, std::to_string(sc.robots.size()) + " robots");
  std::map<std::string, int> count;
  for (const auto& r : robots) {
    ++count[r.outcome];
  }
  for (const auto& [k, m] : count) {
    c.y += 19;
    text(c.w, c.x, c.y, std::to_string(m) + " " + k, 14, "start", "normal",
         k == "success" ? "#333333" : "#b00000");
  }
  c.y += 4;
}

void draw_legend(Writer& w, double x, double y, const Scenario& sc,
                 const std::vector<RobotResult>& robots, double footprint_s,
                 const std::vector<double>& snap_times, bool any_followers, bool any_pallets,
                 double& bottom) {
  LegendCtx c{w, x, y};
  if (sc.robots.size() <= 12) {
    legend_heading(c, "Robots");
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      legend_robot(c, sc, robots, i);
    }
  } else {
    legend_counts(c, sc, robots);
  }

  legend_heading(c, "Symbols");
  const double r = 9;
  auto row = [&](std::string_view label) {
    text(w, c.x + 36, c.y + 5, label, 14, "start", "normal", "#222222");
    c.y += 24;
  };
  c.y += 14;
  // footprint
  const double fx = c.x + 14;
  w.leaf("circle", {{"cx", num(fx)},
                    {"cy", num(c.y)},
                    {"r", num(r)},
                    {"fill", "#555555"},
                    {"fill-opacity", "0.12"},
                    {"stroke", "#555555"},
                    {"stroke-width", "1.2"}});
  w.leaf("line", {{"x1", num(fx)},
                  {"y1", num(c.y)},
                  {"x2", num(fx + r)},
                  {"y2", num(c.y)},
                  {"stroke", "#555555"},
                  {"stroke-width", "1.6"}});
  row(footprint_s > 0 ? "footprint and heading, every " + seconds(footprint_s)
                      : "footprint and heading");
  w.leaf("circle", {{"cx", num(fx)},
                    {"cy", num(c.y)},
                    {"r", num(r)},
                    {"fill", "#555555"},
                    {"fill-opacity", "0.12"},
                    {"stroke", "#555555"},
                    {"stroke-width", "3"}});
  row("start (name above)");
  w.leaf("circle", {{"cx", num(fx)},
                    {"cy", num(c.y)},
                    {"r", num(r)},
                    {"fill", "#555555"},
                    {"stroke", "#000000"},
                    {"stroke-width", "1"}});
  w.leaf("line", {{"x1", num(fx)},
                  {"y1", num(c.y)},
                  {"x2", num(fx + r)},
                  {"y2", num(c.y)},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "2"}});
  row("end of the run");
  goal_marker(w, fx, c.y, "#555555");
  row("goal");
  if (any_followers) {
    w.leaf("line", {{"x1", num(c.x)},
                    {"y1", num(c.y)},
                    {"x2", num(c.x + 28)},
                    {"y2", num(c.y)},
                    {"stroke", "#333333"},
                    {"stroke-width", "1.6"},
                    {"stroke-dasharray", "5 3"}});
    std::string at;
    for (const double t : snap_times) {
      at += (at.empty() ? "" : ", ") + seconds(t);
    }
    row(at.empty() ? "leader-follower link" : "leader-follower link at " + at);
  }
  w.leaf("line", {{"x1", num(c.x)},
                  {"y1", num(c.y)},
                  {"x2", num(c.x + 28)},
                  {"y2", num(c.y)},
                  {"stroke", kCirculationColour},
                  {"stroke-width", "9"},
                  {"stroke-linecap", "round"}});
  w.leaf("line", {{"x1", num(c.x)},
                  {"y1", num(c.y)},
                  {"x2", num(c.x + 28)},
                  {"y2", num(c.y)},
                  {"stroke", "#555555"},
                  {"stroke-width", "2.2"}});
  row("circulation (trap escape)");
  collision_marker(w, fx, c.y, 9);
  row("collision (clearance < 0)");
  if (any_pallets) {
    w.leaf("rect", {{"x", num(fx - 5)},
                    {"y", num(c.y - 5)},
                    {"width", "10"},
                    {"height", "10"},
                    {"fill", "#a0522d"},
                    {"stroke", "#4a2208"},
                    {"stroke-width", "1"}});
    row("pallet (on a loaded robot; bold: delivered)");
  }
  // a 28 x 16 swatch of a static shape's style, beside its legend row
  const auto swatch = [&](const char* fill, const char* stroke, const char* width) {
    w.leaf("rect", {{"x", num(c.x)},
                    {"y", num(c.y - 8)},
                    {"width", "28"},
                    {"height", "16"},
                    {"fill", fill},
                    {"stroke", stroke},
                    {"stroke-width", width}});
  };
  swatch(kStationStyle.fill, kStationStyle.stroke, "1.6");
  row("assembly station");
  {
    const double a = 5, x0 = fx, y0 = c.y;
    Path d(2);
    d.move(x0, y0 - a).line(x0 + a, y0).line(x0, y0 + a).line(x0 - a, y0).close();
    w.leaf(
        "path",
        {{"d", d.str()}, {"fill", "#ffffff"}, {"stroke", kStationText}, {"stroke-width", "1.4"}});
    row("delivery point");
  }
  swatch(kObstacleStyle.fill, kObstacleStyle.stroke, "1.2");
  row("obstacle");
  if (!sc.events.empty()) {
    w.leaf("rect", {{"x", num(c.x)},
                    {"y", num(c.y - 8)},
                    {"width", "28"},
                    {"height", "16"},
                    {"fill", kEventStyle.fill},
                    {"fill-opacity", "0.35"},
                    {"stroke", kEventStyle.stroke},
                    {"stroke-width", "1.4"},
                    {"stroke-dasharray", "6 4"}});
    row("obstacle of a world event");
  }
  bottom = c.y;
}

/// Layout of a run figure: margins around the map and the legend to its right.
struct Layout {
  View view;
  double width = 0, height = 0;
  double legend_x = 0;
};

constexpr double kLeft = 70, kTop = 92, kBottom = 88, kLegendW = 430;

Layout run_layout(const Scenario& sc, double map_w, double max_h, bool legend) {
  Layout l;
  l.view = make_view(sc.world_min, sc.world_max, map_w, max_h, kLeft, kTop);
  l.legend_x = kLeft + l.view.width() + 36;
  l.width = std::max(l.legend_x + (legend ? kLegendW : 0.0), kLeft + 560.0);
  l.height = kTop + l.view.height() + kBottom;
  return l;
}

void title_block(Writer& w, double x, std::string_view title, std::string_view sub1,
                 std::string_view sub2) {
  text(w, x, 30, title, 22, "start", "bold", "#000000");
  if (!sub1.empty()) {
    text(w, x, 54, sub1, 15, "start", "normal", "#333333");
  }
  if (!sub2.empty()) {
    text(w, x, 75, sub2, 14, "start", "normal", "#555555");
  }
}

std::string run_title(const Scenario& sc, const RenderOptions& o,
                      const std::vector<RobotResult>& robots) {
  if (!o.title.empty()) {
    return o.title;
  }
  const std::string out = seed_outcome(o, robots);
  return sc.name + " · seed " + std::to_string(o.seed) + (out.empty() ? "" : " · " + out);
}

std::string run_stats(const std::vector<RobotResult>& robots, double t_end) {
  std::string s = "ends at " + seconds(t_end);
  if (robots.empty()) {
    return s;
  }
  double path = 0, clear = kInf;
  int coll = 0, pallets = 0, circ = 0;
  for (const auto& r : robots) {
    path += r.path_length_m;
    clear = std::min({clear, r.min_clearance_static_m, r.min_clearance_robot_m});
    coll += r.collisions;
    pallets += r.pallets_delivered;
    circ += r.circulation_episodes;
  }
  s += " · total path " + num(path, 1) + " m · min clearance " + num(clear, 2) + " m · " +
       std::to_string(coll) + " collision(s) · " + std::to_string(circ) +
       " circulation episode(s) · " + std::to_string(pallets) + " pallet(s) delivered";
  return s;
}

double auto_interval(double t_end) {
  if (!(t_end > 0)) {
    return 1;
  }
  return nice_step(t_end, 10);
}

}  // namespace

// ---- trajectories -------------------------------------------------------------------------

namespace {

/// Everything the parts of a run figure share.
struct RunPicture {
  const Scenario& sc;
  const std::vector<std::vector<const TrajectorySample*>>& by;
  const std::vector<RobotResult>& robots;
  const View& v;
  std::size_t n = 0;
  bool many = false;
  double t_end = 0;
  double interval = 1;
  std::vector<double> snaps;

  [[nodiscard]] bool is_snapshot(double t) const {
    return std::any_of(snaps.begin(), snaps.end(), [&](double x) {
      return std::abs(x - t) < 1e-6;
    });
  }
};

/// Snapshot instants: multiples of the footprint interval spread over the run.
std::vector<double> snapshot_times(double t_end, double interval, int count) {
  std::vector<double> snaps;
  for (int k = 1; k <= count && t_end > 0; ++k) {
    const double t = t_end * k / (count + 1);
    const double snapped = std::round(t / interval) * interval;
    if (snapped > 0 && snapped < t_end && (snaps.empty() || snapped > snaps.back() + 1e-9)) {
      snaps.push_back(snapped);
    }
  }
  return snaps;
}

/// Footprints at regular intervals (under the paths so the lines stay visible).
void draw_footprints(Writer& w, const RunPicture& pic) {
  const View& v = pic.v;
  w.open("g", {{"id", "footprints"}});
  const int count = static_cast<int>(std::floor(pic.t_end / pic.interval + 1e-9));
  for (int k = 1; k <= count; ++k) {
    const double t = pic.interval * k;
    const bool snap = pic.is_snapshot(t);
    for (std::size_t i = 0; i < pic.n; ++i) {
      const TrajectorySample* s = at_time(pic.by[i], t);
      if (s == nullptr || s == pic.by[i].back() || s->time_s + 1e-9 < t - pic.interval) {
        continue;  // the robot stopped earlier: its end marker says where
      }
      const double r = pic.sc.robots[i].params.radius;
      footprint(w, v, s->x_m, s->y_m, s->theta_rad, r, robot_colour(i), snap ? 0.28 : 0.1,
                snap ? 1.8 : 1.1);
      const RobotResult* res = result_of(pic.robots, static_cast<int>(i));
      const bool delivered_by_then =
          res != nullptr && res->pallets_delivered > 0 && s->mode == "delivered";
      if (pic.sc.robots[i].carries_pallet && !delivered_by_then) {
        pallet(w, v, s->x_m, s->y_m, 0.5 * r, 0.8);
      }
    }
  }
  w.close("g");
}

/// Circulation highlights over the footprints, under the paths.
void draw_circulation(Writer& w, const RunPicture& pic) {
  w.open("g", {{"id", "circulation"},
               {"fill", "none"},
               {"stroke", kCirculationColour},
               {"stroke-width", pic.many ? "4" : "10"},
               {"stroke-linecap", "round"},
               {"stroke-linejoin", "round"},
               {"stroke-opacity", "0.9"}});
  for (std::size_t i = 0; i < pic.n; ++i) {
    const auto& s = pic.by[i];
    std::size_t a = 0;
    while (a < s.size()) {
      if (s[a]->mode != "circulate") {
        ++a;
        continue;
      }
      std::size_t b = a;
      while (b < s.size() && s[b]->mode == "circulate") {
        ++b;
      }
      // one sample either side so that the highlight joins the path
      const std::size_t a0 = a > 0 ? a - 1 : a;
      const std::size_t b1 = std::min(b + 1, s.size());
      if (b1 - a0 >= 2) {
        w.leaf("path", {{"d", polyline(pic.v, s, a0, b1, 1.0).str()}});
      } else {
        w.leaf("circle", {{"cx", num(pic.v.px(s[a]->x_m))},
                          {"cy", num(pic.v.py(s[a]->y_m))},
                          {"r", "5"},
                          {"fill", kCirculationColour}});
      }
      a = b;
    }
  }
  w.close("g");
}

/// The robot follower i follows at time t (its recorded target, else its leader), or null.
const TrajectorySample* followed_at(const RunPicture& pic, std::size_t i, const TrajectorySample* s,
                                    int& target) {
  target = s->target >= 0 ? s->target : robot_index(pic.sc, pic.sc.robots[i].leader);
  if (target < 0 || static_cast<std::size_t>(target) >= pic.n) {
    return nullptr;
  }
  return at_time(pic.by[static_cast<std::size_t>(target)], s->time_s);
}

/// Leader-follower links and a time label at one snapshot instant.
void draw_links_at(Writer& w, const RunPicture& pic, double t, std::vector<Vec2d>& labels) {
  const View& v = pic.v;
  Path links(2);
  std::vector<Vec2d> spots;  // where the time label may go: the leader first
  for (std::size_t i = 0; i < pic.n; ++i) {
    if (pic.sc.robots[i].role != RobotSpec::Role::kFollower) {
      continue;
    }
    const TrajectorySample* s = at_time(pic.by[i], t);
    int target = -1;
    const TrajectorySample* l = s != nullptr ? followed_at(pic, i, s, target) : nullptr;
    if (l == nullptr) {
      continue;
    }
    links.move(v.px(s->x_m), v.py(s->y_m)).line(v.px(l->x_m), v.py(l->y_m));
    spots.emplace_back(v.px(s->x_m), v.py(s->y_m));
    if (pic.sc.robots[static_cast<std::size_t>(target)].role != RobotSpec::Role::kFollower) {
      spots.insert(spots.begin(), Vec2d(v.px(l->x_m), v.py(l->y_m)));
    }
  }
  if (links.empty()) {
    return;
  }
  w.leaf("path", {{"d", links.str()},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "4"},
                  {"stroke-opacity", "0.8"},
                  {"fill", "none"}});
  w.leaf("path", {{"d", links.str()},
                  {"stroke", "#333333"},
                  {"stroke-width", "1.6"},
                  {"stroke-dasharray", "5 3"},
                  {"fill", "none"}});
  const double rp = pic.sc.robots[0].params.radius * v.s;
  for (const auto& c : spots) {
    const Vec2d at(c.x() + 0.8 * rp, c.y() - 1.1 * rp);
    const bool taken = std::any_of(labels.begin(), labels.end(), [&](const Vec2d& q) {
      return std::abs(q.x() - at.x()) < 40 && std::abs(q.y() - at.y()) < 16;
    });
    if (!taken) {
      text(w, at.x(), at.y(), seconds(t), 14, "start", "bold", "#222222", true);
      labels.push_back(at);
      return;
    }
  }
}

void draw_paths(Writer& w, const RunPicture& pic) {
  w.open("g", {{"id", "paths"},
               {"fill", "none"},
               {"stroke-linejoin", "round"},
               {"stroke-linecap", "round"}});
  for (std::size_t i = 0; i < pic.n; ++i) {
    if (pic.by[i].size() >= 2) {
      w.leaf("path", {{"d", polyline(pic.v, pic.by[i], 0, pic.by[i].size(), 0.75).str()},
                      {"stroke", robot_colour(i)},
                      {"stroke-width", pic.many ? "1.2" : "2.4"}});
    }
  }
  w.close("g");
}

/// Collision markers: the first sample of every contact episode.
void draw_collisions(Writer& w, const RunPicture& pic, std::size_t i, double size) {
  bool contact = false;
  for (const auto* p : pic.by[i]) {
    const bool c = p->clearance_m < 0;
    if (c && !contact) {
      collision_marker(w, pic.v.px(p->x_m), pic.v.py(p->y_m), size);
    }
    contact = c;
  }
}

/// Start footprint with the name, end marker, pallets, collisions and outcome of robot i.
void draw_robot_markers(Writer& w, const RunPicture& pic, std::size_t i) {
  const View& v = pic.v;
  const auto& s = pic.by[i];
  const std::string col = robot_colour(i);
  const RobotSpec& spec = pic.sc.robots[i];
  const double r = spec.params.radius;
  const double rp = r * v.s;
  const TrajectorySample& first = *s.front();
  const TrajectorySample& last = *s.back();
  const RobotResult* res = result_of(pic.robots, static_cast<int>(i));
  const double ex = v.px(last.x_m), ey = v.py(last.y_m);
  if (pic.many) {
    w.leaf("circle", {{"cx", num(ex)},
                      {"cy", num(ey)},
                      {"r", num(std::max(rp, 2.5))},
                      {"fill", col},
                      {"stroke", "#000000"},
                      {"stroke-width", "0.6"}});
    draw_collisions(w, pic, i, 6);
    return;
  }
  footprint(w, v, first.x_m, first.y_m, first.theta_rad, r, col, 0.15, 3);
  if (spec.carries_pallet) {
    pallet(w, v, first.x_m, first.y_m, 0.5 * r, 0.8);
  }
  // end marker: filled disc with a white heading tick
  w.leaf("circle", {{"cx", num(ex)},
                    {"cy", num(ey)},
                    {"r", num(rp)},
                    {"fill", col},
                    {"fill-opacity", "0.9"},
                    {"stroke", "#000000"},
                    {"stroke-width", "1"}});
  w.leaf("line", {{"x1", num(ex)},
                  {"y1", num(ey)},
                  {"x2", num(ex + rp * std::cos(last.theta_rad))},
                  {"y2", num(ey - rp * std::sin(last.theta_rad))},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "2.2"},
                  {"stroke-linecap", "round"}});
  if (spec.carries_pallet) {
    const bool delivered = res != nullptr && res->pallets_delivered > 0;
    pallet(w, v, last.x_m, last.y_m, delivered ? 0.7 * r : 0.5 * r, delivered ? 2.2 : 0.8);
  }
  draw_collisions(w, pic, i, std::clamp(0.5 * rp, 9.0, 14.0));
  text(w, v.px(first.x_m), v.py(first.y_m) - rp - 6, spec.name, 15, "middle", "bold", col, true);
  if (res != nullptr && res->outcome != "success") {
    text(w, ex + rp + 4, ey + 5, res->outcome, 14, "start", "bold", "#b00000", true);
  }
}

}  // namespace

std::string render_trajectories_svg(const Scenario& sc,
                                    const std::vector<TrajectorySample>& samples,
                                    const std::vector<RobotResult>& robots,
                                    const RenderOptions& o) {
  const auto by = by_robot(sc, samples);
  const Layout lay = run_layout(sc, o.map_width_px, o.max_map_height_px, o.legend);
  RunPicture pic{sc, by, robots, lay.view, 0, false, 0, 1, {}};
  pic.n = sc.robots.size();
  pic.many = pic.n > 12;
  pic.t_end = end_time(by);
  pic.interval = o.footprint_interval_s > 0 ? o.footprint_interval_s : auto_interval(pic.t_end);
  const bool any_followers = std::any_of(sc.robots.begin(), sc.robots.end(), [](const auto& r) {
    return r.role == RobotSpec::Role::kFollower;
  });
  const bool any_pallets = std::any_of(sc.robots.begin(), sc.robots.end(), [](const auto& r) {
    return r.carries_pallet;
  });
  if (any_followers) {
    pic.snaps = snapshot_times(pic.t_end, pic.interval, o.formation_snapshots);
  }
  const View& v = lay.view;

  const std::string title = run_title(sc, o, robots);
  double legend_bottom = 0;
  Writer legend;
  if (o.legend) {
    draw_legend(legend, lay.legend_x, kTop - 10, sc, robots, pic.many ? 0 : pic.interval, pic.snaps,
                any_followers, any_pallets, legend_bottom);
  }
  Writer w;
  svg_begin(w, lay.width, std::max(lay.height, legend_bottom + 20), title);
  title_block(w, kLeft, title, sc.description, run_stats(robots, pic.t_end));
  draw_frame(w, v, sc);
  draw_axes(w, v);
  w.open("g", {{"id", "world"}});
  draw_world(w, v, initial_world(sc, seed_clutter(sc, o.seed)));
  w.close("g");
  draw_scale_bar(w, v, v.top + v.height() + 62);

  if (!pic.many && pic.t_end > 0) {
    draw_footprints(w, pic);
  }
  draw_circulation(w, pic);
  if (!pic.snaps.empty()) {
    w.open("g", {{"id", "formation-links"}});
    std::vector<Vec2d> labels;
    for (const double t : pic.snaps) {
      draw_links_at(w, pic, t, labels);
    }
    w.close("g");
  }
  draw_paths(w, pic);
  w.open("g", {{"id", "markers"}});
  for (std::size_t i = 0; i < pic.n; ++i) {
    if (!by[i].empty()) {
      draw_robot_markers(w, pic, i);
    }
  }
  // goals on top: a delivered robot's end marker sits on its goal
  for (std::size_t i = 0; i < pic.n && !pic.many; ++i) {
    if (sc.robots[i].has_goal) {
      goal_marker(w, v.px(sc.robots[i].goal.x()), v.py(sc.robots[i].goal.y()), robot_colour(i));
    }
  }
  w.close("g");
  w.raw(legend.str());
  w.close("svg");
  return w.str();
}

// ---- animations ---------------------------------------------------------------------------

namespace {

/// Poses of every robot on a uniform time grid (held after a robot's last sample).
struct Frames {
  double dt = 0.2;
  int count = 0;
  std::vector<std::vector<Pose2d>> pose;         ///< [robot][frame]
  std::vector<std::vector<std::uint8_t>> state;  ///< 0 normal, 1 circulate, 2 contact, 3 done
};

Frames make_frames(const Scenario& sc, const std::vector<std::vector<const TrajectorySample*>>& by,
                   double t_end, double dt, int max_frames) {
  Frames f;
  f.dt = std::max(dt, 1e-3);
  if (t_end / f.dt + 1 > max_frames) {
    f.dt = t_end / (max_frames - 1);
  }
  f.count = static_cast<int>(std::floor(t_end / f.dt + 1e-9)) + 1;
  const std::size_t n = sc.robots.size();
  f.pose.assign(n, {});
  f.state.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < f.count; ++k) {
      const TrajectorySample* s = at_time(by[i], k * f.dt);
      if (s == nullptr) {
        f.pose[i].push_back(sc.robots[i].start);
        f.state[i].push_back(0);
        continue;
      }
      f.pose[i].push_back({s->x_m, s->y_m, std::isfinite(s->theta_rad) ? s->theta_rad : 0.0});
      std::uint8_t st = 0;
      if (s->clearance_m < 0) {
        st = 2;
      } else if (s->mode == "circulate") {
        st = 1;
      } else if (s->mode == "delivered") {
        st = 3;
      }
      f.state[i].push_back(st);
    }
  }
  return f;
}

/// Most frames for n robots: at most `cap`, and at most `values` poses in all (size bound).
int frame_budget(std::size_t n, int cap, int values) {
  return std::clamp(values / std::max(static_cast<int>(n), 1), 20, cap);
}

/// Heading angles unwrapped so that interpolation never spins the long way round [deg, SVG].
std::vector<double> unwrapped_deg(const std::vector<Pose2d>& poses) {
  std::vector<double> out;
  double acc = 0, prev = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const double a = poses[k].theta;
    acc = k == 0 ? a : acc + wrap_angle(a - prev);
    prev = a;
    out.push_back(-acc * 180.0 / kPi);
  }
  return out;
}

/// Ray end points (every stride-th ray, noise-free) of every robot at every frame [px].
std::vector<std::vector<std::vector<Vec2d>>> frame_rays(const Scenario& sc, const Frames& f,
                                                        const View& v, std::uint64_t seed,
                                                        int stride) {
  const std::size_t n = sc.robots.size();
  std::vector<std::vector<std::vector<Vec2d>>> out(n);
  World world(sc, seed_clutter(sc, seed));
  auto scan = std::make_unique<Scan>();
  std::size_t next_event = 0;
  std::vector<const WorldEvent*> pending;
  stride = std::max(stride, 1);
  for (int k = 0; k < f.count; ++k) {
    const double t = k * f.dt;
    for (std::size_t i = 0; i < n; ++i) {
      world.set_robot_pose(static_cast<int>(i), f.pose[i][static_cast<std::size_t>(k)]);
    }
    while (next_event < sc.events.size() && sc.events[next_event].time_s <= t + 1e-9) {
      pending.push_back(&sc.events[next_event++]);
    }
    for (auto it = pending.begin(); it != pending.end();) {
      it = apply_event(world, **it, kAppearMargin) ? pending.erase(it) : it + 1;
    }
    world.sync();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& spec = sc.robots[i].sensor;
      scan_robot(world, static_cast<int>(i), spec, nullptr, *scan);
      const Pose2d& p = f.pose[i][static_cast<std::size_t>(k)];
      std::vector<Vec2d> ends;
      for (int r = 0; r < scan->count; r += stride) {
        const auto ur = static_cast<std::size_t>(r);
        double range = scan->range[ur];
        if (std::isnan(range) || range == -kInf) {
          range = 0;  // invalid or too close to measure: no ray drawn
        } else if (!std::isfinite(range)) {
          range = spec.range_max;
        }
        const double a = p.theta + scan->angle[ur];
        ends.emplace_back(v.px(p.x + range * std::cos(a)), v.py(p.y + range * std::sin(a)));
      }
      out[i].push_back(std::move(ends));
    }
  }
  return out;
}

std::string ray_path(const Vec2d& c, const std::vector<Vec2d>& ends) {
  Path d(1);
  for (const auto& e : ends) {
    d.move(c.x(), c.y()).line(e.x(), e.y());
  }
  return d.str();
}

/// Static background of an animation: title, world, faint paths.
void animation_background(Writer& w, const Scenario& sc,
                          const std::vector<std::vector<const TrajectorySample*>>& by,
                          const View& v, std::uint64_t seed) {
  draw_frame(w, v, sc);
  draw_axes(w, v);
  draw_world(w, v, initial_world(sc, seed_clutter(sc, seed)));
  w.open("g", {{"id", "paths"},
               {"fill", "none"},
               {"stroke-opacity", "0.35"},
               {"stroke-width", "2"},
               {"stroke-linejoin", "round"}});
  for (std::size_t i = 0; i < by.size(); ++i) {
    if (by[i].size() >= 2) {
      w.leaf("path",
             {{"d", polyline(v, by[i], 0, by[i].size(), 1.0).str()}, {"stroke", robot_colour(i)}});
    }
    if (sc.robots[i].has_goal && by.size() <= 12) {
      goal_marker(w, v.px(sc.robots[i].goal.x()), v.py(sc.robots[i].goal.y()), robot_colour(i));
    }
  }
  w.close("g");
}

const char* state_colour(std::uint8_t s) {
  switch (s) {
    case 1:
      return kCirculationColour;
    case 2:
      return "#e41a1c";
    default:
      return "none";
  }
}

}  // namespace

namespace {

/// Values of an animation: one entry per frame joined by ';'.
template <class F>
std::string smil_values(int frames, F value) {
  std::string out;
  for (int k = 0; k < frames; ++k) {
    if (k > 0) {
      out += ';';
    }
    out += value(static_cast<std::size_t>(k));
  }
  return out;
}

/// A robot of radius rp (pixels) at the origin: a disc in its colour with a white heading line.
void robot_glyph(Writer& w, double rp, const std::string& col) {
  w.leaf("circle", {{"r", num(rp)},
                    {"fill", col},
                    {"fill-opacity", "0.85"},
                    {"stroke", "#000000"},
                    {"stroke-width", "1"}});
  w.leaf("line", {{"x1", "0"},
                  {"y1", "0"},
                  {"x2", num(rp)},
                  {"y2", "0"},
                  {"stroke", "#ffffff"},
                  {"stroke-width", "2.2"},
                  {"stroke-linecap", "round"}});
}

void smil_rays(Writer& w, const Scenario& sc, const Frames& f, const View& v,
               const RenderOptions& o, const std::string& dur) {
  const auto rays = frame_rays(sc, f, v, o.seed, o.ray_stride);
  w.open("g",
         {{"id", "rays"}, {"fill", "none"}, {"stroke-width", "0.8"}, {"stroke-opacity", "0.45"}});
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    auto at = [&](std::size_t k) {
      const Pose2d& p = f.pose[i][k];
      return ray_path(Vec2d(v.px(p.x), v.py(p.y)), rays[i][k]);
    };
    w.open("path", {{"d", at(0)}, {"stroke", robot_colour(i)}});
    w.leaf("animate", {{"attributeName", "d"},
                       {"values", smil_values(f.count, at)},
                       {"dur", dur},
                       {"repeatCount", "indefinite"},
                       {"calcMode", "discrete"}});
    w.close("path");
  }
  w.close("g");
}

/// A robot: translate (with its name) > status ring, rotate > disc and heading line.
void smil_robot(Writer& w, const Scenario& sc, const Frames& f, const View& v, std::size_t i,
                const std::string& dur) {
  const auto& poses = f.pose[i];
  const std::vector<double> ang = unwrapped_deg(poses);
  const std::string tv = smil_values(f.count, [&](std::size_t k) {
    return num(v.px(poses[k].x), 1) + " " + num(v.py(poses[k].y), 1);
  });
  const std::string sv = smil_values(f.count, [&](std::size_t k) {
    return std::string(state_colour(f.state[i][k]));
  });
  const bool any_state = std::any_of(f.state[i].begin(), f.state[i].end(), [](std::uint8_t s) {
    return std::string_view(state_colour(s)) != "none";
  });
  const double rp = std::max(sc.robots[i].params.radius * v.s, 3.0);
  const std::string col = robot_colour(i);
  w.open("g", {{"transform", "translate(" + tv.substr(0, tv.find(';')) + ")"}});
  w.leaf("animateTransform", {{"attributeName", "transform"},
                              {"type", "translate"},
                              {"values", tv},
                              {"dur", dur},
                              {"repeatCount", "indefinite"}});
  if (any_state) {
    w.open("circle",
           {{"r", num(rp + 4)}, {"fill", "none"}, {"stroke", "none"}, {"stroke-width", "4"}});
    w.leaf("animate", {{"attributeName", "stroke"},
                       {"values", sv},
                       {"dur", dur},
                       {"repeatCount", "indefinite"},
                       {"calcMode", "discrete"}});
    w.close("circle");
  }
  w.open("g", {{"transform", "rotate(" + num(ang[0], 1) + ")"}});
  w.leaf("animateTransform", {{"attributeName", "transform"},
                              {"type", "rotate"},
                              {"values", smil_values(f.count,
                                                     [&](std::size_t k) {
                                                       return num(ang[k], 1);
                                                     })},
                              {"dur", dur},
                              {"repeatCount", "indefinite"}});
  robot_glyph(w, rp, col);
  w.close("g");
  if (sc.robots.size() <= 12) {
    text(w, 0, -rp - 6, sc.robots[i].name, 14, "middle", "bold", col, true);
  }
  w.close("g");
}

void smil_time_bar(Writer& w, const View& v, double t_last, const std::string& dur) {
  const double y = v.top + v.height() + 56;
  const double bw = v.width() * 0.6;
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(y)},
                  {"width", num(bw)},
                  {"height", "8"},
                  {"fill", "#e0e0e0"}});
  w.open("rect",
         {{"x", num(v.left)}, {"y", num(y)}, {"width", "0"}, {"height", "8"}, {"fill", "#444444"}});
  w.leaf("animate", {{"attributeName", "width"},
                     {"values", "0;" + num(bw)},
                     {"dur", dur},
                     {"repeatCount", "indefinite"}});
  w.close("rect");
  text(w, v.left, y + 26, "0 s", 13, "start", "normal", "#444444");
  text(w, v.left + bw, y + 26, seconds(t_last), 13, "end", "normal", "#444444");
  text(w, v.left + bw + 12, y + 9, "simulated time", 13, "start", "normal", "#444444");
}

}  // namespace

std::string render_animation_svg(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                                 const std::vector<RobotResult>& robots, const RenderOptions& o) {
  const auto by = by_robot(sc, samples);
  const double t_end = std::max(end_time(by), 0.1);
  const Layout lay = run_layout(sc, o.map_width_px, o.max_map_height_px, false);
  const View& v = lay.view;
  const Frames f = make_frames(sc, by, t_end, o.frame_interval_s,
                               frame_budget(sc.robots.size(), o.rays ? 800 : 3000, 600000));
  const double speed = o.playback_speed > 0 ? o.playback_speed : 4;
  const std::string dur = num(std::max((f.count - 1) * f.dt / speed, 0.1), 3) + "s";
  const std::string title = run_title(sc, o, robots);

  Writer w;
  svg_begin(w, lay.width, lay.height, title + " (animation)");
  title_block(
      w, kLeft, title, sc.description,
      "animation: " + num(speed, 2) + "× real time, loops · ring: yellow circulation, red contact");
  animation_background(w, sc, by, v, o.seed);
  if (o.rays) {
    smil_rays(w, sc, f, v, o, dur);
  }
  w.open("g", {{"id", "robots"}});
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    smil_robot(w, sc, f, v, i, dur);
  }
  w.close("g");
  smil_time_bar(w, v, (f.count - 1) * f.dt, dur);
  w.close("svg");
  return w.str();
}

namespace {

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
      static const char* hex = "0123456789abcdef";
      out += "\\u00";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

constexpr const char* kAnimationScript = R"JS(
(function () {
  var D = VPF_DATA;
  var slider = document.getElementById('slider');
  var clock = document.getElementById('clock');
  var button = document.getElementById('play');
  var speedSel = document.getElementById('speed');
  var raysBox = document.getElementById('showrays');
  var bots = [], rings = [], rays = [], modes = [], labels = [];
  var ringColour = ['none', '#f0e442', '#e41a1c', 'none'];
  for (var i = 0; i < D.robots.length; i++) {
    bots.push(document.getElementById('bot' + i));
    rings.push(document.getElementById('ring' + i));
    rays.push(document.getElementById('rays' + i));
    modes.push(document.getElementById('mode' + i));
    labels.push(document.getElementById('label' + i));
  }
  var frame = 0, playing = true, last = null, acc = 0;
  function show(k) {
    frame = k;
    slider.value = String(k);
    for (var i = 0; i < D.robots.length; i++) {
      var r = D.robots[i];
      bots[i].setAttribute('transform', 'translate(' + r.x[k] + ' ' + r.y[k] + ') rotate(' + r.a[k] + ')');
      rings[i].setAttribute('stroke', ringColour[r.s[k]]);
      if (modes[i]) { modes[i].textContent = D.modes[r.m[k]]; }
      if (labels[i]) {
        labels[i].setAttribute('x', String(r.x[k]));
        labels[i].setAttribute('y', String(r.y[k] - r.r - 6));
      }
      if (rays[i] && D.rays) {
        var e = D.rays[i][k], d = '';
        if (raysBox.checked) {
          for (var j = 0; j + 1 < e.length; j += 2) {
            d += 'M' + r.x[k] + ' ' + r.y[k] + 'L' + e[j] + ' ' + e[j + 1];
          }
        }
        rays[i].setAttribute('d', d);
      }
    }
    clock.textContent = (k * D.dt).toFixed(1) + ' s';
  }
  function tick(ts) {
    if (playing) {
      if (last !== null) {
        acc += (ts - last) / 1000 * Number(speedSel.value);
        var k = Math.floor(acc / D.dt);
        if (k >= D.n) { acc = 0; k = 0; }
        if (k !== frame) { show(k); }
      }
      last = ts;
    } else {
      last = null;
    }
    window.requestAnimationFrame(tick);
  }
  slider.addEventListener('input', function () {
    acc = Number(slider.value) * D.dt;
    show(Number(slider.value));
  });
  button.addEventListener('click', function () {
    playing = !playing;
    button.textContent = playing ? 'Pause' : 'Play';
  });
  if (raysBox) { raysBox.addEventListener('change', function () { show(frame); }); }
  show(0);
  window.requestAnimationFrame(tick);
})();
)JS";

}  // namespace

namespace {

/// The mode of every robot at every frame, as indices into a list of names.
void frame_modes(const std::vector<std::vector<const TrajectorySample*>>& by, const Frames& f,
                 std::vector<std::string>& names, std::vector<std::vector<int>>& idx) {
  idx.assign(by.size(), {});
  for (std::size_t i = 0; i < by.size(); ++i) {
    for (int k = 0; k < f.count; ++k) {
      const TrajectorySample* s = at_time(by[i], k * f.dt);
      const std::string m = s != nullptr ? s->mode : "";
      auto it = std::find(names.begin(), names.end(), m);
      if (it == names.end()) {
        names.push_back(m);
        it = names.end() - 1;
      }
      idx[i].push_back(static_cast<int>(it - names.begin()));
    }
  }
}

/// The robot glyph the script moves: status ring, disc, heading line (and a name label).
void html_robot(Writer& fig, const std::string& id, double rp, const std::string& col,
                const std::string* name) {
  fig.open("g", {{"id", "bot" + id}});
  fig.leaf("circle", {{"id", "ring" + id},
                      {"r", num(rp + 4)},
                      {"fill", "none"},
                      {"stroke", "none"},
                      {"stroke-width", "4"}});
  robot_glyph(fig, rp, col);
  fig.close("g");
  if (name != nullptr) {
    fig.text("text",
             {{"id", "label" + id},
              {"x", "0"},
              {"y", "0"},
              {"font-size", "14"},
              {"text-anchor", "middle"},
              {"font-weight", "bold"},
              {"fill", col},
              {"stroke", "#ffffff"},
              {"stroke-width", "3.5"},
              {"stroke-linejoin", "round"},
              {"paint-order", "stroke"}},
             *name);
  }
}

/// The inline SVG of the page: background, empty ray paths and robot glyphs.
std::string html_figure(const Scenario& sc,
                        const std::vector<std::vector<const TrajectorySample*>>& by,
                        const std::vector<RobotResult>& robots, const RenderOptions& o,
                        const Layout& lay, const std::string& title) {
  const View& v = lay.view;
  const std::string w = num(lay.width, 0), h = num(lay.height - 40, 0);
  Writer fig;
  fig.open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"width", w},
                   {"height", h},
                   {"viewBox", "0 0 " + w + " " + h},
                   {"font-family", kFont}});
  fig.leaf("rect", {{"x", "0"}, {"y", "0"}, {"width", w}, {"height", h}, {"fill", "#ffffff"}});
  title_block(fig, kLeft, title, sc.description, run_stats(robots, end_time(by)));
  animation_background(fig, sc, by, v, o.seed);
  fig.open("g",
           {{"id", "rays"}, {"fill", "none"}, {"stroke-width", "0.8"}, {"stroke-opacity", "0.45"}});
  for (std::size_t i = 0; i < sc.robots.size() && o.rays; ++i) {
    fig.leaf("path", {{"id", "rays" + std::to_string(i)}, {"d", ""}, {"stroke", robot_colour(i)}});
  }
  fig.close("g");
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const double rp = std::max(sc.robots[i].params.radius * v.s, 3.0);
    html_robot(fig, std::to_string(i), rp, robot_colour(i),
               sc.robots.size() <= 12 ? &sc.robots[i].name : nullptr);
  }
  fig.close("svg");
  return fig.str();
}

/// Appends the numbers joined by commas.
template <class F>
void join(std::string& out, int count, F value) {
  for (int k = 0; k < count; ++k) {
    if (k > 0) {
      out += ',';
    }
    out += value(static_cast<std::size_t>(k));
  }
}

/// The rays of every robot at every frame as nested JSON arrays of pixel coordinates.
std::string rays_json(const std::vector<std::vector<std::vector<Vec2d>>>& rays, int frames) {
  std::string data = "[";
  for (std::size_t i = 0; i < rays.size(); ++i) {
    data += i > 0 ? ",[" : "[";
    join(data, frames, [&](std::size_t k) {
      std::string e = "[";
      join(e, static_cast<int>(2 * rays[i][k].size()), [&](std::size_t j) {
        const Vec2d& q = rays[i][k][j / 2];
        return num(j % 2 == 0 ? q.x() : q.y(), 1);
      });
      return e + "]";
    });
    data += "]";
  }
  return data + "]";
}

/// Play button, slider, clock, speed and (with rays) a rays switch.
void html_controls(Writer& h, int frames, bool rays) {
  h.open("div", {{"class", "controls"}});
  h.text("button", {{"type", "button"}, {"id", "play"}}, "Pause");
  h.raw(" ");
  h.leaf("input", {{"type", "range"},
                   {"id", "slider"},
                   {"min", "0"},
                   {"max", std::to_string(frames - 1)},
                   {"step", "1"},
                   {"value", "0"}});
  h.raw(" ");
  h.text("span", {{"id", "clock"}}, "0.0 s");
  h.raw(" ");
  h.open("label");
  h.raw("speed ");
  h.open("select", {{"id", "speed"}});
  for (const char* s : {"1", "2", "4", "8", "16"}) {
    if (std::string_view(s) == "4") {
      h.text("option", {{"value", s}, {"selected", "selected"}}, std::string(s) + "×");
    } else {
      h.text("option", {{"value", s}}, std::string(s) + "×");
    }
  }
  h.close("select");
  h.close("label");
  if (rays) {
    h.open("label");
    h.leaf("input", {{"type", "checkbox"}, {"id", "showrays"}, {"checked", "checked"}});
    h.raw(" rays");
    h.close("label");
  }
  h.close("div");
}

/// Robots, roles, the current mode (filled by the script) and outcomes.
void html_table(Writer& h, const Scenario& sc, const std::vector<RobotResult>& robots) {
  h.open("table");
  h.open("tr");
  for (const char* c : {"robot", "role", "mode", "outcome"}) {
    h.text("th", {}, c);
  }
  h.close("tr");
  for (std::size_t i = 0; i < sc.robots.size() && sc.robots.size() <= 50; ++i) {
    h.open("tr");
    h.text("td", {{"style", "color:" + robot_colour(i) + ";font-weight:bold"}}, sc.robots[i].name);
    h.text("td", {}, to_string(sc.robots[i].role));
    h.text("td", {{"id", "mode" + std::to_string(i)}}, "");
    const RobotResult* res = result_of(robots, static_cast<int>(i));
    h.text("td", {}, res != nullptr ? res->outcome + " at " + seconds(res->time_s) : "");
    h.close("tr");
  }
  h.close("table");
}

std::string html_page(const Scenario& sc, const std::vector<RobotResult>& robots,
                      const RenderOptions& o, int frames, const std::string& title,
                      const std::string& figure, const std::string& script) {
  Writer h;
  h.raw("<!DOCTYPE html>\n");
  h.open("html", {{"xmlns", "http://www.w3.org/1999/xhtml"}, {"lang", "en"}});
  h.open("head");
  h.leaf("meta", {{"charset", "utf-8"}});
  h.text("title", {}, title);
  h.text("style", {},
         "body{font-family:" + std::string(kFont) +
             ";margin:16px;color:#222}"
             ".controls{margin:8px 0 8px 70px;font-size:15px}"
             ".controls input[type=range]{width:480px;vertical-align:middle}"
             "table{margin-left:70px;border-collapse:collapse;font-size:14px}"
             "td,th{padding:2px 10px;text-align:left}");
  h.close("head");
  h.open("body");
  h.open("div", {{"class", "figure"}});
  h.raw(figure);
  h.close("div");
  html_controls(h, frames, o.rays);
  html_table(h, sc, robots);
  // polyglot: CDATA keeps the script well-formed XML, the // makes it a comment in HTML
  h.raw("<script>//<![CDATA[");
  h.raw(script);
  h.raw("//]]></script>\n");
  h.close("body");
  h.close("html");
  return h.str();
}

}  // namespace

std::string render_animation_html(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                                  const std::vector<RobotResult>& robots, const RenderOptions& o) {
  const auto by = by_robot(sc, samples);
  const double t_end = std::max(end_time(by), 0.1);
  const Layout lay = run_layout(sc, o.map_width_px, o.max_map_height_px, false);
  const View& v = lay.view;
  const Frames f = make_frames(sc, by, t_end, o.frame_interval_s,
                               frame_budget(sc.robots.size(), o.rays ? 1500 : 5000, 2000000));
  const std::string title = run_title(sc, o, robots);
  const std::size_t n = sc.robots.size();
  std::vector<std::string> mode_names;
  std::vector<std::vector<int>> mode_idx;
  frame_modes(by, f, mode_names, mode_idx);

  // the data
  std::string data = "{\"dt\":" + num(f.dt, 4);
  data += ",\"n\":";
  data += std::to_string(f.count);
  data += ",\"modes\":[";
  join(data, static_cast<int>(mode_names.size()), [&](std::size_t k) {
    return json_string(mode_names[k]);
  });
  data += "],\"robots\":[";
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> ang = unwrapped_deg(f.pose[i]);
    const auto& p = f.pose[i];
    data += i > 0 ? ",{\"name\":" : "{\"name\":";
    data += json_string(sc.robots[i].name);
    data += ",\"r\":";
    data += num(std::max(sc.robots[i].params.radius * v.s, 3.0), 1);
    data += ",\"x\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(v.px(p[k].x), 1);
    });
    data += "],\"y\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(v.py(p[k].y), 1);
    });
    data += "],\"a\":[";
    join(data, f.count, [&](std::size_t k) {
      return num(ang[k], 1);
    });
    data += "],\"s\":[";
    join(data, f.count, [&](std::size_t k) {
      return std::to_string(f.state[i][k]);
    });
    data += "],\"m\":[";
    join(data, f.count, [&](std::size_t k) {
      return std::to_string(mode_idx[i][k]);
    });
    data += "]}";
  }
  data += "]";
  if (o.rays) {
    data += ",\"rays\":";
    data += rays_json(frame_rays(sc, f, v, o.seed, o.ray_stride), f.count);
  }
  data += "}";
  std::string script = kAnimationScript;
  script.replace(script.find("VPF_DATA"), 8, data);
  return html_page(sc, robots, o, f.count, title, html_figure(sc, by, robots, o, lay, title),
                   script);
}

// ---- the command field --------------------------------------------------------------------

namespace {

using GoalCtl = vpf::GoalController<double, kMaxRays>;

/// The field's colour map stops short of viridis' pale yellow, which is hard to see on white.
constexpr double kFieldTop = 0.82;

/// The world at time t: scenario geometry, this seed's clutter, events up to t applied, one
/// robot (index 0 of the returned world) parked outside while events are applied.
struct FieldWorld {
  Scenario solo;
  std::unique_ptr<World> world;
  std::vector<std::string> names;  ///< named obstacles present at t (for drawing)
};

FieldWorld field_world(const Scenario& sc, int robot, double time_s, std::uint64_t seed) {
  FieldWorld fw;
  fw.solo = sc;
  fw.solo.robots = {sc.robots[static_cast<std::size_t>(robot)]};
  fw.world = std::make_unique<World>(fw.solo, seed_clutter(sc, seed));
  const Vec2d far = sc.world_max + Vec2d(1000, 1000);
  fw.world->set_robot_pose(0, {far.x(), far.y(), 0});
  fw.world->sync();
  for (const auto& o : sc.obstacles) {
    fw.names.push_back(o.name);
  }
  for (const auto& ev : sc.events) {
    if (ev.time_s <= time_s + 1e-9) {
      (void)apply_event(*fw.world, ev, 0.0);
      if (ev.kind == WorldEvent::Kind::kAppear &&
          std::find(fw.names.begin(), fw.names.end(), ev.obstacle) == fw.names.end()) {
        fw.names.push_back(ev.obstacle);
      }
    }
  }
  fw.world->sync();
  return fw;
}

Vec2d field_goal(const Scenario& sc, int robot) {
  if (robot < 0 || static_cast<std::size_t>(robot) >= sc.robots.size()) {
    throw std::invalid_argument("field: robot index " + std::to_string(robot) +
                                " out of range (scenario has " + std::to_string(sc.robots.size()) +
                                " robots)");
  }
  Vec2d g = route_targets(sc)[static_cast<std::size_t>(robot)];
  if (!std::isfinite(g.x()) || !std::isfinite(g.y())) {
    throw std::invalid_argument("field: robot '" + sc.robots[static_cast<std::size_t>(robot)].name +
                                "' has no goal (nor a leader with one)");
  }
  return g;
}

}  // namespace

namespace {

/// One robot probing the field: the world, its sensor and a controller reset per point.
struct FieldProbe {
  World& world;
  const RobotSpec& spec;
  GoalCtl& ctl;
  Scan& scan;
  Vec2d goal;
  double dt = 0.1;
  double turn = 0.5;  ///< tau_h / k_h: heading change that cancels a turn rate [s]
  int iterations = 8;

  /// The converged heading and the command at p (the robot's disc is known to be free).
  void at(FieldSample& fs) {
    const Vec2d d = goal - fs.p;
    double theta = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
    vpf::Command<double> cmd{};
    for (int it = 0; it < iterations; ++it) {
      const Pose2d pose{fs.p.x(), fs.p.y(), theta};
      world.set_robot_pose(0, pose);
      world.sync();
      scan_robot(world, 0, spec.sensor, nullptr, scan);
      ctl.reset();
      const vpf::Status st = ctl.step(pose, goal, scan, dt, cmd);
      fs.mode = vpf::to_string(ctl.info().mode);
      if (st != vpf::Status::kOk && st != vpf::Status::kClusterOverflow) {
        cmd = {};
        break;
      }
      // omega = k_h (resultant angle - heading) / tau_h: turn onto the resultant and repeat
      if (std::abs(cmd.omega) < 1e-3 || it + 1 == iterations) {
        break;
      }
      theta = wrap_angle(theta + cmd.omega * turn);
    }
    fs.heading = theta;
    fs.v = cmd.v;
    fs.omega = cmd.omega;
  }
};

}  // namespace

std::vector<FieldSample> command_field(const Scenario& sc, int robot, double time_s,
                                       const FieldOptions& o) {
  const Vec2d goal = field_goal(sc, robot);
  const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
  FieldWorld fw = field_world(sc, robot, time_s, o.seed);
  const vpf::Params<double> params = resolve_params(spec, sc.control_period);
  auto ctl = std::make_unique<GoalCtl>(params);
  auto scan = std::make_unique<Scan>();
  FieldProbe probe{*fw.world,
                   spec,
                   *ctl,
                   *scan,
                   goal,
                   sc.control_period,
                   params.tau_h / std::max(params.k_h, 1e-9),
                   std::max(o.heading_iterations, 1)};

  // grid over the world, coarsened so that it never exceeds ~40000 points
  const Vec2d lo = sc.world_min, hi = sc.world_max;
  double cell = o.cell_m > 0 ? o.cell_m : 0.25;
  cell = std::max(cell, std::sqrt((hi - lo).prod() / 40000.0));
  const int nx = std::max(1, static_cast<int>(std::floor((hi.x() - lo.x()) / cell)));
  const int ny = std::max(1, static_cast<int>(std::floor((hi.y() - lo.y()) / cell)));
  const double ox = lo.x() + 0.5 * ((hi.x() - lo.x()) - (nx - 1) * cell);
  const double oy = lo.y() + 0.5 * ((hi.y() - lo.y()) - (ny - 1) * cell);

  std::vector<FieldSample> out;
  out.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      FieldSample fs;
      fs.p = Vec2d(ox + i * cell, oy + j * cell);
      fs.free = fw.world->nearest_static(fs.p, params.radius).clearance > 0;
      if (fs.free) {
        probe.at(fs);
      }
      out.push_back(fs);
    }
  }
  return out;
}

namespace {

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

/// An arrow from `a` to `b` [px] with a head of size `head`.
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

}  // namespace

std::string render_field_svg(const Scenario& sc, int robot, double time_s, const FieldOptions& o) {
  const std::vector<FieldSample> field = command_field(sc, robot, time_s, o);
  const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
  const Vec2d goal = field_goal(sc, robot);
  const vpf::Params<double> params = resolve_params(spec, sc.control_period);
  const View v =
      make_view(sc.world_min, sc.world_max, o.map_width_px, o.max_map_height_px, kLeft, kTop + 20);
  const double width = kLeft + v.width() + 150;
  const double height = v.top + v.height() + kBottom;
  const std::string title = sc.name + " · velocity-command field of " + spec.name + " (" +
                            spec.controller + ") at t = " + seconds(time_s);

  Writer w;
  svg_begin(w, width, height, title);
  title_block(w, kLeft, title,
              "Arrows: direction of the controller's resultant velocity (the heading at which it "
              "stops turning, ω = 0); length and colour:",
              "the forward speed v it commands there. A fresh controller per point (no latched "
              "sides, no trap escape), noise-free scan,");
  text(w, kLeft, 96,
       "other robots left out. Dots: v < 2 % of v_max (the robot stops or only turns).", 14,
       "start", "normal", "#555555");
  draw_frame(w, v, sc);
  draw_axes(w, v);

  // the world at time t
  FieldWorld fw = field_world(sc, robot, time_s, o.seed);
  std::vector<Drawn> items;
  for (const auto& name : fw.names) {
    if (const Shape* s = fw.world->obstacle_shape(name)) {
      items.push_back({name, *s, Drawn::Kind::kObstacle, "", nullptr});
    }
  }
  for (const auto& c : seed_clutter(sc, o.seed)) {
    items.push_back({c.name, c.shape, Drawn::Kind::kClutter, "", nullptr});
  }
  for (const auto& s : sc.stations) {
    if (const Shape* sh = fw.world->obstacle_shape(s.name)) {
      items.push_back({s.name, *sh, Drawn::Kind::kStation, "", &s});
    }
  }
  draw_world(w, v, items);

  // arrows
  double cell = 0;
  if (field.size() >= 2) {
    for (std::size_t k = 1; k < field.size() && cell <= 0; ++k) {
      cell = std::abs(field[k].p.x() - field[0].p.x());
    }
  }
  if (cell <= 0) {
    cell = o.cell_m;
  }
  const double vmax = params.v_max;
  const double len_max = 0.9 * cell * v.s;
  w.open("g", {{"id", "field"}});
  for (const auto& fs : field) {
    if (!fs.free) {
      continue;
    }
    const double t = std::clamp(fs.v / vmax, 0.0, 1.0);
    const std::string col = svg::hex(svg::viridis(kFieldTop * t));
    const double cx = v.px(fs.p.x()), cy = v.py(fs.p.y());
    if (t < 0.02) {
      w.leaf("circle", {{"cx", num(cx)}, {"cy", num(cy)}, {"r", "2.2"}, {"fill", col}});
      continue;
    }
    const double len = std::max(len_max * t, 4.0);
    const double ux = std::cos(fs.heading), uy = -std::sin(fs.heading);
    arrow(w, cx - 0.5 * len * ux, cy - 0.5 * len * uy, cx + 0.5 * len * ux, cy + 0.5 * len * uy,
          std::clamp(0.35 * len_max, 4.0, 9.0), col, std::clamp(0.06 * len_max, 1.2, 2.2));
  }
  w.close("g");

  // goal and the robot's start
  footprint(w, v, spec.start.x, spec.start.y, spec.start.theta, params.radius, "#d55e00", 0.15,
            2.5);
  text(w, v.px(spec.start.x), v.py(spec.start.y) - params.radius * v.s - 6, spec.name + " start",
       14, "middle", "bold", "#d55e00", true);
  goal_marker(w, v.px(goal.x()), v.py(goal.y()), "#d55e00");
  text(w, v.px(goal.x()) + 10, v.py(goal.y()) - 10, "goal", 14, "start", "bold", "#d55e00", true);
  colour_bar(w, v.left + v.width() + 24, v.top, std::min(v.height(), 320.0), 0, vmax,
             "commanded speed v [m/s]", false, kFieldTop);
  draw_scale_bar(w, v, v.top + v.height() + 62);
  w.close("svg");
  return w.str();
}

// ---- elementary flows -----------------------------------------------------------------------

std::vector<std::string> flow_names() {
  return {"source", "sink", "vortex", "spiral", "doublet", "uniform"};
}

namespace {

/// "a+b+c" split at '+' (empty terms kept, so that they are reported).
std::vector<std::string> split_terms(const std::string& flow) {
  std::vector<std::string> terms;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = flow.find('+', start);
    if (plus == std::string::npos) {
      terms.push_back(flow.substr(start));
      return terms;
    }
    terms.push_back(flow.substr(start, plus - start));
    start = plus + 1;
  }
}

void check_terms(const std::string& flow, const std::vector<std::string>& terms) {
  const auto names = flow_names();
  for (const auto& t : terms) {
    if (std::find(names.begin(), names.end(), t) != names.end()) {
      continue;
    }
    std::string list;
    for (const auto& n : names) {
      list += list.empty() ? "" : "|";
      list += n;
    }
    std::string m = "unknown flow '";
    m += flow;
    m += "' (term '";
    m += t;
    m += "'): expected terms ";
    m += list;
    m += " joined with '+', e.g. uniform+source";
    throw std::invalid_argument(m);
  }
}

}  // namespace

std::vector<FlowElement> parse_flow(const std::string& flow, const FlowOptions& o) {
  const std::vector<std::string> terms = split_terms(flow);
  check_terms(flow, terms);
  const bool pair = std::find(terms.begin(), terms.end(), "source") != terms.end() &&
                    std::find(terms.begin(), terms.end(), "sink") != terms.end();
  std::vector<FlowElement> out;
  using K = FlowElement::Kind;
  for (const auto& t : terms) {
    if (t == "uniform") {
      out.push_back({K::kUniform, {0, 0}, o.speed, 0});
    } else if (t == "source") {
      out.push_back({K::kSource, {pair ? -o.separation : 0.0, 0}, o.strength, 0});
    } else if (t == "sink") {
      out.push_back({K::kSource, {pair ? o.separation : 0.0, 0}, -o.strength, 0});
    } else if (t == "vortex") {
      out.push_back({K::kVortex, {0, 0}, o.circulation, 0});
    } else if (t == "spiral") {
      out.push_back({K::kSource, {0, 0}, o.strength, 0});
      out.push_back({K::kVortex, {0, 0}, o.circulation, 0});
    } else {
      // doublet, axis against the uniform flow: uniform+doublet is the flow past a cylinder
      out.push_back({K::kDoublet, {0, 0}, o.doublet, kPi});
    }
  }
  return out;
}

Vec2d flow_velocity(const std::vector<FlowElement>& elements, const Vec2d& p) {
  Vec2d u(0, 0);
  for (const auto& e : elements) {
    switch (e.kind) {
      case FlowElement::Kind::kUniform:
        u += vpf::flow::uniform(e.strength, e.direction);
        break;
      case FlowElement::Kind::kSource:
        u += vpf::flow::source(p, e.center, e.strength);
        break;
      case FlowElement::Kind::kVortex:
        u += vpf::flow::vortex(p, e.center, e.strength);
        break;
      case FlowElement::Kind::kDoublet:
        u += vpf::flow::doublet(p, e.center, e.strength, e.direction);
        break;
    }
  }
  return u;
}

namespace {

constexpr double kFlowTop = 0.9;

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
void jacobian(const std::vector<FlowElement>& el, const Vec2d& p, Vec2d& ux, Vec2d& uy) {
  const double e = 1e-6;
  ux = (flow_velocity(el, p + Vec2d(e, 0)) - flow_velocity(el, p - Vec2d(e, 0))) / (2 * e);
  uy = (flow_velocity(el, p + Vec2d(0, e)) - flow_velocity(el, p - Vec2d(0, e))) / (2 * e);
}

/// Newton's method on u(p) = 0 from p.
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

std::string element_text(const FlowElement& e) {
  const auto at = [](const Vec2d& c) {
    return " at (" + num(c.x(), 2) + ", " + num(c.y(), 2) + ") m";
  };
  switch (e.kind) {
    case FlowElement::Kind::kUniform:
      return "uniform U = " + num(e.strength, 2) + " m/s along +x";
    case FlowElement::Kind::kSource:
      return std::string(e.strength >= 0 ? "source" : "sink") + " q = " + num(e.strength, 2) +
             " m²/s" + at(e.center);
    case FlowElement::Kind::kVortex:
      return "vortex Γ = " + num(e.strength, 2) + " m²/s (CCW)" + at(e.center);
    case FlowElement::Kind::kDoublet:
      return "doublet κ = " + num(e.strength, 2) + " m³/s" + at(e.center);
  }
  return "";
}

void element_glyph(Writer& w, const View& v, const FlowElement& e) {
  const double x = v.px(e.center.x()), y = v.py(e.center.y());
  switch (e.kind) {
    case FlowElement::Kind::kUniform:
      return;
    case FlowElement::Kind::kSource: {
      w.leaf("circle", {{"cx", num(x)},
                        {"cy", num(y)},
                        {"r", "9"},
                        {"fill", "#ffffff"},
                        {"stroke", "#000000"},
                        {"stroke-width", "2"}});
      Path d(2);
      d.move(x - 5, y).line(x + 5, y);
      if (e.strength >= 0) {
        d.move(x, y - 5).line(x, y + 5);
      }
      w.leaf("path", {{"d", d.str()}, {"stroke", "#000000"}, {"stroke-width", "2.2"}});
      return;
    }
    case FlowElement::Kind::kVortex: {
      // a three-quarter ring with an arrowhead showing the sense of rotation
      const double r = 15;
      const bool ccw = e.strength >= 0;
      std::string d = "M" + num(x + r) + " " + num(y) + " A" + num(r) + " " + num(r) + " 0 1 " +
                      (ccw ? "0 " : "1 ") + num(x) + " " + num(ccw ? y + r : y - r);
      w.leaf("path", {{"d", d}, {"fill", "none"}, {"stroke", "#000000"}, {"stroke-width", "2"}});
      const double ty = ccw ? y + r : y - r;
      Path tip(2);
      tip.move(x - 7, ty).line(x + 1, ty - 5).line(x + 1, ty + 5).close();
      w.leaf("path", {{"d", tip.str()}, {"fill", "#000000"}});
      return;
    }
    case FlowElement::Kind::kDoublet: {
      w.leaf("circle", {{"cx", num(x)}, {"cy", num(y)}, {"r", "5"}, {"fill", "#000000"}});
      arrow(w, x, y, x + 22 * std::cos(e.direction), y - 22 * std::sin(e.direction), 8, "#000000",
            2);
      return;
    }
  }
}

}  // namespace

namespace {

/// Dividing streamlines: from just off each stagnation point along its eigen-directions.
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

/// Evenly spaced streamlines: seeds beside accepted lines first (Jobard-Lefer), then a grid.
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

/// Colour scale of a flow picture: speeds between the 2nd and 98th percentiles of the lines.
struct SpeedScale {
  double lo = 0.1, hi = 10;
  bool log = true;

  [[nodiscard]] double t(double s) const {
    return log ? std::log(std::max(s, 1e-12) / lo) / std::log(hi / lo) : (s - lo) / (hi - lo);
  }
};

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

/// Streamlines in pieces of six steps coloured by speed, dividing lines bold on top.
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

/// Arrowheads every `every` metres along a line, in the flow direction.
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

void stagnation_marker(Writer& w, double x, double y) {
  w.leaf("circle", {{"cx", num(x)},
                    {"cy", num(y)},
                    {"r", "6"},
                    {"fill", "#e41a1c"},
                    {"stroke", "#000000"},
                    {"stroke-width", "1.5"}});
}

/// Elements with their parameters, and the symbols.
void flow_legend(Writer& w, double lx, double ly, const std::vector<FlowElement>& el,
                 std::size_t lines, double spacing) {
  text(w, lx, ly, "Elements", 16, "start", "bold", "#000000");
  ly += 6;
  for (const auto& e : el) {
    ly += 20;
    text(w, lx, ly, element_text(e), 13, "start", "normal", "#222222");
  }
  // a source and a vortex at one point make the spiral vortex of eq. 7
  bool spiral = false;
  for (const auto& a : el) {
    for (const auto& b : el) {
      spiral =
          spiral || (a.kind == FlowElement::Kind::kSource && b.kind == FlowElement::Kind::kVortex &&
                     (a.center - b.center).norm() < 1e-12);
    }
  }
  if (spiral) {
    ly += 20;
    text(w, lx, ly, "source + vortex at one point: spiral (eq. 7)", 13, "start", "normal",
         "#222222", false, "italic");
  }
  ly += 34;
  text(w, lx, ly, "Symbols", 16, "start", "bold", "#000000");
  ly += 26;
  stagnation_marker(w, lx + 10, ly - 5);
  text(w, lx + 28, ly, "stagnation point (u = 0)", 14, "start", "normal", "#222222");
  ly += 26;
  w.leaf("line", {{"x1", num(lx)},
                  {"y1", num(ly - 5)},
                  {"x2", num(lx + 20)},
                  {"y2", num(ly - 5)},
                  {"stroke", "#000000"},
                  {"stroke-width", "2.6"}});
  text(w, lx + 28, ly, "dividing streamline", 14, "start", "normal", "#222222");
  ly += 26;
  w.leaf("circle", {{"cx", num(lx + 10)},
                    {"cy", num(ly - 5)},
                    {"r", "8"},
                    {"fill", "#ffffff"},
                    {"stroke", "#000000"},
                    {"stroke-width", "2"}});
  Path d(2);
  d.move(lx + 5, ly - 5).line(lx + 15, ly - 5).move(lx + 10, ly - 10).line(lx + 10, ly);
  w.leaf("path", {{"d", d.str()}, {"stroke", "#000000"}, {"stroke-width", "2"}});
  text(w, lx + 28, ly, "source (+) / sink (−)", 14, "start", "normal", "#222222");
  ly += 26;
  text(w, lx, ly, std::to_string(lines) + " streamlines, spacing " + num(spacing, 2) + " m", 13,
       "start", "normal", "#555555");
}

}  // namespace

std::string render_flow_svg(const std::string& flow, const FlowOptions& o) {
  const std::vector<FlowElement> el = parse_flow(flow, o);
  const Vec2d lo = o.min, hi = o.max;
  if (!(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
    throw std::invalid_argument("flow: the region needs max > min");
  }
  const double spacing = o.spacing > 0 ? o.spacing : 0.3;
  const View v = make_view(lo, hi, o.map_width_px, 1e9, kLeft, kTop);
  const double width = kLeft + v.width() + 450;
  const double height = std::max(v.top + v.height() + kBottom, 520.0);

  Streamlines sl(el, lo, hi, spacing);
  const std::vector<Vec2d> stag = stagnation_points(el, lo, hi, sl.speed_scale());
  const auto dividing = dividing_streamlines(el, stag, sl, spacing);
  const auto lines = even_streamlines(sl, lo, hi, spacing);
  const SpeedScale scale = speed_scale(el, lines);

  const std::string title = "Elementary flow: " + flow;
  Writer w;
  svg_begin(w, width, height, title);
  title_block(w, kLeft, title,
              "Streamlines of the superposed velocity potentials (paper eqs 1-9, Figs 1-3), "
              "integrated with RK4, evenly spaced;",
              "colour: speed |u|; arrowheads: flow direction; bold: dividing streamlines "
              "through the stagnation points.");
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(v.top)},
                  {"width", num(v.width())},
                  {"height", num(v.height())},
                  {"fill", "#ffffff"},
                  {"stroke", "#333333"},
                  {"stroke-width", "1.5"}});
  draw_axes(w, v);
  draw_streamlines(w, v, el, lines, dividing, scale);
  w.open("g", {{"id", "arrows"}, {"fill", "#1a1a1a"}});
  for (const auto* set : {&lines, &dividing}) {
    for (const auto& l : *set) {
      arrowheads(w, v, el, l, 4 * spacing);
    }
  }
  w.close("g");
  for (const auto& e : el) {
    element_glyph(w, v, e);
  }
  for (const auto& s : stag) {
    stagnation_marker(w, v.px(s.x()), v.py(s.y()));
  }
  colour_bar(w, v.left + v.width() + 20, v.top, std::min(v.height(), 300.0), scale.lo, scale.hi,
             scale.log ? "speed |u| [m/s], log scale" : "speed |u| [m/s]", scale.log, kFlowTop);
  flow_legend(w, v.left + v.width() + 110, v.top + 6, el, lines.size() + dividing.size(), spacing);
  draw_scale_bar(w, v, v.top + v.height() + 62);
  w.close("svg");
  return w.str();
}

// ---- CSV input ----------------------------------------------------------------------------

namespace {

/// Splits one CSV line (RFC 4180 quotes); false on an unterminated quote.
bool split_csv(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"') {
        if (k + 1 < line.size() && line[k + 1] == '"') {
          cur += '"';
          ++k;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(std::move(cur));
  return !quoted;
}

[[noreturn]] void csv_fail(const std::string& path, long line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}

double parse_num(const std::string& s, const std::string& path, long line, const char* column,
                 bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  double x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    csv_fail(path, line, std::string("column ") + column + ": not a number: '" + s + "'");
  }
  return x;
}

long long parse_integer(const std::string& s, const std::string& path, long line,
                        const char* column, bool empty_is_zero = false) {
  if (s.empty() && empty_is_zero) {
    return 0;
  }
  long long x = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    csv_fail(path, line, std::string("column ") + column + ": not an integer: '" + s + "'");
  }
  return x;
}

/// Lines of a file without their line ends; throws path:0 when it cannot be read.
std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path + ":0: cannot open file");
  }
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

constexpr std::string_view kTrajectoryHeader =
    "time_s,robot,x_m,y_m,theta_rad,v_mps,omega_radps,mode,status,clearance_m,"
    "formation_error_m,formation_error_rad";
// robots.csv of vpfsim before issue #8 appended waiting_time_s and blocked: still drawn
constexpr std::string_view kRobotsHeaderBefore8 =
    "seed,robot,name,role,outcome,time_s,path_length_m,min_clearance_static_m,"
    "min_clearance_robot_m,collisions,formation_rms_l_m,formation_max_l_m,formation_rms_psi_rad,"
    "formation_max_psi_rad,circulation_episodes,pallets_delivered";

}  // namespace

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) {
    csv_fail(path, 1, "empty file (expected the header '" + std::string(kTrajectoryHeader) + "')");
  }
  const bool with_target = lines[0] == std::string(kTrajectoryHeader) + ",target";
  if (lines[0] != kTrajectoryHeader && !with_target) {
    csv_fail(
        path, 1,
        "unexpected header '" + lines[0] + "' (expected '" + std::string(kTrajectoryHeader) + "')");
  }
  const std::size_t cols = with_target ? 13 : 12;
  std::vector<TrajectorySample> out;
  out.reserve(lines.size() - 1);
  std::vector<std::string> f;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    if (!split_csv(lines[k], f)) {
      csv_fail(path, ln, "unterminated quote");
    }
    if (f.size() != cols) {
      csv_fail(path, ln,
               "expected " + std::to_string(cols) + " columns, found " + std::to_string(f.size()));
    }
    TrajectorySample s;
    s.time_s = parse_num(f[0], path, ln, "time_s");
    const long long robot = parse_integer(f[1], path, ln, "robot");
    if (robot < 0 || robot > 100000000) {
      csv_fail(path, ln, "column robot: out of range: " + f[1]);
    }
    s.robot = static_cast<int>(robot);
    s.x_m = parse_num(f[2], path, ln, "x_m");
    s.y_m = parse_num(f[3], path, ln, "y_m");
    s.theta_rad = parse_num(f[4], path, ln, "theta_rad");
    s.v_mps = parse_num(f[5], path, ln, "v_mps");
    s.omega_radps = parse_num(f[6], path, ln, "omega_radps");
    s.mode = f[7];
    s.status = f[8];
    s.clearance_m = parse_num(f[9], path, ln, "clearance_m");
    s.formation_error_m = parse_num(f[10], path, ln, "formation_error_m");
    s.formation_error_rad = parse_num(f[11], path, ln, "formation_error_rad");
    if (with_target) {
      s.target = static_cast<int>(
          std::clamp(parse_integer(f[12], path, ln, "target", true), -1LL, 100000000LL));
    }
    if (!std::isfinite(s.time_s) || !std::isfinite(s.x_m) || !std::isfinite(s.y_m)) {
      csv_fail(path, ln, "time and position must be finite");
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<RobotResult> read_robots_csv(const std::string& path, std::uint64_t seed) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty() || (lines[0] != kRobotsHeaderBefore8 && lines[0] != kRobotsCsvHeader)) {
    csv_fail(path, 1,
             "unexpected header '" + (lines.empty() ? std::string() : lines[0]) + "' (expected '" +
                 std::string(kRobotsCsvHeader) + "')");
  }
  const bool with_waiting = lines[0] == kRobotsCsvHeader;
  const std::size_t columns = with_waiting ? 18 : 16;
  std::vector<RobotResult> out;
  std::vector<std::string> f;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long ln = static_cast<long>(k) + 1;
    if (lines[k].empty() && k + 1 == lines.size()) {
      break;
    }
    if (!split_csv(lines[k], f)) {
      csv_fail(path, ln, "unterminated quote");
    }
    if (f.size() != columns) {
      csv_fail(
          path, ln,
          "expected " + std::to_string(columns) + " columns, found " + std::to_string(f.size()));
    }
    std::uint64_t s = 0;
    const auto r = std::from_chars(f[0].data(), f[0].data() + f[0].size(), s);
    if (f[0].empty() || r.ec != std::errc() || r.ptr != f[0].data() + f[0].size()) {
      csv_fail(path, ln, "column seed: not an unsigned integer: '" + f[0] + "'");
    }
    if (s != seed) {
      continue;
    }
    RobotResult rr;
    rr.robot =
        static_cast<int>(std::clamp(parse_integer(f[1], path, ln, "robot"), 0LL, 100000000LL));
    rr.name = f[2];
    rr.role = f[3];
    rr.outcome = f[4];
    rr.time_s = parse_num(f[5], path, ln, "time_s", true);
    rr.path_length_m = parse_num(f[6], path, ln, "path_length_m", true);
    rr.min_clearance_static_m = parse_num(f[7], path, ln, "min_clearance_static_m", true);
    rr.min_clearance_robot_m = parse_num(f[8], path, ln, "min_clearance_robot_m", true);
    rr.collisions = static_cast<int>(parse_integer(f[9], path, ln, "collisions", true));
    rr.formation_rms_l_m = parse_num(f[10], path, ln, "formation_rms_l_m", true);
    rr.formation_max_l_m = parse_num(f[11], path, ln, "formation_max_l_m", true);
    rr.formation_rms_psi_rad = parse_num(f[12], path, ln, "formation_rms_psi_rad", true);
    rr.formation_max_psi_rad = parse_num(f[13], path, ln, "formation_max_psi_rad", true);
    rr.circulation_episodes =
        static_cast<int>(parse_integer(f[14], path, ln, "circulation_episodes", true));
    rr.pallets_delivered =
        static_cast<int>(parse_integer(f[15], path, ln, "pallets_delivered", true));
    if (with_waiting) {
      rr.waiting_time_s = parse_num(f[16], path, ln, "waiting_time_s", true);
      rr.blocked = parse_integer(f[17], path, ln, "blocked", true) != 0;
    }
    out.push_back(std::move(rr));
  }
  return out;
}

}  // namespace vpf::sim
