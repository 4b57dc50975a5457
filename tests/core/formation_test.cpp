// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <vpf/formation.hpp>

namespace vpf {
namespace {

TEST(Formation, SlotPositionIsBehindTheLeader) {
  const Pose2<double> leader{1, 2, kPi<double> / 2};
  const Vec2<double> p = slot_position(leader, column_slot<double>());
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 1.0, 1e-12);  // heading +y: directly behind is -y
}

TEST(Formation, ChainTargetIsTheVisibleMemberInFront) {
  // a column through a passage along +x: leader at x = 3 (occluded), front follower at
  // x = 2 (visible), this follower at x = 1
  const ChainCandidate<double> c[] = {{7, true, Vec2<double>(2, 0)},
                                      {9, true, Vec2<double>(0, 0.5)}};  // behind: ignored
  EXPECT_EQ(chain_target(Vec2<double>(1, 0), Vec2<double>(3, 0), c, 2), 0);
  // nobody in front visible: no chain target
  const ChainCandidate<double> hidden[] = {{7, false, Vec2<double>(2, 0)}};
  EXPECT_EQ(chain_target(Vec2<double>(1, 0), Vec2<double>(3, 0), hidden, 1), -1);
  EXPECT_EQ(chain_target(Vec2<double>(1, 0), Vec2<double>(3, 0), c, 0), -1);
  EXPECT_EQ(chain_target<double>(Vec2<double>(1, 0), Vec2<double>(3, 0), nullptr, 2), -1);
}

TEST(Formation, ChainTargetPrefersTheNearestAndBreaksTiesById) {
  const ChainCandidate<double> c[] = {{5, true, Vec2<double>(2, 1)},
                                      {3, true, Vec2<double>(2, -1)},
                                      {4, true, Vec2<double>(2.5, 0)}};
  // (2, +-1) are both sqrt(2) from (1, 0); (2.5, 0) is 1.5 away
  EXPECT_EQ(chain_target(Vec2<double>(1, 0), Vec2<double>(4, 0), c, 3), 1);
}

TEST(Formation, LostFollowerFreesItsSlotForTheOthers) {
  FormationManager<double, 4> m;
  const int ids[] = {1, 2, 3};
  const FormationSlot<double> slots[] = {{1.2, 2.53}, {1.2, -2.53}, {2.0, kPi<double>}};
  ASSERT_EQ(m.configure(0, ids, slots, 3), Status::kOk);
  EXPECT_EQ(m.index_of(3), 2);
  EXPECT_EQ(m.slot_of(1).bearing, -2.53);
  const Pose2<double> leader{0, 0, 0};
  // follower 1 (slot 0, left flank) is lost; follower 3 (rear) is nearer the left flank
  const Vec2<double> pos[] = {Vec2<double>(-1, 0.7), Vec2<double>(-1, -0.7),
                              Vec2<double>(-1.6, 0.3)};
  EXPECT_TRUE(m.mark_lost(0, leader, pos));
  EXPECT_FALSE(m.active(0));
  // follower 2 keeps its slot (nobody swaps without need), follower 3 fills the flank
  EXPECT_EQ(m.slot_of(1).bearing, -2.53);
  EXPECT_EQ(m.slot_of(2).bearing, 2.53);
  EXPECT_FALSE(m.mark_lost(0, leader, pos));  // already lost
}

TEST(Formation, ConfigureRejectsBadInput) {
  FormationManager<double, 2> m;
  const int ids[] = {1, 2, 3};
  const FormationSlot<double> slots[] = {{1, 0}, {1, 0}, {1, 0}};
  EXPECT_EQ(m.configure(0, ids, slots, 3), Status::kInvalidParams);  // over capacity
  const FormationSlot<double> bad[] = {{std::nan(""), 0}};
  EXPECT_EQ(m.configure(0, ids, bad, 1), Status::kInvalidParams);
  EXPECT_EQ(m.configure(0, nullptr, slots, 1), Status::kInvalidParams);
  EXPECT_EQ(m.follower_count(), 0);
}

TEST(Formation, GreedyReassignmentBeyondSixFollowers) {
  FormationManager<double, 8> m;
  int ids[8];
  FormationSlot<double> slots[8];
  Vec2<double> pos[8];
  for (int i = 0; i < 8; ++i) {
    ids[i] = 10 + i;
    slots[i] = FormationSlot<double>{1.0 + 0.5 * i, kPi<double>};
    pos[i] = Vec2<double>(-(1.0 + 0.5 * i), 0);
  }
  ASSERT_EQ(m.configure(0, ids, slots, 8), Status::kOk);
  EXPECT_TRUE(m.mark_lost(0, Pose2<double>{}, pos));
  // the column closes up: each remaining follower takes a slot, all distinct, none empty
  bool used[8] = {};
  for (int i = 1; i < 8; ++i) {
    const double r = m.slot_of(i).range;
    const int s = static_cast<int>((r - 1.0) / 0.5 + 0.5);
    ASSERT_GE(s, 0);
    ASSERT_LT(s, 7);  // only the 7 highest-priority slots are used
    EXPECT_FALSE(used[s]);
    used[s] = true;
  }
}

}  // namespace
}  // namespace vpf

namespace vpf {
namespace {

// found by fuzz.follower: NaN positions made the greedy pick no slot (index -1)
TEST(Formation, NonFinitePositionsStillGiveEveryFollowerASlot) {
  FormationManager<double, 8> m;
  int ids[8];
  FormationSlot<double> slots[8];
  Vec2<double> pos[8];
  for (int i = 0; i < 8; ++i) {
    ids[i] = i + 1;
    slots[i] = FormationSlot<double>{1.0 + i, kPi<double>};
    pos[i] = Vec2<double>(std::nan(""), 0);
  }
  ASSERT_EQ(m.configure(0, ids, slots, 8), Status::kOk);
  (void)m.mark_lost(3, Pose2<double>{}, pos);
  for (int i = 0; i < 8; ++i) {
    if (m.active(i)) {
      EXPECT_TRUE(std::isfinite(m.slot_of(i).range));
      EXPECT_LT(m.slot_of(i).range, 8.0);  // one of the 7 highest-priority slots
    }
  }
}

}  // namespace
}  // namespace vpf
