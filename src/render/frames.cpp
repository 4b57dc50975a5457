// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// The animation frames of frames.hpp.
#include "render/frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpf/controller.hpp>

#include "render/world_layer.hpp"
#include "run/mission.hpp"
#include "world/world.hpp"

namespace vpf::sim::draw {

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

int frame_budget(std::size_t n, int cap, int values) {
  return std::clamp(values / std::max(static_cast<int>(n), 1), 20, cap);
}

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

AnimationBase animation_base(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                             const RenderOptions& o, int cap, int values) {
  AnimationBase a;
  a.by = by_robot(sc, samples);
  const double t_end = std::max(end_time(a.by), 0.1);
  a.lay = run_layout(sc, o.map_width_px, o.max_map_height_px, false);
  a.f =
      make_frames(sc, a.by, t_end, o.frame_interval_s, frame_budget(sc.robots.size(), cap, values));
  return a;
}

}  // namespace vpf::sim::draw
