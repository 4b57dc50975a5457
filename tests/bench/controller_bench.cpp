// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// BM_ControllerStep/<rays> (double) and BM_ControllerStepFloat/<rays>: one VP controller
// step with a wall, a corner and a robot in view. BM_ControllerStepDwa/<rays> and
// BM_ControllerStepVfh/<rays>: the same step of the DWA and VFH+ baselines (issue #23), and
// BM_ControllerStepOrca/<rays> of ORCA, told of the robot in view and of four more farther off
// by radio, to be read next to BM_ControllerStep/360. BM_ControllerStepMemory/360: the VP step
// with the memory mode (method.md §2.9) on its 128 x 128 map, the U's bottom across the line to
// the goal (every tick writes the scan and runs the wavefront). Items = controller steps.
#include <array>
#include <memory>

#include <benchmark/benchmark.h>

#include <vpf/controller.hpp>

#include "../core/test_world.hpp"

namespace {

template <class T, int N>
void controller_step(benchmark::State& state, vpf::Method method = vpf::Method::kVelocityPotential,
                     bool memory = false) {
  const int rays = static_cast<int>(state.range(0));
  const auto walls = vpf::testing::trap("U3");
  const vpf::Pose2<T> pose{T(4.6), T(0.4), T(0.3)};
  vpf::RayScan<T, N> scan;
  vpf::testing::scan_at(pose, walls, {vpf::testing::Disc{5.2, 0.9, 0.25, 1}}, scan, rays);
  vpf::Params<T> params = vpf::default_params<T>();
  params.method = method;
  params.memory = memory;
  vpf::GoalController<T, N> ctl(params);
  using Ctl = vpf::GoalController<T, N>;
  const auto map = std::make_unique<typename Ctl::Map>();
  const auto map_work = std::make_unique<typename Ctl::MapWork>();
  ctl.attach_memory(*map, *map_work);
  const vpf::Vec2<T> goal(T(9), T(0));
  vpf::Command<T> cmd;
  // the robot in the scan (id 1) and four more within ORCA's reach; only kOrca reads them
  const std::array<vpf::NeighbourState<T>, 5> near = {
      vpf::NeighbourState<T>{1, vpf::Vec2<T>(T(5.2), T(0.9)), vpf::Vec2<T>(T(-0.2), T(0)), T(0.25)},
      vpf::NeighbourState<T>{2, vpf::Vec2<T>(T(6.5), T(1.5)), vpf::Vec2<T>(T(0), T(-0.3)), T(0.25)},
      vpf::NeighbourState<T>{3, vpf::Vec2<T>(T(3.0), T(-1.0)), vpf::Vec2<T>(T(0.3), T(0)), T(0.25)},
      vpf::NeighbourState<T>{4, vpf::Vec2<T>(T(6.0), T(-0.5)), vpf::Vec2<T>(T(0), T(0)), T(0.25)},
      vpf::NeighbourState<T>{5, vpf::Vec2<T>(T(4.0), T(1.8)), vpf::Vec2<T>(T(0.2), T(0.2)),
                             T(0.25)}};
  const vpf::Neighbours<T> neighbours{near.data(), static_cast<int>(near.size())};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ctl.step(pose, goal, scan, neighbours, T(0.1), cmd));
    benchmark::DoNotOptimize(cmd);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ControllerStep(benchmark::State& state) {
  controller_step<double, 360>(state);
}

void BM_ControllerStepFloat(benchmark::State& state) {
  controller_step<float, 360>(state);
}

void BM_ControllerStepDwa(benchmark::State& state) {
  controller_step<double, 360>(state, vpf::Method::kDwa);
}

void BM_ControllerStepVfh(benchmark::State& state) {
  controller_step<double, 360>(state, vpf::Method::kVfh);
}

void BM_ControllerStepOrca(benchmark::State& state) {
  controller_step<double, 360>(state, vpf::Method::kOrca);
}

void BM_ControllerStepMemory(benchmark::State& state) {
  controller_step<double, 360>(state, vpf::Method::kVelocityPotential, true);
}

}  // namespace

BENCHMARK(BM_ControllerStep)->Arg(64)->Arg(360);
BENCHMARK(BM_ControllerStepDwa)->Arg(360);
BENCHMARK(BM_ControllerStepVfh)->Arg(360);
BENCHMARK(BM_ControllerStepOrca)->Arg(360);
BENCHMARK(BM_ControllerStepMemory)->Arg(360);
BENCHMARK(BM_ControllerStepFloat)->Arg(64)->Arg(360);
BENCHMARK_MAIN();
