// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// render_trajectories_svg(): the paper-style figure of one seed (paths, footprints, formation
/// links, collisions, circulation, legend).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/legend.hpp"
#include "render/robots.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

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

}  // namespace vpf::sim
