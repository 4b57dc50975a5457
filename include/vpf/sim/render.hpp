// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Pictures of runs and fields (issue #7): a paper-style figure of one seed (world, paths,
/// footprints, formation links, events, legend, scale), a self-contained animation (SMIL SVG or
/// one HTML file with a time slider), the velocity-command field of the VP controller across
/// the free space, and the paper's elementary potential flows (Figs 1-3).
///
/// Every function returns the document as a string; the same input gives the same bytes
/// (numbers at a fixed precision, locale-independent, no clock, no randomness). Output is
/// well-formed XML (SVG 1.1 / polyglot HTML5) and needs no network or plotting stack.
/// Coordinates: world frame with y up; the writer maps it to SVG's y-down pixels itself, so
/// text is never mirrored.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>
#include <vpf/sim/trajectory.hpp>  // read_trajectory_csv, read alongside read_robots_csv

namespace vpf::sim {

/// How a run is drawn. Defaults make a figure about 1300 px wide that prints legibly at
/// the width of a page (base font 16 px at a 900 px wide map).
struct RenderOptions {
  std::uint64_t seed = 0;           ///< seed shown in the title (and for procedural clutter)
  std::string outcome;              ///< seed outcome for the title; "" = derived from robots
  std::string title;                ///< replaces the default title when not empty
  double map_width_px = 900;        ///< width of the map area [px], >= 200
  double max_map_height_px = 800;   ///< the map is scaled down to fit this height [px]
  double footprint_interval_s = 0;  ///< time between footprints [s]; 0 = about 10 per run
  int formation_snapshots = 3;      ///< instants with leader-follower links drawn, >= 0
  bool legend = true;               ///< draw the legend to the right of the map
  // animations
  double playback_speed = 4;      ///< simulated seconds per second of playback, > 0
  double frame_interval_s = 0.2;  ///< simulated time between animation frames [s], > 0
  bool rays = false;              ///< animate the range rays (recomputed noise-free)
  int ray_stride = 12;            ///< animate every ray_stride-th ray, >= 1
};

/// How the velocity-command field is sampled and drawn.
struct FieldOptions {
  double cell_m = 0.25;            ///< grid spacing [m], > 0
  double map_width_px = 900;       ///< width of the map area [px]
  double max_map_height_px = 800;  ///< the map is scaled down to fit this height [px]
  int heading_iterations = 8;      ///< fixed-point iterations on the heading (see command_field)
  std::uint64_t seed = 0;          ///< seed for procedural clutter (clutter scenarios only)
};

/// One grid point of the command field.
struct FieldSample {
  Vec2d p{0, 0};       ///< robot centre [m]
  bool free = false;   ///< false: the disc of the robot radius overlaps geometry (skipped)
  double heading = 0;  ///< heading at which the controller stops turning [rad]
  double v = 0;        ///< forward speed it commands there [m/s]
  double omega = 0;    ///< residual turn rate at that heading [rad/s] (0 when converged)
  std::string mode;    ///< controller mode (free|avoid|delivered|stopped)
};

/// The command field of robot `robot` heading to its goal (a follower: to its root leader's
/// goal) at time `time_s` (world events up to then applied; other robots left out): for every
/// grid point, a fresh GoalController (parameters as in the run, noise-free scan from a World
/// built from the scenario) steps with the heading set toward the goal; the heading is then
/// moved by clamp(omega)·tau_h/k_h and the step repeated (fixed point: the direction of the
/// controller's resultant velocity, where omega = 0). Throws std::invalid_argument for a bad
/// robot index or a robot without any goal.
std::vector<FieldSample> command_field(const Scenario& scenario, int robot, double time_s,
                                       const FieldOptions& options = {});

/// SVG of command_field(): arrows along the converged heading, length and colour by the
/// commanded speed (colour bar), dots where the controller stops (v ~ 0), the world at
/// `time_s`, the goal. The subtitle states what the arrows mean.
std::string render_field_svg(const Scenario& scenario, int robot, double time_s,
                             const FieldOptions& options = {});

/// Paper-style figure of one seed: walls, obstacles (and world events as dashed outlines),
/// stations with names and delivery points, pallets, each robot's path in its own colour
/// (Okabe-Ito), footprints (discs of the robot radius with a heading tick) at regular
/// intervals, start and end markers, goals, leader-follower links at a few instants,
/// collision markers (clearance < 0) and circulation highlights (mode circulate), tick labels
/// in metres, a scale bar, a legend (names, roles, outcomes) and a title with scenario, seed
/// and outcome. `samples` may be in any order; `robots` may be empty (legend without
/// outcomes). Samples naming a robot the scenario does not have are ignored.
std::string render_trajectories_svg(const Scenario& scenario,
                                    const std::vector<TrajectorySample>& samples,
                                    const std::vector<RobotResult>& robots,
                                    const RenderOptions& options = {});

/// Looping SMIL animation of one seed: the world, faint paths, each robot as a disc with a
/// heading line moving with <animateTransform> (a ring marks circulation), a time bar, and
/// optionally its rays (every ray_stride-th, recomputed noise-free from the poses).
std::string render_animation_svg(const Scenario& scenario,
                                 const std::vector<TrajectorySample>& samples,
                                 const std::vector<RobotResult>& robots,
                                 const RenderOptions& options = {});

/// One self-contained HTML file (no network): the figure as inline SVG, the trajectory data
/// and a small script with play/pause, a time slider, a speed selector and per-robot modes.
/// The document is polyglot (well-formed XML as well as HTML5).
std::string render_animation_html(const Scenario& scenario,
                                  const std::vector<TrajectorySample>& samples,
                                  const std::vector<RobotResult>& robots,
                                  const RenderOptions& options = {});

/// The frames of a video of one seed, one still SVG each: the scene of render_animation_svg()
/// with every robot at its pose at k x options.frame_interval_s (and its rays if
/// options.rays), a filled time bar and a clock. Calls `frame(k, svg)` for k = 0, 1, ... in
/// order (at most 30,000 frames) and returns how many there were. Every frame has the same
/// size; the same input gives the same bytes.
int render_video_frames(const Scenario& scenario, const std::vector<TrajectorySample>& samples,
                        const std::vector<RobotResult>& robots, const RenderOptions& options,
                        const std::function<void(int, const std::string&)>& frame);

/// Parameters of the elementary flows (paper Figs 1-3, eqs 1-9).
struct FlowOptions {
  Vec2d min{-4, -3}, max{4, 3};            ///< drawn region [m]
  double map_width_px = 900;               ///< width of the map area [px]
  double speed = 1;                        ///< uniform flow U [m/s], along +x
  double strength = 6.283185307179586;     ///< source strength q [m^2/s] (sink: -q)
  double circulation = 6.283185307179586;  ///< vortex circulation Gamma [m^2/s], CCW
  double doublet = 6.283185307179586;      ///< doublet strength kappa [m^3/s]
  double separation = 1;  ///< source and sink of one picture sit at x = -/+ this [m]
  double spacing = 0.3;   ///< distance between streamlines [m], > 0
};

/// One elementary flow placed in the plane.
struct FlowElement {
  enum class Kind : std::uint8_t { kUniform, kSource, kVortex, kDoublet };
  Kind kind = Kind::kUniform;
  Vec2d center{0, 0};    ///< [m] (unused for uniform)
  double strength = 0;   ///< U [m/s], q or Gamma [m^2/s], kappa [m^3/s]
  double direction = 0;  ///< uniform flow / doublet axis [rad]
};

/// Names render_flow_svg accepts as terms: source, sink, vortex, spiral, doublet, uniform.
std::vector<std::string> flow_names();

/// Parses "a+b+..." of flow_names() into elements: point elements at the origin, except that
/// a source and a sink in one flow sit at x = -separation and +separation (the Rankine oval
/// of Fig. 3); "spiral" is a source and a vortex at one point (Fig. 1, eq. 7); the doublet
/// is oriented so that uniform+doublet is the flow past a cylinder of radius
/// sqrt(kappa/(2 pi U)). Throws std::invalid_argument naming the valid terms.
std::vector<FlowElement> parse_flow(const std::string& flow, const FlowOptions& options = {});

/// Velocity of the superposed elements at p [m/s] (vpf::flow functions; zero at a centre).
Vec2d flow_velocity(const std::vector<FlowElement>& elements, const Vec2d& p);

/// SVG of a flow: evenly spaced streamlines (RK4), arrowheads, colour by speed (log scale,
/// colour bar), the singular points and the stagnation points, and the dividing streamlines
/// through the stagnation points drawn bold.
std::string render_flow_svg(const std::string& flow, const FlowOptions& options = {});

/// Reads the rows of seed `seed` from robots.csv as vpfsim writes it (strict header, same
/// error format as read_trajectory_csv() of vpf/sim/trajectory.hpp). Rows of a crashed seed
/// (empty metrics) read as 0.
std::vector<RobotResult> read_robots_csv(const std::string& path, std::uint64_t seed);

/// `text` escaped for XML character data and attribute values (& < > " '), as every picture
/// here escapes it (control bytes other than tab and newline dropped). For documents written
/// outside the library (vpfsim's compare charts).
std::string xml_escape(std::string_view text);

}  // namespace vpf::sim
