// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Zero heap allocations per step: a replaced global operator new counts every allocation.
#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>

#include "test_world.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// NOLINTBEGIN(cppcoreguidelines-no-malloc)
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}

// GCC 12 inlines these into the test body and then takes the replaced operator new's malloc
// for the library's: -Wmismatched-new-delete is a false positive here
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept {
  std::free(p);
}

void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// NOLINTEND(cppcoreguidelines-no-malloc)

namespace vpf {
namespace {

TEST(NoAlloc, StepsAllocateNothing) {
  const auto walls = testing::trap("U3");
  RayScan<double, 360> scan;
  testing::scan_at(Pose2<double>{4.5, 0.3, 0.2}, walls, {testing::Disc{5, 1, 0.25, 3}}, scan);
  GoalController<double, 360> goal;
  Params<double> dwa = default_params<double>(), vfh = dwa, orca = dwa;
  dwa.method = Method::kDwa;
  vfh.method = Method::kVfh;
  orca.method = Method::kOrca;
  GoalController<double, 360> goal_dwa(dwa), goal_vfh(vfh), goal_orca(orca);
  const std::array<NeighbourState<double>, 2> near = {
      NeighbourState<double>{3, Vec2<double>(5, 1), Vec2<double>(-0.2, 0), 0.25},
      NeighbourState<double>{4, Vec2<double>(6, -1), Vec2<double>(0, 0.3), 0.25}};
  Params<float> dwa_follower = default_follower_params<float>();
  dwa_follower.method = Method::kDwa;
  FollowerController<float, 360> follower_dwa(dwa_follower);
  FollowerController<float, 360> follower;
  RayScan<float, 360> scan_f;
  testing::scan_at(Pose2<float>{4.5f, 0.3f, 0.2f}, walls, {}, scan_f);
  LeaderObservation<float> z;
  z.visible = true;
  z.range = 1.2f;
  z.bearing = 0.3f;
  const long before = g_allocations.load();
  for (int i = 0; i < 200; ++i) {
    Command<double> c;
    (void)goal.step(Pose2<double>{4.5, 0.3, 0.2}, Vec2<double>(9, 0), scan, 0.1, c);
    (void)goal_dwa.step(Pose2<double>{4.5, 0.3, 0.2}, Vec2<double>(9, 0), scan, 0.1, c);
    (void)goal_vfh.step(Pose2<double>{4.5, 0.3, 0.2}, Vec2<double>(9, 0), scan, 0.1, c);
    (void)goal_orca.step(Pose2<double>{4.5, 0.3, 0.2}, Vec2<double>(9, 0), scan,
                         Neighbours<double>{near.data(), 2}, 0.1, c);
    Command<float> cf;
    (void)follower.step(Pose2<float>{4.5f, 0.3f, 0.2f}, z, FormationSlot<float>{}, scan_f, 0.1f,
                        cf);
    (void)follower_dwa.step(Pose2<float>{4.5f, 0.3f, 0.2f}, z, FormationSlot<float>{}, scan_f, 0.1f,
                            cf);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // the counter works: a vector allocates
  {
    std::vector<int> v(10);
    (void)v;
  }
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace vpf
