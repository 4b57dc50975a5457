// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The memory mode's map (vpf/local_map.hpp, method.md §2.9): what a scan writes, the
// wavefront's way round what was seen, scrolling, and the goal controller that steers by it.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>
#include <vpf/local_map.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

using testing::box_walls;
using testing::scan_at;
using testing::Segment;

template <class T>
class LocalMapTyped : public ::testing::Test {};

TYPED_TEST_SUITE(LocalMapTyped, testing::Scalars, testing::ScalarNames);

template <class T>
struct Memory {
  LocalMap<T, 128> map;
  typename LocalMap<T, 128>::Scratch scratch;

  Memory() { map.set_cell_size(T(0.1)); }
};

template <class T>
void look(LocalMap<T, 128>& map, const Pose2<T>& pose, const std::vector<Segment>& segs,
          const std::vector<testing::Disc>& discs = {}) {
  RayScan<T, 360> scan;
  scan_at(pose, segs, discs, scan);
  map.integrate(pose, scan);
}

TYPED_TEST(LocalMapTyped, AScanWritesItsWallsAndNotTheRobotsItSees) {
  using T = TypeParam;
  auto m = std::make_unique<Memory<T>>();
  const std::vector<Segment> room = box_walls(-2, 2, -2, 2);
  look(m->map, Pose2<T>{T(0), T(0), T(0)}, room, {{1.0, 0.0, 0.25, 7}});
  // the cell a return falls in is occupied (the wall's surface is its edge)
  EXPECT_TRUE(m->map.occupied(Vec2<T>(T(2.0), T(0.5))));
  EXPECT_TRUE(m->map.occupied(Vec2<T>(T(-0.5), T(-2.0))));
  EXPECT_FALSE(m->map.occupied(Vec2<T>(T(0.5), T(0.5))));
  EXPECT_FALSE(m->map.occupied(Vec2<T>(T(0.76), T(0))));  // the robot's near side
}

TYPED_TEST(LocalMapTyped, TheWayLeadsRoundAWallItHasSeenAndStraightWhereNothingIs) {
  using T = TypeParam;
  auto m = std::make_unique<Memory<T>>();
  // a wall across the straight line, longer below it than above
  const std::vector<Segment> wall{{2, -3, 2, 1}};
  const Vec2<T> x(T(0), T(0));
  const Vec2<T> goal(T(4), T(0));
  look(m->map, Pose2<T>{x.x(), x.y(), T(0)}, wall);
  const MapGuide<T> g = m->map.guide(x, x, goal, T(0.25), T(3), m->scratch);
  ASSERT_TRUE(g.valid);
  EXPECT_TRUE(g.detour);
  EXPECT_GT(g.direction.y(), T(0.3));  // over the short end
  EXPECT_GT(g.cost, T(4.5));           // longer than the straight 4 m
  auto empty = std::make_unique<Memory<T>>();
  look(empty->map, Pose2<T>{x.x(), x.y(), T(0)}, {});
  const MapGuide<T> free = empty->map.guide(x, x, goal, T(0.25), T(3), empty->scratch);
  ASSERT_TRUE(free.valid);
  EXPECT_FALSE(free.detour);
  EXPECT_GT(free.direction.x(), T(0.99));
}

// The wavefront has no local minimum: a point that only ever steps along the guide's
// direction, looking as it goes, gets out of a U it starts in the bottom of, to a goal behind.
TYPED_TEST(LocalMapTyped, DescendingTheWayLeavesAUTrapWithoutAMinimum) {
  using T = TypeParam;
  auto m = std::make_unique<Memory<T>>();
  const std::vector<Segment> u{{6, -1.5, 6, 1.5}, {3, 1.5, 6, 1.5}, {3, -1.5, 6, -1.5}};
  Vec2<T> x(T(5), T(0.2));
  const Vec2<T> goal(T(9), T(0));
  bool reached = false;
  for (int k = 0; k < 400 && !reached; ++k) {
    look(m->map, Pose2<T>{x.x(), x.y(), T(0)}, u);
    const MapGuide<T> g = m->map.guide(x, x, goal, T(0.25), T(3), m->scratch);
    ASSERT_TRUE(g.valid) << "at " << x.transpose();
    const Vec2<T> step = g.detour ? g.direction : Vec2<T>((goal - x).normalized());
    x += T(0.1) * step;
    for (const Segment& s : u) {
      // (a point: the way keeps the inflation off the walls, less the cells it cuts corners by)
      ASSERT_GT(testing::seg_distance(double(x.x()), double(x.y()), s), 0.05) << x.transpose();
    }
    reached = (goal - x).norm() < T(0.2);
  }
  EXPECT_TRUE(reached) << "ended at " << x.transpose();
}

TYPED_TEST(LocalMapTyped, ScrollingForgetsWhatFallsBehindTheMap) {
  using T = TypeParam;
  auto m = std::make_unique<Memory<T>>();
  const std::vector<Segment> post{{0.5, -0.5, 0.5, 0.5}};
  look(m->map, Pose2<T>{T(0), T(0), T(0)}, post);
  ASSERT_TRUE(m->map.occupied(Vec2<T>(T(0.52), T(0))));
  // 5 m on, the post is still on the 12.8 m map; 10 m on, it has scrolled off
  look(m->map, Pose2<T>{T(-5), T(0), T(0)}, {});
  EXPECT_TRUE(m->map.occupied(Vec2<T>(T(0.52), T(0))));
  look(m->map, Pose2<T>{T(-10), T(0), T(0)}, {});
  EXPECT_FALSE(m->map.occupied(Vec2<T>(T(0.52), T(0))));
  // ... and coming back, the cells it returns to are unknown, not the old ones
  look(m->map, Pose2<T>{T(0), T(3), T(0)}, {});
  EXPECT_FALSE(m->map.occupied(Vec2<T>(T(0.52), T(0))));
}

TYPED_TEST(LocalMapTyped, AWalledInRobotHasNoWay) {
  using T = TypeParam;
  auto m = std::make_unique<Memory<T>>();
  const Vec2<T> x(T(0), T(0));
  look(m->map, Pose2<T>{x.x(), x.y(), T(0)}, box_walls(-1, 1, -1, 1));
  EXPECT_FALSE(m->map.guide(x, x, Vec2<T>(T(4), T(0)), T(0.25), T(3), m->scratch).valid);
  // a goal inside the same box is reached
  EXPECT_TRUE(m->map.guide(x, x, Vec2<T>(T(0.5), T(0.5)), T(0.25), T(3), m->scratch).valid);
}

// In the deep U of method.md §6.2 the reactive law stalls in the bottom and the escape has to
// follow the walls out; the memory sees the bottom and leads round before a trap is detected.
TYPED_TEST(LocalMapTyped, TheControllerWithMemoryLeavesTheDeepUWithoutCirculating) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  p.memory = true;
  auto ctl = std::make_unique<GoalController<T>>(p);
  auto m = std::make_unique<Memory<T>>();
  ctl->attach_memory(m->map, m->scratch);
  const auto res =
      testing::run_goal(*ctl, Pose2<double>{0, 0, 0}, Vec2<double>(9, 0), testing::trap("U3"), 120);
  EXPECT_TRUE(res.delivered);
  EXPECT_EQ(res.circulation_episodes, 0);
  EXPECT_GT(res.min_clearance, 0.05);
  // without the map the same controller circulates
  p.memory = false;
  auto plain = std::make_unique<GoalController<T>>(p);
  const auto base = testing::run_goal(*plain, Pose2<double>{0, 0, 0}, Vec2<double>(9, 0),
                                      testing::trap("U3"), 120);
  EXPECT_GE(base.circulation_episodes, 1);
}

TYPED_TEST(LocalMapTyped, WithoutAMapTheMemoryParameterChangesNothing) {
  using T = TypeParam;
  Params<T> p = default_params<T>();
  auto a = std::make_unique<GoalController<T>>(p);
  p.memory = true;
  auto b = std::make_unique<GoalController<T>>(p);
  const auto ra =
      testing::run_goal(*a, Pose2<double>{0, 0, 0}, Vec2<double>(9, 0), testing::trap("U2"), 60);
  const auto rb =
      testing::run_goal(*b, Pose2<double>{0, 0, 0}, Vec2<double>(9, 0), testing::trap("U2"), 60);
  EXPECT_EQ(ra.time, rb.time);
  EXPECT_EQ(ra.final_pose.x, rb.final_pose.x);
  EXPECT_EQ(ra.final_pose.y, rb.final_pose.y);
}

}  // namespace
}  // namespace vpf
