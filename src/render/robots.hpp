// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Robots in the pictures (private to src/render/): samples per robot and time, colours,
/// footprints, pallets, goal and collision markers, outcome and task texts.
#include <cstddef>
#include <string>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/canvas.hpp"

namespace vpf::sim::draw {

// ---- robots ---------------------------------------------------------------------------------

/// Index of the robot named `name`, -1 if none.
int robot_index(const Scenario& sc, const std::string& name);

/// Samples of each robot, sorted by time (stable).
std::vector<std::vector<const TrajectorySample*>> by_robot(
    const Scenario& sc, const std::vector<TrajectorySample>& samples);

/// The last sample at or before t (the first one before the robot's first sample).
const TrajectorySample* at_time(const std::vector<const TrajectorySample*>& v, double t);

const RobotResult* result_of(const std::vector<RobotResult>& robots, int i);

double end_time(const std::vector<std::vector<const TrajectorySample*>>& by);

std::string robot_colour(std::size_t i);

/// Disc of radius r with a heading tick.
void footprint(Writer& w, const View& v, double x, double y, double theta, double r,
               const std::string& colour, double fill_opacity, double stroke_width);

void pallet(Writer& w, const View& v, double x, double y, double side_m, double stroke);

void goal_marker(Writer& w, double x, double y, const std::string& colour);

void collision_marker(Writer& w, double x, double y, double size);

inline constexpr const char* kCirculationColour = "#f0e442";

/// Polyline through the samples [a, b), decimated to steps of at least min_px.
Path polyline(const View& v, const std::vector<const TrajectorySample*>& s, std::size_t a,
              std::size_t b, double min_px);

/// Outcome text of a seed for the title.
std::string seed_outcome(const RenderOptions& o, const std::vector<RobotResult>& robots);

/// What the renderer knows about a robot for labels.
std::string robot_task(const Scenario& sc, std::size_t i);

}  // namespace vpf::sim::draw
