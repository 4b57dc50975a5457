// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The frame of a run figure (private to src/render/): legend, layout, title block and the
/// summary line of a run.
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "render/robots.hpp"
#include "render/world_layer.hpp"

namespace vpf::sim::draw {

// ---- the legend ---------------------------------------------------------------------------

struct LegendCtx {
  Writer& w;
  double x = 0;
  double y = 0;
  bool started = false;
};

void legend_heading(LegendCtx& c, std::string_view s);

/// One entry per robot: colour, name, role, task, outcome and metrics.
void legend_robot(LegendCtx& c, const Scenario& sc, const std::vector<RobotResult>& robots,
                  std::size_t i);

/// Outcome counts instead of one entry per robot (large scenarios).
void legend_counts(LegendCtx& c, const Scenario& sc, const std::vector<RobotResult>& robots);

void draw_legend(Writer& w, double x, double y, const Scenario& sc,
                 const std::vector<RobotResult>& robots, double footprint_s,
                 const std::vector<double>& snap_times, bool any_followers, bool any_pallets,
                 double& bottom);

/// Layout of a run figure: margins around the map and the legend to its right.
struct Layout {
  View view;
  double width = 0, height = 0;
  double legend_x = 0;
};

inline constexpr double kLeft = 70, kTop = 92, kBottom = 88, kLegendW = 430;

Layout run_layout(const Scenario& sc, double map_w, double max_h, bool legend);

void title_block(Writer& w, double x, std::string_view title, std::string_view sub1,
                 std::string_view sub2);

std::string run_title(const Scenario& sc, const RenderOptions& o,
                      const std::vector<RobotResult>& robots);

std::string run_stats(const std::vector<RobotResult>& robots, double t_end);

double auto_interval(double t_end);

}  // namespace vpf::sim::draw
