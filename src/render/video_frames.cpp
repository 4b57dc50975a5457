// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// render_video_frames(): one still SVG per frame of a seed, for a video (vpfsim render
/// --animate --out run.mp4|run.gif joins them with ffmpeg). The same scene as the SMIL
/// animation, with each robot where it is at the frame's time and a clock.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/canvas.hpp"
#include "render/frames.hpp"
#include "render/legend.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim {

// the picture helpers of src/render/*.hpp, used throughout this file
using namespace draw;  // NOLINT(google-build-using-namespace)

namespace {

/// Most frames of a video: 20 min at 25 fps.
constexpr int kMaxVideoFrames = 30000;

/// A robot at frame k: status ring, disc and heading line, name.
void still_robot(Writer& w, const Scenario& sc, const Frames& f, const View& v, std::size_t i,
                 std::size_t k) {
  const Pose2d& p = f.pose[i][k];
  const double rp = std::max(sc.robots[i].params.radius * v.s, 3.0);
  const std::string col = robot_colour(i);
  w.open("g", {{"transform", "translate(" + num(v.px(p.x), 1) + " " + num(v.py(p.y), 1) + ")"}});
  const std::string ring = state_colour(f.state[i][k]);
  if (ring != "none") {
    w.leaf("circle",
           {{"r", num(rp + 4)}, {"fill", "none"}, {"stroke", ring}, {"stroke-width", "4"}});
  }
  // SVG's y axis points down: a heading of theta is a rotation by -theta
  w.open("g", {{"transform", "rotate(" + num(-p.theta * 180.0 / kPi, 1) + ")"}});
  robot_glyph(w, rp, col);
  w.close("g");
  if (sc.robots.size() <= 12) {
    text(w, 0, -rp - 6, sc.robots[i].name, 14, "middle", "bold", col, true);
  }
  w.close("g");
}

/// The time bar, filled up to frame k of `count`, and the clock.
void still_time_bar(Writer& w, const View& v, double t, double t_last) {
  const double y = v.top + v.height() + 56;
  const double bw = v.width() * 0.6;
  const double filled = t_last > 0 ? bw * std::min(1.0, t / t_last) : bw;
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(y)},
                  {"width", num(bw)},
                  {"height", "8"},
                  {"fill", "#e0e0e0"}});
  w.leaf("rect", {{"x", num(v.left)},
                  {"y", num(y)},
                  {"width", num(filled)},
                  {"height", "8"},
                  {"fill", "#444444"}});
  text(w, v.left, y + 26, "0 s", 13, "start", "normal", "#444444");
  text(w, v.left + bw, y + 26, seconds(t_last), 13, "end", "normal", "#444444");
  text(w, v.left + bw + 12, y + 9, "t = " + num(t, 1) + " s simulated", 13, "start", "bold",
       "#444444");
}

}  // namespace

int render_video_frames(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                        const std::vector<RobotResult>& robots, const RenderOptions& o,
                        const std::function<void(int, const std::string&)>& frame) {
  const AnimationBase a = animation_base(sc, samples, o, kMaxVideoFrames, 1 << 30);
  const View& v = a.lay.view;
  const Frames& f = a.f;
  const std::string title = run_title(sc, o, robots);
  const double t_last = (f.count - 1) * f.dt;
  std::vector<std::vector<std::vector<Vec2d>>> rays;
  if (o.rays) {
    rays = frame_rays(sc, f, v, o.seed, o.ray_stride);
  }
  // what every frame shares, written once
  Writer head;
  svg_begin(head, a.lay.width, a.lay.height, title);
  title_block(head, kLeft, title, sc.description, "ring: yellow circulation, red contact");
  animation_background(head, sc, a.by, v, o.seed);
  for (int k = 0; k < f.count; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    Writer w;
    w.raw(head.str());
    if (o.rays) {
      w.open("g", {{"fill", "none"}, {"stroke-width", "0.8"}, {"stroke-opacity", "0.45"}});
      for (std::size_t i = 0; i < sc.robots.size(); ++i) {
        const Pose2d& p = f.pose[i][kk];
        w.leaf("path", {{"d", ray_path(Vec2d(v.px(p.x), v.py(p.y)), rays[i][kk])},
                        {"stroke", robot_colour(i)}});
      }
      w.close("g");
    }
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      still_robot(w, sc, f, v, i, kk);
    }
    still_time_bar(w, v, k * f.dt, t_last);
    w.close("svg");
    frame(k, w.str());
  }
  return f.count;
}

}  // namespace vpf::sim
