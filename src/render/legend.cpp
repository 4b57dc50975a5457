// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The legend and layout of legend.hpp.
#include "render/legend.hpp"

#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace vpf::sim::draw {

void legend_heading(LegendCtx& c, std::string_view s) {
  c.y += c.y > 0 && c.started ? 30 : 8;
  c.started = true;
  text(c.w, c.x, c.y, s, 16, "start", "bold", "#000000");
  c.y += 10;
}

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

}  // namespace vpf::sim::draw
