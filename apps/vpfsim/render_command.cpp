// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// `vpfsim render` (one seed of a run: figure or animation) and `vpfsim field` (a command field
/// or an elementary flow), and the picture of a run's first seed.

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vpf/sim/render.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "commands.hpp"
#include "picture.hpp"
#include "seeds.hpp"

namespace vpfsim::cli {

/// The scenario a run directory was made from: reloaded from its manifest (argument,
/// overrides, controller) and checked against the recorded hash.
vpf::sim::Scenario scenario_of_run(const path& dir) {
  const auto text = vpfsim::read_file(dir / "manifest.json");
  if (!text) {
    throw vpfsim::UsageError("--run " + dir.string() + ": no manifest.json (not a vpfsim run?)");
  }
  const auto m = vpfsim::json_parse(*text);
  const vpfsim::Json* sc = vpfsim::json_find(m, "scenario");
  const auto source = vpfsim::json_string(sc, "source");
  const auto hash = vpfsim::json_string(sc, "hash");
  if (!source || !hash) {
    throw vpfsim::UsageError("--run " + dir.string() + ": manifest.json has no scenario");
  }
  std::vector<std::pair<std::string, std::string>> overrides;
  if (const vpfsim::Json* ov = vpfsim::json_find(m, "overrides"); ov != nullptr && ov->is_array()) {
    for (const auto& o : *ov) {
      const auto k = vpfsim::json_string(o, "key");
      const auto v = vpfsim::json_string(o, "value");
      if (k && v) {
        overrides.emplace_back(*k, *v);
      }
    }
  }
  const auto ctl = vpfsim::json_string(m, "controller");
  vpf::sim::Scenario s = vpf::sim::load_scenario(*source, overrides, ctl.value_or(""));
  if (vpfsim::fnv1a64(vpf::sim::canonical_text(s)) != *hash) {
    std::cerr << "vpfsim: warning: " << *source
              << " changed since the run; the picture shows the scenario as it is now\n";
  }
  return s;
}

/// DIR/pictures/seed_NNNNNN.svg of one seed of a run (trajectory and robots rows from DIR).
std::string seed_picture(const vpf::sim::Scenario& sc, const path& dir, std::uint64_t seed) {
  const path traj = vpfsim::existing_trajectory(dir, seed);
  if (!vpfsim::fs::exists(traj)) {
    throw vpfsim::UsageError(traj.string() + " does not exist (run without --no-trajectories?)");
  }
  vpf::sim::RenderOptions o;
  o.seed = seed;
  // a procedural family's walls and robots are the seed's own
  return vpf::sim::render_trajectories_svg(
      vpf::sim::scenario_for_seed(sc, seed), vpf::sim::read_trajectory_csv(traj.string()),
      vpf::sim::read_robots_csv((dir / "robots.csv").string(), seed), o);
}

int render_command(const RenderArgs& a) {
  // the format from the name, before anything is read, drawn or written
  const vpfsim::PictureFormat format = vpfsim::picture_format(a.out, a.animate);
  const bool video = vpfsim::is_video(format);
  if (!video && (a.fps != 0 || a.width != 0)) {
    throw vpfsim::UsageError("--fps and --width make a video: --animate --out NAME.mp4 or .gif");
  }
  if (!a.animate && a.speed != 0) {
    throw vpfsim::UsageError("--speed is the playback speed of an animation: add --animate");
  }
  if (a.speed != 0 && !(a.speed > 0 && a.speed <= 1000)) {
    throw vpfsim::UsageError("--speed must be in (0, 1000] simulated seconds per second");
  }
  if (a.fps != 0 && !(a.fps >= 1 && a.fps <= 60)) {
    throw vpfsim::UsageError("--fps must be in [1, 60]");
  }
  if (a.width != 0 && (a.width < 64 || a.width > 3840 || a.width % 2 != 0)) {
    throw vpfsim::UsageError("--width must be an even number of px in [64, 3840]");
  }
  const path dir(a.run);
  const vpf::sim::Scenario sc = scenario_of_run(dir);
  std::uint64_t seed = 0;
  if (!a.seed.empty()) {
    const auto s = vpfsim::parse_u64(a.seed);
    if (!s) {
      throw vpfsim::UsageError("--seed '" + a.seed + "' is not a seed (a non-negative integer)");
    }
    seed = *s;
  } else {
    // the smallest seed that has a trajectory (by number: seed_1000000 comes after
    // seed_999999, and a seed of more than 6 digits keeps all of them)
    const std::vector<std::uint64_t> seeds = vpfsim::trajectory_seeds(dir);
    if (seeds.empty()) {
      throw vpfsim::UsageError(a.run + " has no trajectories (run without --no-trajectories)");
    }
    seed = seeds.front();
  }
  std::string doc;
  if (a.animate) {
    const vpf::sim::Scenario seeded = vpf::sim::scenario_for_seed(sc, seed);
    const auto traj =
        vpf::sim::read_trajectory_csv(vpfsim::existing_trajectory(dir, seed).string());
    const auto robots = vpf::sim::read_robots_csv((dir / "robots.csv").string(), seed);
    vpf::sim::RenderOptions o;
    o.seed = seed;
    o.rays = a.rays;
    if (a.speed > 0) {
      o.playback_speed = a.speed;
    }
    if (video) {
      // one frame per video frame: the playback speed spread over the frames per second
      vpfsim::VideoOptions vo;
      vo.fps = a.fps > 0 ? a.fps : vo.fps;
      vo.width_px = a.width > 0 ? a.width : vo.width_px;
      o.frame_interval_s = o.playback_speed / vo.fps;
      const int frames = vpfsim::write_video(a.out, format, vo, [&](const auto& sink) {
        return vpf::sim::render_video_frames(seeded, traj, robots, o, sink);
      });
      std::cout << a.out << " (" << frames << " frames at " << vo.fps << " fps)\n";
      return kExitOk;
    }
    doc = format == vpfsim::PictureFormat::kHtml
              ? vpf::sim::render_animation_html(seeded, traj, robots, o)
              : vpf::sim::render_animation_svg(seeded, traj, robots, o);
  } else {
    doc = seed_picture(sc, dir, seed);
  }
  vpfsim::write_picture(a.out, doc, format);
  std::cout << a.out << "\n";
  return kExitOk;
}

int field_command(const FieldArgs& a) {
  const vpfsim::PictureFormat format = vpfsim::picture_format(a.out, false);
  if (a.scenario.empty() == a.flow.empty()) {
    throw vpfsim::UsageError("field takes exactly one of --scenario NAME and --flow NAME");
  }
  std::string doc;
  if (!a.flow.empty()) {
    try {
      doc = vpf::sim::render_flow_svg(a.flow);
    } catch (const std::invalid_argument& e) {
      throw vpfsim::UsageError(std::string("--flow: ") + e.what());
    }
  } else {
    const auto overrides = parse_sets(a.sets);
    // a procedural family: the layout of seed 0
    const vpf::sim::Scenario sc =
        vpf::sim::scenario_for_seed(vpf::sim::load_scenario(a.scenario, overrides), 0);
    if (a.robot < 0 || a.robot >= static_cast<int>(sc.robots.size())) {
      throw vpfsim::UsageError("--robot must be in 0.." + std::to_string(sc.robots.size() - 1));
    }
    if (!(a.cell_m > 0.01) || !std::isfinite(a.cell_m)) {
      throw vpfsim::UsageError("--cell must be a finite spacing above 0.01 m");
    }
    if (!std::isfinite(a.time_s) || a.time_s < 0) {
      throw vpfsim::UsageError("--time must be a finite time >= 0 s");
    }
    vpf::sim::FieldOptions o;
    o.cell_m = a.cell_m;
    doc = vpf::sim::render_field_svg(sc, a.robot, a.time_s, o);
  }
  vpfsim::write_picture(a.out, doc, format);
  std::cout << a.out << "\n";
  return kExitOk;
}

}  // namespace vpfsim::cli
