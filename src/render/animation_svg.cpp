// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// render_animation_svg(): the looping SMIL animation of one seed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/frames.hpp"
#include "render/legend.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

// ---- SMIL animation -------------------------------------------------------------------------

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
  const AnimationBase a = animation_base(sc, samples, o, o.rays ? 800 : 3000, 600000);
  const auto& by = a.by;
  const View& v = a.lay.view;
  const Frames& f = a.f;
  const double speed = o.playback_speed > 0 ? o.playback_speed : 4;
  const std::string dur = num(std::max((f.count - 1) * f.dt / speed, 0.1), 3) + "s";
  const std::string title = run_title(sc, o, robots);

  Writer w;
  svg_begin(w, a.lay.width, a.lay.height, title + " (animation)");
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

}  // namespace vpf::sim
