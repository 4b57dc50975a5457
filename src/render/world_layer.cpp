// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The world layer of world_layer.hpp.
#include "render/world_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "run/mission.hpp"
#include "world/world.hpp"

#include <png.h>

namespace vpf::sim::draw {

namespace {

std::string base64(const std::vector<std::uint8_t>& in) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t b0 = in[i];
    const std::uint32_t b1 = i + 1 < in.size() ? in[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < in.size() ? in[i + 2] : 0;
    const std::uint32_t n = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

// the map image (top row first, at most kMaxSide px a side: a block takes its darkest pixel,
// so thin walls stay visible) as a PNG data URI
std::string map_image_uri(const MapData& m, int& w_out, int& h_out) {
  constexpr int kMaxSide = 1200;
  const int step = std::max(1, (std::max(m.width, m.height) + kMaxSide - 1) / kMaxSide);
  const int w = (m.width + step - 1) / step, h = (m.height + step - 1) / step;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 255);
  const auto mw = static_cast<std::size_t>(m.width);
  for (int j = 0; j < m.height; ++j) {
    const auto row = static_cast<std::size_t>((m.height - 1 - j) / step);  // top row first
    for (int i = 0; i < m.width; ++i) {
      std::uint8_t& d = px[row * static_cast<std::size_t>(w) + static_cast<std::size_t>(i / step)];
      d = std::min(d, m.gray[static_cast<std::size_t>(j) * mw + static_cast<std::size_t>(i)]);
    }
  }
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(w);
  img.height = static_cast<png_uint_32>(h);
  img.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (png_image_write_to_memory(&img, nullptr, &size, 0, px.data(), 0, nullptr) == 0) {
    return "";
  }
  std::vector<std::uint8_t> buf(size);
  if (png_image_write_to_memory(&img, buf.data(), &size, 0, px.data(), 0, nullptr) == 0) {
    return "";
  }
  buf.resize(size);
  w_out = w;
  h_out = h;
  return "data:image/png;base64," + base64(buf);
}

}  // namespace

void draw_map(Writer& w, const View& v, const Scenario& sc) {
  if (!sc.map.data) {
    return;
  }
  const MapData& m = *sc.map.data;
  // the image under the traced geometry (grid maps with draw_image)
  if (sc.map.draw_image && !m.gray.empty()) {
    int iw = 0, ih = 0;
    const std::string uri = map_image_uri(m, iw, ih);
    if (!uri.empty()) {
      const double x = v.px(m.origin.x), y = v.py(m.origin.y + m.height * m.resolution);
      const double deg = -m.origin.theta * 180.0 / 3.141592653589793;
      w.leaf("image", {{"x", num(x)},
                       {"y", num(y)},
                       {"width", num(m.width * m.resolution * v.s)},
                       {"height", num(m.height * m.resolution * v.s)},
                       {"preserveAspectRatio", "none"},
                       {"opacity", "0.45"},
                       {"style", "image-rendering:pixelated"},
                       {"transform", "rotate(" + num(deg, 4) + " " + num(v.px(m.origin.x)) + " " +
                                         num(v.py(m.origin.y)) + ")"},
                       {"href", uri}});
    }
  }
  Path loops(2);
  for (const auto& l : m.loops) {
    loops.move(v.px(l[0].x()), v.py(l[0].y()));
    for (std::size_t k = 1; k < l.size(); ++k) {
      loops.line(v.px(l[k].x()), v.py(l[k].y()));
    }
    loops.close();
  }
  if (!loops.empty()) {
    w.leaf("path", {{"d", loops.str()},
                    {"fill", kObstacleStyle.fill},
                    {"fill-rule", "evenodd"},
                    {"stroke", kObstacleStyle.stroke},
                    {"stroke-width", "1"},
                    {"stroke-linejoin", "round"}});
  }
  Path lines(2);
  for (const auto& l : m.polylines) {
    lines.move(v.px(l[0].x()), v.py(l[0].y()));
    for (std::size_t k = 1; k < l.size(); ++k) {
      lines.line(v.px(l[k].x()), v.py(l[k].y()));
    }
  }
  if (!lines.empty()) {
    w.leaf("path", {{"d", lines.str()},
                    {"fill", "none"},
                    {"stroke", kObstacleStyle.stroke},
                    {"stroke-width", "2"},
                    {"stroke-linecap", "round"}});
  }
}

void draw_frame(Writer& w, const View& v, const Scenario& sc) {
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(v.top)},
                  {"width", num(v.width())},
                  {"height", num(v.height())},
                  {"fill", "#ffffff"},
                  {"stroke", sc.boundary_walls ? "#333333" : "#999999"},
                  {"stroke-width", sc.boundary_walls ? "4" : "1"},
                  {"stroke-dasharray", sc.boundary_walls ? "none" : "4 3"}});
  draw_map(w, v, sc);
}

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
    // a procedural family's walls ("layout_N") are not named on the picture: they are many
    const bool drawn_wall = o.name.rfind("layout_", 0) == 0;
    out.push_back(
        {o.name, o.shape, Drawn::Kind::kObstacle, drawn_wall ? "" : label_of(o.name), nullptr});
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

std::vector<Obstacle> seed_clutter(const Scenario& sc, std::uint64_t seed) {
  if (!sc.clutter.enabled) {
    return {};
  }
  return generate_clutter(sc, randomized_starts(sc, seed), seed);
}

}  // namespace vpf::sim::draw
