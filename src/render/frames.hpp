// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Animation frames (private to src/render/): every robot's pose on a uniform time grid and
/// the helpers the SMIL and the HTML animation share.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/legend.hpp"
#include "render/robots.hpp"

namespace vpf::sim::draw {

/// Poses of every robot on a uniform time grid (held after a robot's last sample).
struct Frames {
  double dt = 0.2;
  int count = 0;
  std::vector<std::vector<Pose2d>> pose;         ///< [robot][frame]
  std::vector<std::vector<std::uint8_t>> state;  ///< 0 normal, 1 circulate, 2 contact, 3 done
};

Frames make_frames(const Scenario& sc, const std::vector<std::vector<const TrajectorySample*>>& by,
                   double t_end, double dt, int max_frames);

/// Most frames for n robots: at most `cap`, and at most `values` poses in all (size bound).
int frame_budget(std::size_t n, int cap, int values);

/// Heading angles unwrapped so that interpolation never spins the long way round [deg, SVG].
std::vector<double> unwrapped_deg(const std::vector<Pose2d>& poses);

/// Ray end points (every stride-th ray, noise-free) of every robot at every frame [px].
std::vector<std::vector<std::vector<Vec2d>>> frame_rays(const Scenario& sc, const Frames& f,
                                                        const View& v, std::uint64_t seed,
                                                        int stride);

std::string ray_path(const Vec2d& c, const std::vector<Vec2d>& ends);

/// Static background of an animation: title, world, faint paths.
void animation_background(Writer& w, const Scenario& sc,
                          const std::vector<std::vector<const TrajectorySample*>>& by,
                          const View& v, std::uint64_t seed);

const char* state_colour(std::uint8_t s);

/// A robot of radius rp (pixels) at the origin: a disc in its colour with a white heading line.
void robot_glyph(Writer& w, double rp, const std::string& col);

/// What both animations start from: each robot's samples, the figure's layout (no legend) and
/// the frames, at most frame_budget(robots, cap, values) of them.
struct AnimationBase {
  std::vector<std::vector<const TrajectorySample*>> by;  ///< by_robot() of the samples
  Layout lay;                                            ///< run_layout() without a legend
  Frames f;                                              ///< poses on the frame grid
};

AnimationBase animation_base(const Scenario& sc, const std::vector<TrajectorySample>& samples,
                             const RenderOptions& o, int cap, int values);

}  // namespace vpf::sim::draw
