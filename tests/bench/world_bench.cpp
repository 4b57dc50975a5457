// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// BM_WorldStep/<robots>: one full control period (sense, control, integrate, clearance) of a
// hall with that many robots in crossing traffic at a fixed density; items = robot-steps, so
// the cost per robot-step at 1,000 robots can be compared with that at 10.
// BM_WorldStepThreads/<threads>: the same at 1,000 robots on that many threads inside the seed.
// BM_SeedMemory/<robots>: peak resident memory of a process holding such a hall.
// BM_BatchSeeds/<jobs>: seeds per second of `vpfsim --scenario narrow_passage` with 1 or 2
// worker processes (wall-clock time: the work happens in the workers).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpf/config.hpp>
#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "run/mission.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

// Robots on a 2 m grid in four crossing flows (a checkerboard of east-, north-, west- and
// south-bound robots, as in a warehouse), a 0.6 m station in every fourth cell's corner. Every
// size has the same density and the same traffic, so the cost per robot-step can be compared
// across sizes: goals are kGoalDistance away and every run is restarted after kWindowTicks
// (untimed), so no robot ever parks (a parked robot skips sensing and would make small, quickly
// finished worlds look cheaper per robot) and no crowd builds up that only large worlds have.
constexpr double kPitch = 2.0;          // grid pitch [m]
constexpr double kGoalDistance = 40.0;  // no goal is reached within the window [m]
constexpr int kWindowTicks = 100;       // 10 s of traffic, then a fresh start

vpf::sim::Scenario crossing_hall(int robots) {
  vpf::sim::Scenario s;
  s.name = "crossing_hall";
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(robots))));
  const double margin = kGoalDistance + kPitch;  // goals stay inside the walls
  const double field = kPitch * side;
  s.world_min = vpf::sim::Vec2d(-margin, -margin);
  s.world_max = vpf::sim::Vec2d(field + margin, field + margin);
  s.control_period = 0.1;
  s.substeps = 5;
  s.termination.t_max = 1e6;
  s.randomization.start_xy = 0;
  s.randomization.start_theta = 0;
  const double kHeading[4] = {0.0, 0.5 * vpf::kPi<double>, vpf::kPi<double>,
                              -0.5 * vpf::kPi<double>};
  for (int i = 0; i < robots; ++i) {
    const int cx = i % side, cy = i / side;
    const double heading = kHeading[(cx % 2) + 2 * (cy % 2)];
    vpf::sim::RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.params = vpf::default_params<double>();
    r.start = vpf::sim::Pose2d{kPitch * cx + 1.0, kPitch * cy + 1.0, heading};
    r.has_goal = true;
    r.goal = vpf::sim::Vec2d(r.start.x + kGoalDistance * std::cos(heading),
                             r.start.y + kGoalDistance * std::sin(heading));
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

void world_step(benchmark::State& state, int robots, int threads) {
  const vpf::sim::Scenario s = crossing_hall(robots);
  vpf::sim::RunOptions o;
  o.record_trajectory = false;
  o.threads = threads;
  // one iteration is a whole window, so every size averages over the same traffic
  for (auto _ : state) {
    state.PauseTiming();
    auto sim = std::make_unique<vpf::sim::Simulation>(s, 1, o);
    state.ResumeTiming();
    for (int tick = 0; tick < kWindowTicks; ++tick) {
      if (!sim->step()) {
        state.SkipWithError("the run ended inside the window");
        return;
      }
    }
    state.PauseTiming();
    sim.reset();  // tearing a world down is not a step either
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * robots * kWindowTicks);
}

void BM_WorldStep(benchmark::State& state) {
  world_step(state, static_cast<int>(state.range(0)), 1);
}

// BM_WorldStepThreads/<threads>: BM_WorldStep/1000 with the seed's sensing, control and radio on
// that many threads (RunOptions::threads); items are robot-steps per wall-clock second.
void BM_WorldStepThreads(benchmark::State& state) {
  world_step(state, 1000, static_cast<int>(state.range(0)));
}

// BM_SeedMemory/<robots>: the peak resident memory [bytes] of a process that sets up that
// crossing hall and steps it for 3 ticks (counter rss_bytes); the growth from 1,000 to 4,000
// robots, over 3,000, is what one more robot costs a worker (issue #21: goal <= 32 kB).
void BM_SeedMemory(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  const vpf::sim::Scenario s = crossing_hall(robots);  // before the fork: in both processes
  double rss = 0;
  for (auto _ : state) {
    const pid_t child = ::fork();
    if (child == 0) {
      vpf::sim::RunOptions o;
      o.record_trajectory = false;
      auto sim = std::make_unique<vpf::sim::Simulation>(s, 1, o);
      for (int tick = 0; tick < 3; ++tick) {
        (void)sim->step();
      }
      std::_Exit(0);
    }
    int status = 0;

    struct rusage usage {};

    if (child < 0 || ::wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
      state.SkipWithError("the measuring process failed");
      return;
    }
    rss = static_cast<double>(usage.ru_maxrss) * 1024.0;  // Linux: kilobytes
  }
  state.counters["rss_bytes"] = rss;
}

void BM_BatchSeeds(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const int seeds = 40;  // enough work per iteration that process start-up is noise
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
BENCHMARK(BM_WorldStepThreads)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SeedMemory)->Arg(1000)->Arg(4000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchSeeds)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

namespace {

// UseRealTime() appends "/real_time" to a benchmark's name; names are a public contract
// ("BM_BatchSeeds/2", issue #9), so the reporters print them without it. The JSON still says
// which clock was used: real_time and cpu_time are both in every entry.
template <class Reporter>
class PlainNames : public Reporter {
 public:
  using Reporter::Reporter;

  void ReportRuns(const std::vector<benchmark::BenchmarkReporter::Run>& runs) override {
    std::vector<benchmark::BenchmarkReporter::Run> plain = runs;
    for (auto& r : plain) {
      r.run_name.time_type.clear();
    }
    Reporter::ReportRuns(plain);
  }
};

// the value of --name=value in argv, or "" (before benchmark::Initialize consumes them)
std::string flag(int argc, char** argv, const std::string& name) {
  const std::string prefix = "--" + name + "=";
  std::string value;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(prefix, 0) == 0) {
      value = a.substr(prefix.size());
    }
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string format = flag(argc, argv, "benchmark_format");
  const std::string out = flag(argc, argv, "benchmark_out");
  const std::string out_format = flag(argc, argv, "benchmark_out_format");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  PlainNames<benchmark::ConsoleReporter> console;
  PlainNames<benchmark::JSONReporter> json_display;
  // (the deprecated CSV format is not offered)
  benchmark::BenchmarkReporter* display =
      format == "json" ? static_cast<benchmark::BenchmarkReporter*>(&json_display) : &console;
  PlainNames<benchmark::JSONReporter> json_file;
  PlainNames<benchmark::ConsoleReporter> console_file;
  benchmark::BenchmarkReporter* file = nullptr;  // only with --benchmark_out (else an error)
  if (!out.empty()) {
    file = out_format == "console" ? static_cast<benchmark::BenchmarkReporter*>(&console_file)
                                   : &json_file;
  }
  benchmark::RunSpecifiedBenchmarks(display, file);
  benchmark::Shutdown();
  return 0;
}
