// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// BM_MapLoad/<n>: load a scenario whose [map] is an n x n map_server map at 0.05 m (PGM + YAML,
// tests/bench/synthetic_map.hpp): read and hash the files, classify, trace and simplify the
// contours, index them for the free-space checks, check the start and goal (issue #22: a
// 4,000 x 4,000 map in <= 5 s). Items = cells.
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "synthetic_map.hpp"

namespace {

namespace fs = std::filesystem;

void BM_MapLoad(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const fs::path dir = fs::temp_directory_path() / ("vpf_map_bench_" + std::to_string(n));
  fs::create_directories(dir);
  std::ofstream(dir / "plant.pgm", std::ios::binary) << vpf::bench::synthetic_plant_pgm(n);
  std::ofstream(dir / "plant.yaml") << "image: plant.pgm\nresolution: 0.05\n"
                                       "origin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const double side = n * vpf::bench::kMapRes;
  const std::string text = "description = \"map load benchmark\"\n[world]\nmin = [0, 0]\nmax = [" +
                           std::to_string(side) + ", " + std::to_string(side) +
                           "]\n[map]\nyaml = \"plant.yaml\"\n[[robots]]\nname = \"R0\"\n"
                           "start = { x = 3, y = 3, theta_deg = 0 }\ngoal = [6, 6]\n";
  const std::string file = (dir / "bench.toml").string();
  std::size_t segments = 0;
  for (auto _ : state) {
    const vpf::sim::Scenario sc = vpf::sim::load_scenario_text(text, file);
    segments = sc.map.data->segment_count();
    benchmark::DoNotOptimize(segments);
  }
  state.counters["segments"] = static_cast<double>(segments);
  state.SetItemsProcessed(state.iterations() * n * n);
  fs::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_MapLoad)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
