// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// BM_WorldStep/<robots>: one full control period (sense, control, integrate, clearance) of a
// hall with that many robots in crossing traffic; items = robot-steps, so the cost per
// robot-step at 1,000 robots can be compared with that at 10.
// BM_BatchSeeds/<jobs>: seeds per second of `vpfsim --scenario narrow_passage` with 1 or 2
// worker processes (wall-clock time: the work happens in the workers).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "mission.hpp"

namespace {

// robots on a 2 m grid heading for the mirrored cell (every path crosses the centre),
// a 1 x 1 m station in every fourth cell's corner
vpf::sim::Scenario crossing_hall(int robots) {
  vpf::sim::Scenario s;
  s.name = "crossing_hall";
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots))));
  const double size = 2.0 * side + 2.0;
  s.world_min = vpf::sim::Vec2d(0, 0);
  s.world_max = vpf::sim::Vec2d(size, size);
  s.control_period = 0.1;
  s.substeps = 5;
  s.termination.t_max = 1e6;
  s.randomization.start_xy = 0;
  s.randomization.start_theta = 0;
  for (int i = 0; i < robots; ++i) {
    const int cx = i % side, cy = i / side;
    vpf::sim::RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.params = vpf::default_params<double>();
    r.start = vpf::sim::Pose2d{2.0 + 2.0 * cx, 2.0 + 2.0 * cy, 0.0};
    r.has_goal = true;
    r.goal = vpf::sim::Vec2d(size - r.start.x, size - r.start.y);
    s.robots.push_back(r);
    if (i % 4 == 0) {
      vpf::sim::Station st;
      st.name = "S" + std::to_string(i);
      st.shape.kind = vpf::sim::Shape::Kind::kBox;
      st.shape.center = vpf::sim::Vec2d(r.start.x + 1.0, r.start.y + 1.0);
      st.shape.half_extents = vpf::sim::Vec2d(0.3, 0.3);
      s.stations.push_back(st);
    }
  }
  return s;
}

void BM_WorldStep(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  const vpf::sim::Scenario s = crossing_hall(robots);
  vpf::sim::RunOptions o;
  o.record_trajectory = false;
  auto sim = std::make_unique<vpf::sim::Simulation>(s, 1, o);
  for (int i = 0; i < 3; ++i) {
    (void)sim->step();  // warm-up: first contacts, buffers
  }
  for (auto _ : state) {
    if (!sim->step()) {
      state.PauseTiming();
      sim = std::make_unique<vpf::sim::Simulation>(s, 1, o);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations() * robots);
}

void BM_BatchSeeds(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const int seeds = 8;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vpf_bench_batch_" + std::to_string(jobs));
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    const std::string cmd =
        std::string(VPFSIM_EXE) +
        " --scenario narrow_passage --no-trajectories --quiet --seeds 0:" + std::to_string(seeds) +
        " --jobs " + std::to_string(jobs) + " --out " + dir.string() + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("vpfsim failed");
      break;
    }
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * seeds);
}

}  // namespace

BENCHMARK(BM_WorldStep)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchSeeds)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
