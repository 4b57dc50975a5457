// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// BM_ScanBox2D/<rays>: one full-circle laser scan by per-ray World::cast (b2World::RayCast
// with a closest-hit callback); BM_ScanFast/<rays>: the same scans by FastScanner. The
// reference world is a 60 m x 40 m warehouse with 300 stations (boxes, every fifth rotated)
// and 50 robots in the aisles; each iteration scans from the next robot (5 m range, its own
// disc ignored). Items = rays, so items/s of the two can be compared directly.
// BM_ScanFastJitter/<rays>: BM_ScanFast with new (noisy) ray angles every scan;
// BM_ScanUpdateStatic / BM_ScanSetStatic: refreshing one moved shape / all shapes.
// BM_ScanFastMap/<rays>: BM_ScanFast in a traced floor plan (issue #22): a 100 m x 100 m
// synthetic plant (tests/bench/synthetic_map.hpp, 2,000 x 2,000 cells) of walls with doors and
// 900 round pillars, tens of thousands of segments, 50 robots; the same range and rays.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpf/sim/scenario.hpp>

#include "map/trace.hpp"
#include "synthetic_map.hpp"
#include "world/fast_scan.hpp"
#include "world/world.hpp"

namespace {

using vpf::sim::Vec2d;

constexpr double kPiD = 3.141592653589793;
constexpr double kRange = 5.0;
constexpr int kRobots = 50;

vpf::sim::Scenario warehouse() {
  vpf::sim::Scenario s;
  s.name = "bench_warehouse";
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(60, 40);
  // 20 x 15 stations on a 3 m x 2.5 m pitch
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i < 20; ++i) {
      vpf::sim::Station st;
      st.name = "st" + std::to_string(j) + "_" + std::to_string(i);
      st.shape.kind = vpf::sim::Shape::Kind::kBox;
      st.shape.center = Vec2d(1.5 + 3.0 * i, 1.5 + 2.5 * j);
      st.shape.half_extents = Vec2d(0.6, 0.4);
      st.shape.angle = (i + j) % 5 == 0 ? 0.3 : 0.0;
      s.stations.push_back(st);
    }
  }
  // robots on distinct aisle points between the stations
  std::mt19937_64 gen(9);
  std::vector<int> slots(std::size_t{19} * 15);
  for (std::size_t k = 0; k < slots.size(); ++k) {
    slots[k] = static_cast<int>(k);
  }
  std::shuffle(slots.begin(), slots.end(), gen);
  std::uniform_real_distribution<double> heading(-kPiD, kPiD);
  for (int r = 0; r < kRobots; ++r) {
    const int slot = slots[static_cast<std::size_t>(r)];
    vpf::sim::RobotSpec spec;
    spec.name = "r" + std::to_string(r);
    const int column = slot % 19;
    const int row = slot / 19;  // integer: the aisle row
    spec.start = vpf::sim::Pose2d{3.0 + 3.0 * column, 1.5 + 2.5 * row, heading(gen)};
    spec.params.radius = 0.25;
    s.robots.push_back(spec);
  }
  return s;
}

vpf::sim::Scenario plant_map_world() {
  constexpr int kCells = 2000;
  vpf::sim::Scenario s;
  s.name = "bench_plant_map";
  s.world_min = Vec2d(0, 0);
  s.world_max = Vec2d(kCells * vpf::bench::kMapRes, kCells * vpf::bench::kMapRes);
  vpf::sim::map::GrayImage img;
  img.width = img.height = kCells;
  img.pixels = vpf::bench::synthetic_plant(kCells);
  s.map.kind = vpf::sim::MapSpec::Kind::kImage;
  s.map.resolution = vpf::bench::kMapRes;
  s.map.tolerance = 0.5 * vpf::bench::kMapRes;
  s.map.draw_image = false;
  s.map.data = vpf::sim::map::build_grid_map(img, s.map, s.world_min, s.world_max);
  // one robot per bay, between four pillars
  std::mt19937_64 gen(9);
  std::uniform_real_distribution<double> heading(-kPiD, kPiD);
  for (int r = 0; r < kRobots; ++r) {
    vpf::sim::RobotSpec spec;
    spec.name = "r" + std::to_string(r);
    spec.start = vpf::sim::Pose2d{(r % 10) * 10.0 + 3.0, (r / 10) * 10.0 + 3.0, heading(gen)};
    spec.params.radius = 0.25;
    s.robots.push_back(spec);
  }
  return s;
}

std::vector<double> laser_angles(int n) {
  std::vector<double> a(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    a[static_cast<std::size_t>(k)] = -kPiD + (k + 0.5) * 2 * kPiD / n;
  }
  return a;
}

void BM_ScanBox2D(benchmark::State& state) {
  const int rays = static_cast<int>(state.range(0));
  const vpf::sim::World world(warehouse());
  const std::vector<double> angles = laser_angles(rays);
  std::vector<double> range(static_cast<std::size_t>(rays));
  int robot = 0;
  for (auto _ : state) {
    const vpf::sim::Pose2d& pose = world.robot_pose(robot);
    for (int k = 0; k < rays; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const vpf::sim::RayHit h =
          world.cast(pose.position(), vpf::unit(pose.theta + angles[uk]), kRange, robot);
      range[uk] = h.range;
    }
    benchmark::DoNotOptimize(range.data());
    benchmark::ClobberMemory();
    robot = (robot + 1) % kRobots;
  }
  state.SetItemsProcessed(state.iterations() * rays);
}

void scan_fast(benchmark::State& state, const vpf::sim::World& world) {
  const int rays = static_cast<int>(state.range(0));
  vpf::sim::FastScanner scanner;
  scanner.set_static(world.geoms(), world.scan_cell());
  std::vector<Vec2d> centres(kRobots);
  std::vector<double> radii(kRobots);
  const std::vector<double> angles = laser_angles(rays);
  std::vector<double> range(static_cast<std::size_t>(rays));
  std::vector<vpf::HitClass> hit(static_cast<std::size_t>(rays));
  std::vector<std::int32_t> id(static_cast<std::size_t>(rays));
  const vpf::sim::FastScanOut out{range.data(), hit.data(), id.data(), nullptr};
  int robot = 0;
  for (auto _ : state) {
    if (robot == 0) {
      // once per tick: the robots' discs (included in the timing, amortised over the scans)
      for (int i = 0; i < kRobots; ++i) {
        centres[static_cast<std::size_t>(i)] = world.robot_pose(i).position();
        radii[static_cast<std::size_t>(i)] = world.robot_radius(i);
      }
      scanner.set_robots(centres, radii);
    }
    const vpf::sim::Pose2d& pose = world.robot_pose(robot);
    scanner.scan(pose.position(), pose.theta, angles.data(), rays, kRange, robot, out);
    benchmark::DoNotOptimize(range.data());
    benchmark::ClobberMemory();
    robot = (robot + 1) % kRobots;
  }
  state.SetItemsProcessed(state.iterations() * rays);
}

void BM_ScanFast(benchmark::State& state) {
  scan_fast(state, vpf::sim::World(warehouse()));
}

void BM_ScanFastMap(benchmark::State& state) {
  const vpf::sim::World world(plant_map_world());
  state.counters["segments"] = static_cast<double>(world.geoms().size());
  scan_fast(state, world);
}

void BM_ScanFastJitter(benchmark::State& state) {
  // angle noise: every scan has new ray angles, so their unit vectors are recomputed
  const int rays = static_cast<int>(state.range(0));
  const vpf::sim::World world(warehouse());
  vpf::sim::FastScanner scanner;
  scanner.set_static(world.geoms());
  std::vector<Vec2d> centres;
  std::vector<double> radii;
  for (int i = 0; i < kRobots; ++i) {
    centres.push_back(world.robot_pose(i).position());
    radii.push_back(world.robot_radius(i));
  }
  scanner.set_robots(centres, radii);
  // 64 noisy copies of the ray set, drawn outside the timed loop
  const std::vector<double> nominal = laser_angles(rays);
  std::mt19937_64 gen(1);
  std::normal_distribution<double> jitter(0.0, 0.002);
  std::vector<std::vector<double>> sets(64, nominal);
  for (auto& set : sets) {
    for (double& a : set) {
      a += jitter(gen);
    }
  }
  std::vector<double> range(static_cast<std::size_t>(rays));
  const vpf::sim::FastScanOut out{range.data(), nullptr, nullptr, nullptr};
  int robot = 0;
  std::size_t set = 0;
  for (auto _ : state) {
    const vpf::sim::Pose2d& pose = world.robot_pose(robot);
    scanner.scan(pose.position(), pose.theta, sets[set].data(), rays, kRange, robot, out);
    set = (set + 1) % sets.size();
    benchmark::DoNotOptimize(range.data());
    benchmark::ClobberMemory();
    robot = (robot + 1) % kRobots;
  }
  state.SetItemsProcessed(state.iterations() * rays);
}

void BM_ScanUpdateStatic(benchmark::State& state) {
  // a world event: one station moves (World::move_obstacle), the scanner re-reads it
  vpf::sim::World world(warehouse());
  vpf::sim::FastScanner scanner;
  scanner.set_static(world.geoms());
  const std::string name = "st7_10";
  const Vec2d home = world.obstacle_shape(name)->center;
  int index = -1;  // its index in World::geoms()
  for (std::size_t i = 0; i < world.geoms().size(); ++i) {
    if (world.geoms()[i].center == home) {
      index = static_cast<int>(i);
    }
  }
  int flip = 0;
  for (auto _ : state) {
    state.PauseTiming();
    world.move_obstacle(name, home + Vec2d(0.0, 0.1 * (flip ^= 1)));
    state.ResumeTiming();
    benchmark::DoNotOptimize(scanner.update_static(world.geoms(), index));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ScanSetStatic(benchmark::State& state) {
  // the full rebuild (set_static) of the reference world's 304 shapes
  const vpf::sim::World world(warehouse());
  vpf::sim::FastScanner scanner;
  for (auto _ : state) {
    scanner.set_static(world.geoms());
    benchmark::DoNotOptimize(scanner.static_count());
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_ScanBox2D)->Arg(64)->Arg(360)->Arg(1024);
BENCHMARK(BM_ScanFast)->Arg(64)->Arg(360)->Arg(1024);
BENCHMARK(BM_ScanFastMap)->Arg(360);
BENCHMARK(BM_ScanFastJitter)->Arg(360);
BENCHMARK(BM_ScanUpdateStatic);
BENCHMARK(BM_ScanSetStatic);
BENCHMARK_MAIN();
