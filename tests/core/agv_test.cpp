// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <cmath>

#include <gtest/gtest.h>

#include <vpf/agv.hpp>

#include "test_world.hpp"

namespace vpf {
namespace {

struct AgvRun {
  bool delivered = false;
  double time = 0;
  double waited = 0;
  double max_off_route = 0;
};

AgvRun run_agv(const std::vector<testing::Segment>& walls, double t_max) {
  AgvController<double, 360> agv;
  const Vec2<double> route[] = {Vec2<double>(0, 0), Vec2<double>(4, 0), Vec2<double>(4, 3)};
  EXPECT_EQ(agv.set_route(route, 3), Status::kOk);
  Pose2<double> pose{0, 0, 0};
  RayScan<double, 360> scan;
  AgvRun r;
  for (int k = 0; k < static_cast<int>(t_max / 0.1); ++k) {
    testing::scan_at(pose, walls, {}, scan);
    Command<double> cmd;
    const Status s = agv.step(pose, scan, 0.1, cmd);
    r.time = k * 0.1;
    if (s == Status::kDelivered) {
      r.delivered = true;
      break;
    }
    pose = integrate_unicycle(pose, cmd, 0.1);
    const double off = std::min(testing::seg_distance(pose.x, pose.y, {0, 0, 4, 0}),
                                testing::seg_distance(pose.x, pose.y, {4, 0, 4, 3}));
    r.max_off_route = std::max(r.max_off_route, off);
  }
  r.waited = agv.waiting_time();
  return r;
}

TEST(Agv, FollowsItsRouteToTheEnd) {
  const AgvRun r = run_agv({}, 60);
  EXPECT_TRUE(r.delivered);
  EXPECT_LT(r.max_off_route, 0.3);  // corner cutting by the look-ahead only
  EXPECT_EQ(r.waited, 0.0);
}

TEST(Agv, WaitsForeverBehindABlockedRoute) {
  // a box across the route: the AGV stops in front of it and never goes around
  const std::vector<testing::Segment> block = testing::box_walls(2.0, 2.4, -0.6, 0.6);
  const AgvRun r = run_agv(block, 60);
  EXPECT_FALSE(r.delivered);
  EXPECT_GT(r.waited, 40.0);
}

TEST(Agv, RejectsBadRoutes) {
  AgvController<double, 16, 4> agv;
  const Vec2<double> one[] = {Vec2<double>(0, 0)};
  EXPECT_EQ(agv.set_route(one, 1), Status::kInvalidParams);
  const Vec2<double> five[] = {Vec2<double>(0, 0), Vec2<double>(1, 0), Vec2<double>(2, 0),
                               Vec2<double>(3, 0), Vec2<double>(4, 0)};
  EXPECT_EQ(agv.set_route(five, 5), Status::kInvalidParams);
  RayScan<double, 16> s;
  Command<double> c{1, 1};
  EXPECT_EQ(agv.step(Pose2<double>{}, s, 0.1, c), Status::kInvalidParams);
  EXPECT_EQ(c.v, 0.0);
}

}  // namespace
}  // namespace vpf
