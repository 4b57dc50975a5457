// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The neighbour table and the scan classifier (method.md §3, issue #19): one test per
// classification rule, in float and double.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/neighbours.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

template <class T>
NeighbourMessage<T> message(std::int32_t id, double x, double y, double theta, double v,
                            double omega, double stamp, double radius = 0.25) {
  NeighbourMessage<T> m;
  m.id = id;
  m.pose = Pose2<T>{T(x), T(y), T(theta)};
  m.v = T(v);
  m.omega = T(omega);
  m.radius = T(radius);
  m.stamp = T(stamp);
  return m;
}

// a 360-ray scan from `self` with the world's true labels (`truth`) and the same scan with every
// return unlabelled, as a plain laser gives it (`plain`)
template <class T>
struct Scans {
  RayScan<T, 360> truth, plain;
};

template <class T>
Scans<T> scans(const Pose2<T>& self, const std::vector<testing::Segment>& walls,
               const std::vector<testing::Disc>& robots) {
  Scans<T> s;
  testing::scan_at(self, walls, robots, s.truth);
  s.plain = s.truth;
  for (int k = 0; k < s.plain.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (s.plain.hit[ku] == HitClass::kRobot) {
      s.plain.hit[ku] = HitClass::kStatic;
    }
    s.plain.robot_id[ku] = -1;
  }
  return s;
}

// rays labelled robot `id` in `scan`, and rays whose label differs from `truth`
template <class T>
int robot_rays(const RayScan<T, 360>& scan, std::int32_t id) {
  int n = 0;
  for (int k = 0; k < scan.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    n += scan.hit[ku] == HitClass::kRobot && scan.robot_id[ku] == id ? 1 : 0;
  }
  return n;
}

template <class T>
::testing::AssertionResult same_labels(const RayScan<T, 360>& got, const RayScan<T, 360>& truth) {
  for (int k = 0; k < got.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (got.hit[ku] != truth.hit[ku] || got.robot_id[ku] != truth.robot_id[ku]) {
      return ::testing::AssertionFailure()
             << "ray " << k << " (angle " << got.angle[ku] << ", range " << got.range[ku]
             << "): class " << int(got.hit[ku]) << " id " << got.robot_id[ku] << ", truth class "
             << int(truth.hit[ku]) << " id " << truth.robot_id[ku];
    }
  }
  return ::testing::AssertionSuccess();
}

// the plain scan of `s` classified by `table` at `now` has the true labels
template <class T, int C>
::testing::AssertionResult labels_as_truth(const NeighbourTable<T, C>& table, const Pose2<T>& self,
                                           T now, const Scans<T>& s) {
  RayScan<T, 360> got = s.plain;
  const Status st = table.classify(self, now, got);
  if (st != Status::kOk) {
    return ::testing::AssertionFailure() << "classify: " << to_string(st);
  }
  return same_labels(got, s.truth);
}

// x [m] of neighbour `id` predicted at `now`; NaN when the table does not know it
template <class T, int C>
double predicted_x(const NeighbourTable<T, C>& table, std::int32_t id, T now) {
  Pose2<T> p;
  return table.predicted(id, now, p) ? double(p.x) : std::nan("");
}

template <class T>
class NeighboursTyped : public ::testing::Test {};

TYPED_TEST_SUITE(NeighboursTyped, testing::Scalars, testing::ScalarNames);

TYPED_TEST(NeighboursTyped, ReturnInsideTheMarginIsTheNeighbours) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0.3)};
  // neighbour 7 1.5 m ahead, reported 0.06 m off its true centre (radio noise < margin)
  const Scans<T> s = scans(self, testing::box_walls(-4, 4, -4, 4), {{1.5, 0.0, 0.25, 7}});
  NeighbourTable<T, 8> table;
  ASSERT_EQ(table.receive(message<T>(7, 1.5, 0.06, 0.0, 0.0, 0.0, 10.0), self.position()),
            Status::kOk);
  EXPECT_GT(robot_rays(s.truth, 7), 10);
  EXPECT_TRUE(labels_as_truth(table, self, T(10), s));
}

TYPED_TEST(NeighboursTyped, WallJustBehindANeighbourStaysStatic) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0)};
  // neighbour at x = 1.5 with its back 0.15 m from a wall at x = 1.9: the wall rays grazing it
  // hit 0.4 m from its centre, beyond r + margin = 0.35 m
  const Scans<T> s = scans(self, {{1.9, -4, 1.9, 4}}, {{1.5, 0.0, 0.25, 3}});
  NeighbourTable<T, 8> table;
  ASSERT_EQ(table.receive(message<T>(3, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0), self.position()),
            Status::kOk);
  RayScan<T, 360> got = s.plain;
  ASSERT_EQ(table.classify(self, T(0.05), got), Status::kOk);
  EXPECT_TRUE(same_labels(got, s.truth));
  int wall = 0;
  for (int k = 0; k < got.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    wall += got.hit[ku] == HitClass::kStatic && std::cos(double(got.angle[ku])) > 0.5 ? 1 : 0;
  }
  EXPECT_GT(wall, 50);  // the wall around the neighbour is static
}

TYPED_TEST(NeighboursTyped, DepthLimitKeepsAWideMarginOffTheWallBehind) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0)};
  // neighbour 3 at x = 1.5 with its back 0.06 m from a wall at x = 1.81, reported 0.12 m
  // farther than it is: a 0.1 m margin loses the middle of its face; the margin that keeps it
  // (0.2 m) also reaches the wall beside it, unless a return beyond the foot of the centre on
  // its ray is not the neighbour's
  const Scans<T> s = scans(self, {{1.81, -4, 1.81, 4}}, {{1.5, 0.0, 0.25, 3}});
  const auto labels = [&](T margin, T depth) {
    NeighbourParams<T> p;
    p.margin = margin;
    p.depth = depth;
    NeighbourTable<T, 8> table(p);
    EXPECT_EQ(table.receive(message<T>(3, 1.62, 0.0, 0.0, 0.0, 0.0, 0.0), self.position()),
              Status::kOk);
    RayScan<T, 360> got = s.plain;
    EXPECT_EQ(table.classify(self, T(0.05), got), Status::kOk);
    return got;
  };
  const int face = robot_rays(s.truth, 3);
  ASSERT_GT(face, 10);
  int wall_as_robot = 0;  // with the wide margin alone
  const RayScan<T, 360> wide = labels(T(0.2), kInf<T>);
  for (int k = 0; k < wide.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    wall_as_robot += wide.hit[ku] == HitClass::kRobot && s.truth.hit[ku] == HitClass::kStatic;
  }
  EXPECT_GT(wall_as_robot, 0);
  EXPECT_LT(robot_rays(labels(T(0.1), kInf<T>), 3), face / 2);  // the narrow one loses the face
  EXPECT_TRUE(same_labels(labels(T(0.2), T(0.05)), s.truth));   // both kept apart
}

TYPED_TEST(NeighboursTyped, StaleNeighbourIsNotUsed) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0)};
  const Scans<T> s = scans(self, {}, {{1.0, 1.0, 0.25, 4}});
  NeighbourTable<T, 8> table;  // stale after 1 s
  ASSERT_EQ(table.receive(message<T>(4, 1.0, 1.0, 0.0, 0.0, 0.0, 2.0), self.position()),
            Status::kOk);
  EXPECT_TRUE(labels_as_truth(table, self, T(2.9), s));  // 0.9 s old: used
  RayScan<T, 360> got = s.plain;
  ASSERT_EQ(table.classify(self, T(3.2), got), Status::kOk);
  EXPECT_EQ(robot_rays(got, 4), 0);  // 1.2 s old: an unlabelled scan
  EXPECT_TRUE(same_labels(got, s.plain));
  Pose2<T> p;
  EXPECT_FALSE(table.predicted(4, T(3.2), p));
  table.expire(T(3.2));
  EXPECT_EQ(table.size(), 0);
}

TYPED_TEST(NeighboursTyped, NeighbourThatStoppedIsStillClassified) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0)};
  // heard at t = 5 driving at 0.4 m/s, then standing (v = 0) from its last message at t = 6
  NeighbourTable<T, 8> table;
  ASSERT_EQ(table.receive(message<T>(2, 0.8, -1.2, 0.0, 0.4, 0.0, 5.0), self.position()),
            Status::kOk);
  ASSERT_EQ(table.receive(message<T>(2, 1.2, -1.2, 0.0, 0.0, 0.0, 6.0), self.position()),
            Status::kOk);
  // an older message arriving late changes nothing
  ASSERT_EQ(table.receive(message<T>(2, 0.9, -1.2, 0.0, 0.4, 0.0, 5.5), self.position()),
            Status::kOk);
  const Scans<T> s = scans(self, {}, {{1.2, -1.2, 0.25, 2}});
  EXPECT_GT(robot_rays(s.truth, 2), 5);
  EXPECT_TRUE(labels_as_truth(table, self, T(6.8), s));
  EXPECT_NEAR(predicted_x(table, 2, T(6.8)), 1.2, 1e-5);
}

TYPED_TEST(NeighboursTyped, MovingNeighbourIsPredictedForward) {
  using T = TypeParam;
  const Pose2<T> self{T(0), T(0), T(0)};
  // sent at t = 1 from x = 0.6 at 0.5 m/s; 0.8 s later it is at x = 1.0 (latency and missed
  // messages): without the prediction its near face would be 0.4 m from the old centre
  NeighbourTable<T, 8> table;
  ASSERT_EQ(table.receive(message<T>(5, 0.6, 1.0, 0.0, 0.5, 0.0, 1.0), self.position()),
            Status::kOk);
  const Scans<T> s = scans(self, {}, {{1.0, 1.0, 0.25, 5}});
  EXPECT_TRUE(labels_as_truth(table, self, T(1.8), s));
  EXPECT_NEAR(predicted_x(table, 5, T(1.8)), 1.0, 1e-5);
}

TYPED_TEST(NeighboursTyped, NoisyMessagesAreAveragedAlongThePrediction) {
  using T = TypeParam;
  const Vec2<T> self(T(0), T(0));
  // a neighbour driving +x at 0.5 m/s, its sent y alternating +-0.1 m about the truth (y = 1)
  NeighbourTable<T, 4> table;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    const double noise = k % 2 == 0 ? 0.1 : -0.1;
    ASSERT_EQ(table.receive(message<T>(1, 0.5 * t, 1.0 + noise, 0.0, 0.5, 0.0, t), self),
              Status::kOk);
  }
  Pose2<T> p;
  ASSERT_TRUE(table.predicted(1, T(2), p));
  EXPECT_NEAR(double(p.x), 1.0, 1e-4);           // the velocity carries it: no lag
  EXPECT_LT(std::abs(double(p.y) - 1.0), 0.04);  // a tenth-metre error averaged to < 4 cm
  // smoothing 1 keeps the newest message as it is
  NeighbourParams<T> raw = default_neighbour_params<T>();
  raw.smoothing = T(1);
  NeighbourTable<T, 4> newest(raw);
  ASSERT_EQ(newest.receive(message<T>(1, 0.0, 0.9, 0.0, 0.0, 0.0, 0.0), self), Status::kOk);
  ASSERT_EQ(newest.receive(message<T>(1, 0.0, 1.1, 0.0, 0.0, 0.0, 0.1), self), Status::kOk);
  ASSERT_TRUE(newest.predicted(1, T(0.1), p));
  EXPECT_NEAR(double(p.y), 1.1, 1e-6);
  // after a silence longer than stale_time a message starts afresh
  ASSERT_EQ(table.receive(message<T>(1, 5.0, 1.0, 0.0, 0.0, 0.0, 4.0), self), Status::kOk);
  ASSERT_TRUE(table.predicted(1, T(4), p));
  EXPECT_NEAR(double(p.x), 5.0, 1e-5);
  raw.smoothing = T(0);
  EXPECT_EQ(validate(raw), Status::kInvalidParams);
}

TYPED_TEST(NeighboursTyped, FullTableKeepsTheNearestNeighbours) {
  using T = TypeParam;
  const Vec2<T> self(T(0), T(0));
  NeighbourTable<T, 2> table;
  ASSERT_EQ(table.receive(message<T>(1, 4.0, 0.0, 0.0, 0.0, 0.0, 0.0), self), Status::kOk);
  ASSERT_EQ(table.receive(message<T>(2, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0), self), Status::kOk);
  // a nearer third replaces the farthest (id 1); a farther fourth is dropped
  EXPECT_EQ(table.receive(message<T>(3, 1.0, 0.0, 0.0, 0.0, 0.0, 0.1), self),
            Status::kNeighbourOverflow);
  EXPECT_EQ(table.receive(message<T>(4, 6.0, 0.0, 0.0, 0.0, 0.0, 0.1), self),
            Status::kNeighbourOverflow);
  EXPECT_EQ(table.size(), 2);
  Pose2<T> p;
  EXPECT_FALSE(table.predicted(1, T(0.1), p));
  EXPECT_TRUE(table.predicted(2, T(0.1), p));
  EXPECT_TRUE(table.predicted(3, T(0.1), p));
  EXPECT_FALSE(table.predicted(4, T(0.1), p));
  // a known id is refreshed without overflow; a stale entry gives way without overflow
  EXPECT_EQ(table.receive(message<T>(2, 2.1, 0.0, 0.0, 0.0, 0.0, 0.2), self), Status::kOk);
  EXPECT_EQ(table.receive(message<T>(9, 8.0, 0.0, 0.0, 0.0, 0.0, 1.15), self), Status::kOk);
  EXPECT_TRUE(table.predicted(9, T(1.15), p));
  EXPECT_FALSE(table.predicted(3, T(1.15), p));
}

// The table's bookkeeping of what it keeps (the farthest entry, a free or stale slot), next to
// the rule it implements, written out as a scan of every entry per message: the same entries
// hold the same neighbours at the same places after every message of a long random stream.
// Standing neighbours (v = omega = 0): a prediction is the stored pose, a blend moves it by
// `smoothing`, both computed as the table computes them.
TYPED_TEST(NeighboursTyped, KeepsWhatTheRuleKeepsOverALongStream) {
  using T = TypeParam;

  struct Kept {
    bool used = false;
    std::int32_t id = -1;
    T stamp = T(0), x = T(0), y = T(0);
  };

  constexpr int kCap = 4;
  NeighbourTable<T, kCap> table;
  const NeighbourParams<T> p = table.params();
  std::vector<Kept> rule(kCap);
  testing::Lcg rng{777};
  Vec2<T> at(T(0), T(0));
  T clock = T(0);
  int replaced = 0, dropped = 0, refreshed = 0, reused = 0;
  for (int step = 0; step < 20000; ++step) {
    if (rng.u01() < 0.05) {
      at = Vec2<T>(T(rng.u01() * 6 - 3), T(rng.u01() * 6 - 3));  // the receiver moved
    }
    // mostly a tick's worth of time; now and then a gap that leaves entries stale
    clock += T(rng.u01() < 0.01 ? 1.5 : rng.u01() * 0.02);
    const auto id = static_cast<std::int32_t>(rng.u01() * 10);
    // some arrive late, a few later than an entry stays fresh
    const double late = rng.u01();
    const T stamp = clock - T(late < 0.02 ? rng.u01() * 1.5 : late < 0.1 ? rng.u01() * 0.3 : 0.0);
    const NeighbourMessage<T> m =
        message<T>(id, rng.u01() * 10 - 5, rng.u01() * 10 - 5, 0.0, 0.0, 0.0, double(stamp));
    const Status st = table.receive(m, at);
    // the rule
    int free_slot = -1;
    bool known = false;
    for (int i = 0; i < kCap && !known; ++i) {
      Kept& e = rule[static_cast<std::size_t>(i)];
      if (e.used && e.id == m.id) {
        known = true;
        if (m.stamp >= e.stamp) {
          if (m.stamp - e.stamp <= p.stale_time) {
            e.x = e.x + p.smoothing * (m.pose.x - e.x);
            e.y = e.y + p.smoothing * (m.pose.y - e.y);
          } else {
            e.x = m.pose.x;
            e.y = m.pose.y;
          }
          e.stamp = m.stamp;
          ++refreshed;
        }
        break;
      }
      if (free_slot < 0 && (!e.used || m.stamp - e.stamp > p.stale_time)) {
        free_slot = i;
      }
    }
    const auto keep = [&m](Kept& e) {
      e = Kept{true, m.id, m.stamp, m.pose.x, m.pose.y};
    };
    if (!known && free_slot >= 0) {
      ASSERT_EQ(st, Status::kOk) << "step " << step;
      reused += rule[static_cast<std::size_t>(free_slot)].used ? 1 : 0;
      keep(rule[static_cast<std::size_t>(free_slot)]);
    } else if (!known) {
      int farthest = -1;
      T far_d2 = T(-1);
      for (int i = 0; i < kCap; ++i) {
        const Kept& e = rule[static_cast<std::size_t>(i)];
        const T d2 = (Vec2<T>(e.x, e.y) - at).squaredNorm();
        if (d2 > far_d2) {
          far_d2 = d2;
          farthest = i;
        }
      }
      ASSERT_EQ(st, Status::kNeighbourOverflow) << "step " << step;
      if ((m.pose.position() - at).squaredNorm() < far_d2) {
        keep(rule[static_cast<std::size_t>(farthest)]);
        ++replaced;
      } else {
        ++dropped;
      }
    }
    const double forget = rng.u01();
    if (forget < 0.001) {
      table.reset();
      for (Kept& e : rule) {
        e.used = false;
      }
    } else if (forget < 0.003) {
      table.expire(clock);
      for (Kept& e : rule) {
        e.used = e.used && !(clock - e.stamp > p.stale_time);
      }
    }
    // every id: known to both or to neither, at the same place
    for (std::int32_t j = 0; j < 10; ++j) {
      const Kept* e = nullptr;
      for (const Kept& k : rule) {
        e = k.used && k.id == j ? &k : e;
      }
      Pose2<T> got;
      const bool fresh = e != nullptr && clock - e->stamp <= p.stale_time;
      ASSERT_EQ(table.predicted(j, clock, got), fresh) << "step " << step << " id " << j;
      if (fresh) {
        ASSERT_EQ(got.x, e->x) << "step " << step << " id " << j;
        ASSERT_EQ(got.y, e->y) << "step " << step << " id " << j;
      }
    }
  }
  // the stream went through every branch many times
  EXPECT_GT(replaced, 500);
  EXPECT_GT(dropped, 500);
  EXPECT_GT(refreshed, 2000);
  EXPECT_GT(reused, 20);
}

TYPED_TEST(NeighboursTyped, NonFiniteInputIsRejectedAndTheScanStaysFinite) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  const Vec2<T> self(T(0), T(0));
  NeighbourTable<T, 4> table;
  for (const NeighbourMessage<T>& bad :
       {message<T>(1, double(nan), 0, 0, 0, 0, 0), message<T>(1, 0, 0, double(inf), 0, 0, 0),
        message<T>(1, 0, 0, 0, double(nan), 0, 0), message<T>(1, 0, 0, 0, 0, double(inf), 0),
        message<T>(1, 0, 0, 0, 0, 0, double(nan)), message<T>(1, 0, 0, 0, 0, 0, 0, double(nan)),
        message<T>(1, 0, 0, 0, 0, 0, 0, -0.1), message<T>(-1, 0, 0, 0, 0, 0, 0)}) {
    EXPECT_EQ(table.receive(bad, self), Status::kInvalidMessage);
  }
  EXPECT_EQ(table.size(), 0);
  // a NaN receiver position never stores into a full table
  NeighbourTable<T, 1> one;
  ASSERT_EQ(one.receive(message<T>(1, 1, 0, 0, 0, 0, 0), self), Status::kOk);
  EXPECT_EQ(one.receive(message<T>(2, 0.5, 0, 0, 0, 0, 0), Vec2<T>(nan, T(0))),
            Status::kNeighbourOverflow);
  Pose2<T> p;
  EXPECT_TRUE(one.predicted(1, T(0), p));
  // a scan with NaN, -inf and +inf rays, classified at a NaN pose, a NaN time and normally
  ASSERT_EQ(table.receive(message<T>(1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0), self), Status::kOk);
  RayScan<T, 8> scan;
  for (const T r : {nan, -inf, inf, T(0.75), T(0.75)}) {
    (void)scan.push_back(T(0), r, std::isinf(r) && r > 0 ? HitClass::kNone : HitClass::kRobot, 3);
  }
  scan.angle[4] = nan;
  RayScan<T, 8> a = scan;
  EXPECT_EQ(table.classify(Pose2<T>{nan, T(0), T(0)}, T(0), a), Status::kNonFiniteInput);
  RayScan<T, 8> b = scan;
  EXPECT_EQ(table.classify(Pose2<T>{}, nan, b), Status::kNonFiniteInput);
  for (const RayScan<T, 8>* s : {&a, &b}) {
    for (int k = 0; k < s->count; ++k) {
      EXPECT_NE(s->hit[static_cast<std::size_t>(k)], HitClass::kRobot);
      EXPECT_EQ(s->robot_id[static_cast<std::size_t>(k)], -1);
    }
  }
  RayScan<T, 8> c = scan;
  ASSERT_EQ(table.classify(Pose2<T>{}, T(0.1), c), Status::kOk);
  EXPECT_EQ(c.hit[0], HitClass::kStatic);  // NaN range: left unlabelled
  EXPECT_EQ(c.hit[1], HitClass::kStatic);  // -inf: a hit at the own centre, 1 m from it
  EXPECT_EQ(c.hit[2], HitClass::kNone);
  EXPECT_EQ(c.hit[3], HitClass::kRobot);
  EXPECT_EQ(c.robot_id[3], 1);
  EXPECT_EQ(c.hit[4], HitClass::kStatic);  // NaN angle
  // invalid parameters: nothing stored, an unlabelled scan
  NeighbourParams<T> bad = default_neighbour_params<T>();
  bad.margin = nan;
  EXPECT_EQ(validate(bad), Status::kInvalidParams);
  NeighbourTable<T, 4> broken(bad);
  EXPECT_EQ(broken.receive(message<T>(1, 1, 0, 0, 0, 0, 0), self), Status::kInvalidParams);
  RayScan<T, 8> d = scan;
  EXPECT_EQ(broken.classify(Pose2<T>{}, T(0), d), Status::kInvalidParams);
  EXPECT_EQ(d.hit[3], HitClass::kStatic);
}

TYPED_TEST(NeighboursTyped, OwnEchoIsIgnored) {
  using T = TypeParam;
  NeighbourParams<T> p = default_neighbour_params<T>();
  p.self_id = 6;
  NeighbourTable<T, 4> table(p);
  EXPECT_EQ(table.receive(message<T>(6, 0, 0, 0, 0, 0, 0), Vec2<T>(T(0), T(0))), Status::kOk);
  EXPECT_EQ(table.size(), 0);
}

// The classifier looks only at the rays within asin(reach / distance) of each neighbour's
// bearing (issue #21: it used to test every ray against every neighbour). That must never
// change a label: against the brute-force rule over random crowds (neighbours across the
// +-pi seam, overlapping the robot, beyond the range) and random scans (+-inf, NaN, no-return
// rays; sorted and unsorted angles), every label is the same, in float and double.
TYPED_TEST(NeighboursTyped, BearingWindowsGiveTheLabelsOfTheBruteForceRule) {
  using T = TypeParam;
  testing::Lcg rng{12345};
  const auto u01 = [&rng] {
    return rng.u01();
  };
  int labelled = 0;
  int contested = 0;  // returns within the reach of two neighbours or more
  int grazed = 0;     // grazing returns within a reach
  int deep = 0;       // claims in the depth-limited trials
  for (int trial = 0; trial < 300; ++trial) {
    // a third of the trials limit the depth (the 0.2 m margin it goes with; 0: the faces only)
    NeighbourParams<T> params;
    if (trial % 3 == 1) {
      params.margin = T(0.2);
      params.depth = trial % 6 == 1 ? T(0.05) : T(0);
    }
    NeighbourTable<T, 16> table(params);
    const Pose2<T> self{T(u01() * 4 - 2), T(u01() * 4 - 2), T(u01() * 6.2 - 3.1)};
    const int neighbours = 1 + static_cast<int>(u01() * 15);
    std::vector<double> distance;  // of each neighbour as sent [m]
    double last_d = 1.0, last_a = 0.0;
    for (int j = 0; j < neighbours; ++j) {
      // mostly near (0.2 .. 3 m), some overlapping the robot, some behind it across the seam,
      // some within a reach of the one before (two neighbours claim the same returns)
      const bool pair = j % 5 == 1;
      const double d = trial % 7 == 0 && j == 0 ? u01() * 0.3
                       : pair                   ? last_d + (u01() - 0.5) * 0.4
                                                : 0.2 + u01() * 6;
      const double a = pair ? last_a + (u01() - 0.5) * 0.2 / std::max(d, 0.2)
                            : double(self.theta) + (j % 3 == 0 ? 3.14159 + (u01() - 0.5) * 0.2
                                                               : (u01() * 2 - 1) * 3.14159);
      last_d = d;
      last_a = a;
      distance.push_back(d);
      (void)table.receive(
          message<T>(j, double(self.x) + d * std::cos(a), double(self.y) + d * std::sin(a), u01(),
                     u01(), u01() - 0.5, 0.0),
          self.position());
    }
    const T now = T(0.2);
    const double reach_m = 0.25 + double(table.params().margin);
    RayScan<T, 360> scan;
    scan.range_max = T(5);
    const int rays = 1 + static_cast<int>(u01() * 359);
    // evenly spaced as a laser's, or at random (unsorted, or sorted but uneven: the bearing
    // windows are found from where even spacing puts them, and must not depend on it)
    const bool shuffled = trial % 11 == 0;
    const bool uneven = trial % 11 == 5;
    // (angle, range or NaN): in an uneven scan a third of the rays graze a neighbour's reach,
    // within 1.4 mrad inside its tangent, and return at their closest approach to its centre:
    // just inside the reach, at the very edge of the window the classifier looks in
    std::vector<std::pair<double, double>> rays_out;
    for (int k = 0; k < rays; ++k) {
      double angle = shuffled || uneven ? (u01() * 2 - 1) * (uneven ? 3.1 : 6.2)
                                        : -3.14159 + (k + 0.5) * 6.28318 / rays;
      double grazing = std::nan("");
      Pose2<T> c;
      if (uneven && u01() < 0.3 &&
          table.predicted(static_cast<std::int32_t>(u01() * neighbours), now, c)) {
        const double wx = double(c.x) - double(self.x), wy = double(c.y) - double(self.y);
        const double d = std::hypot(wx, wy);
        const double delta = d > 1.02 * reach_m ? std::asin(reach_m / d) - u01() * 1.4e-3 : -1;
        const double a =
            std::remainder(std::atan2(wy, wx) + (u01() < 0.5 ? -delta : delta) - double(self.theta),
                           6.283185307179586);
        if (delta > 0 && std::abs(a) < 3.1) {
          angle = a;
          grazing = d * std::cos(delta);
        }
      }
      rays_out.emplace_back(angle, grazing);
    }
    if (uneven) {
      std::sort(rays_out.begin(), rays_out.end(), [](const auto& a, const auto& b) {
        return a.first < b.first;
      });
    }
    for (int k = 0; k < rays; ++k) {
      const double angle = rays_out[static_cast<std::size_t>(k)].first;
      const double grazing = rays_out[static_cast<std::size_t>(k)].second;
      const double pick = std::isnan(grazing) ? u01() : 0.7;
      // a third of the returns at a neighbour's distance +- its reach and a little more: the
      // edges of the range band a return must lie in to be that neighbour's
      const double band =
          distance[static_cast<std::size_t>(u01() * neighbours)] + (u01() * 2 - 1) * 0.4;
      // a tenth where the ray meets a neighbour's reach circle, to the rounding: the returns
      // whose label the exact hit point decides, with the rays' unit vectors given or not
      double edge = band;
      Pose2<T> c;
      if (table.predicted(static_cast<std::int32_t>(u01() * neighbours), now, c)) {
        const double wx = double(c.x) - double(self.x), wy = double(c.y) - double(self.y);
        const double ux = std::cos(double(self.theta) + angle);
        const double uy = std::sin(double(self.theta) + angle);
        const double b = ux * wx + uy * wy;
        const double disc = b * b - (wx * wx + wy * wy - reach_m * reach_m);
        if (disc >= 0) {
          edge = b + (u01() < 0.5 ? -1 : 1) * std::sqrt(disc);
        }
        // in a depth-limited trial, half of these at the depth beyond the centre's foot instead
        if (std::isfinite(double(table.params().depth)) && u01() < 0.5) {
          edge = b + double(table.params().depth);
        }
      }
      const T range = pick < 0.05   ? -std::numeric_limits<T>::infinity()
                      : pick < 0.1  ? std::numeric_limits<T>::quiet_NaN()
                      : pick < 0.15 ? std::numeric_limits<T>::infinity()
                      : pick < 0.5  ? T(std::max(0.0, band))
                      : pick < 0.6  ? T(std::max(0.0, edge))
                      : pick == 0.7 ? T(grazing)
                                    : T(u01() * 5.5);
      const HitClass hit = std::isinf(range) && range > 0 ? HitClass::kNone : HitClass::kStatic;
      ASSERT_TRUE(scan.push_back(T(angle), range, hit));
    }
    RayScan<T, 360> got = scan;
    ASSERT_EQ(table.classify(self, now, got), Status::kOk);
    // given the rays' unit vectors (as the simulator does), the very same labels
    std::vector<Vec2<T>> directions;
    for (int k = 0; k < scan.count; ++k) {
      directions.push_back(unit(scan.angle[static_cast<std::size_t>(k)]));
    }
    RayScan<T, 360> got_by_direction = scan;
    ASSERT_EQ(table.classify(self, now, got_by_direction, directions.data()), Status::kOk);
    // the rule as written: every return against every fresh neighbour in range, nearest wins
    for (int k = 0; k < scan.count; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      T r = scan.range[ku];
      std::int32_t want = -1;
      int claims = 0;  // neighbours whose reach holds the hit point
      if (scan.hit[ku] != HitClass::kNone && !std::isnan(r) && r != kInf<T>) {
        r = r > T(0) ? r : T(0);
        const Vec2<T> hit = self.position() + r * unit(self.theta + scan.angle[ku]);
        T best = T(0);
        for (int j = 0; j < neighbours; ++j) {
          Pose2<T> c;
          if (!table.predicted(j, now, c)) {
            continue;
          }
          const T reach = T(0.25) + table.params().margin;
          if ((c.position() - self.position()).norm() > scan.range_max + reach) {
            continue;
          }
          const T d2 = (hit - c.position()).squaredNorm();
          if (!(d2 <= reach * reach) ||
              (hit - c.position()).dot(unit(self.theta + scan.angle[ku])) > table.params().depth) {
            continue;
          }
          const T excess = std::sqrt(d2) - reach;
          ++claims;
          deep += std::isfinite(double(table.params().depth)) ? 1 : 0;
          if (want < 0 || excess < best) {
            best = excess;
            want = j;
          }
        }
      }
      const HitClass want_hit = scan.hit[ku] == HitClass::kNone ? HitClass::kNone
                                : want >= 0                     ? HitClass::kRobot
                                                                : HitClass::kStatic;
      ASSERT_EQ(got.hit[ku], want_hit) << "trial " << trial << " ray " << k;
      ASSERT_EQ(got.robot_id[ku], want) << "trial " << trial << " ray " << k;
      ASSERT_EQ(got_by_direction.hit[ku], want_hit) << "trial " << trial << " ray " << k;
      ASSERT_EQ(got_by_direction.robot_id[ku], want) << "trial " << trial << " ray " << k;
      labelled += want >= 0 ? 1 : 0;
      grazed += want >= 0 && !std::isnan(rays_out[ku].second) ? 1 : 0;
      contested += claims > 1 ? 1 : 0;
    }
  }
  EXPECT_GT(labelled, 1000);  // the crowds put neighbours in the scans
  EXPECT_GT(contested, 100);  // and next to each other
  EXPECT_GT(grazed, 300);     // and at the edges of their windows
  EXPECT_GT(deep, 300);       // and with the depth limit
}

}  // namespace
}  // namespace vpf
