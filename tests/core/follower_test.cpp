// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>
#include <vpf/kinematics.hpp>

#include "scalar_names.hpp"
#include "test_world.hpp"

namespace vpf {
namespace {

// range/bearing of the leader's centre as the follower's sensor would report it
template <class T>
LeaderObservation<T> observe(const Pose2<T>& f, const Pose2<T>& l, bool with_heading) {
  LeaderObservation<T> z;
  z.visible = true;
  z.range = std::hypot(l.x - f.x, l.y - f.y);
  z.bearing = wrap(std::atan2(l.y - f.y, l.x - f.x) - f.theta);
  z.has_heading = with_heading;
  z.relative_heading = wrap(l.theta - f.theta);
  return z;
}

struct FormationRun {
  double final_l_error = 0;
  double final_psi_error = 0;
  double max_abs_v = 0;
};

template <class T>
FormationRun run_formation(bool with_heading, double occlude_from, double occlude_to) {
  FollowerController<T, 360> follower;
  const FormationSlot<T> slot{T(1.2), T(2.53)};
  Pose2<double> leader{0, 0, 0};
  Pose2<double> f{-1.5, 1.5, -0.3};  // off its slot
  RayScan<T, 360> empty;
  testing::scan_at(Pose2<T>{}, {}, {}, empty);
  FormationRun out;
  const Command<double> lead_cmd{0.3, 0.0};
  for (int k = 0; k < 400; ++k) {
    const double t = k * 0.1;
    const Pose2<T> ft{T(f.x), T(f.y), T(f.theta)};
    LeaderObservation<T> z =
        observe(ft, Pose2<T>{T(leader.x), T(leader.y), T(leader.theta)}, with_heading);
    z.visible = !(t >= occlude_from && t < occlude_to);
    Command<T> cmd;
    const Status s = follower.step(ft, z, slot, empty, T(0.1), cmd);
    EXPECT_TRUE(is_usable(s));
    out.max_abs_v = std::max(out.max_abs_v, std::abs(double(cmd.v)));
    f = integrate_unicycle(f, Command<double>{double(cmd.v), double(cmd.omega)}, 0.1);
    leader = integrate_unicycle(leader, lead_cmd, 0.1);
  }
  // errors of the true geometry, on the offset point
  const double px = f.x + 0.2 * std::cos(f.theta), py = f.y + 0.2 * std::sin(f.theta);
  const double l = std::hypot(px - leader.x, py - leader.y);
  const double psi = wrap(std::atan2(py - leader.y, px - leader.x) - leader.theta);
  out.final_l_error = l - 1.2;
  out.final_psi_error = wrap(2.53 - psi);
  return out;
}

template <class T>
class FollowerTyped : public ::testing::Test {};

TYPED_TEST_SUITE(FollowerTyped, testing::Scalars, testing::ScalarNames);

TYPED_TEST(FollowerTyped, ConvergesToSlotFromRangeBearingOnly) {
  const FormationRun r = run_formation<TypeParam>(false, -1, -1);
  EXPECT_LT(std::abs(r.final_l_error), 0.05);
  EXPECT_LT(std::abs(r.final_psi_error), 0.05);
  EXPECT_LE(r.max_abs_v, 0.5 + 1e-6);
}

TYPED_TEST(FollowerTyped, ConvergesWithRelativeHeading) {
  const FormationRun r = run_formation<TypeParam>(true, -1, -1);
  EXPECT_LT(std::abs(r.final_l_error), 0.05);
  EXPECT_LT(std::abs(r.final_psi_error), 0.05);
}

TYPED_TEST(FollowerTyped, DeadReckonsThroughAShortOcclusion) {
  // occluded for 2 s late in the run: the estimate coasts with the leader, no jump after
  const FormationRun r = run_formation<TypeParam>(false, 30, 32);
  EXPECT_LT(std::abs(r.final_l_error), 0.05);
  EXPECT_LT(std::abs(r.final_psi_error), 0.05);
}

// errors of the true geometry on the offset point (d = 0.2 m), as the simulator measures them
struct SlotError {
  double l = 0, psi = 0;
};

SlotError slot_error(const Pose2<double>& f, const Pose2<double>& leader, double l_d,
                     double psi_d) {
  const double px = f.x + 0.2 * std::cos(f.theta), py = f.y + 0.2 * std::sin(f.theta);
  const double psi = wrap(std::atan2(py - leader.y, px - leader.x) - leader.theta);
  return {std::hypot(px - leader.x, py - leader.y) - l_d, wrap(psi_d - psi)};
}

// A leader on a circle (0.3 m/s, 0.2 rad/s): the l-psi law holds the slot only with the
// leader's turn rate fed forward (the l omega_L term of §4.2); without it the bearing lags
// by about omega_L / a2 = 0.25 rad.
template <class T>
SlotError worst_error_behind_a_turning_leader() {
  FollowerController<T, 360> follower;
  const double l_d = 1.2, psi_d = 2.53;
  const FormationSlot<T> slot{T(l_d), T(psi_d)};
  Pose2<double> leader{0, 0, 0};
  // start on the slot, heading as the leader
  Pose2<double> f{l_d * std::cos(psi_d) - 0.2, l_d * std::sin(psi_d), 0};
  RayScan<T, 360> empty;
  testing::scan_at(Pose2<T>{}, {}, {}, empty);
  SlotError worst;
  for (int k = 0; k < 600; ++k) {
    const Pose2<T> ft{T(f.x), T(f.y), T(f.theta)};
    const LeaderObservation<T> z =
        observe(ft, Pose2<T>{T(leader.x), T(leader.y), T(leader.theta)}, true);
    Command<T> cmd;
    EXPECT_EQ(follower.step(ft, z, slot, empty, T(0.1), cmd), Status::kOk);
    f = integrate_unicycle(f, Command<double>{double(cmd.v), double(cmd.omega)}, 0.1);
    leader = integrate_unicycle(leader, Command<double>{0.3, 0.2}, 0.1);
    if (k >= 300) {  // after 30 s: the steady state
      const SlotError e = slot_error(f, leader, l_d, psi_d);
      worst.l = std::max(worst.l, std::abs(e.l));
      worst.psi = std::max(worst.psi, std::abs(e.psi));
    }
  }
  return worst;
}

TYPED_TEST(FollowerTyped, HoldsItsSlotBehindATurningLeader) {
  const SlotError worst = worst_error_behind_a_turning_leader<TypeParam>();
  EXPECT_LT(worst.l, 0.05);
  EXPECT_LT(worst.psi, 0.05);
}

// A leader that has stopped (parked at its goal): after slot_seek_time the follower drives to
// the slot with the goal controller, then the l-psi law aligns it. The slot is off the axis
// (psi_d = 2.53 rad, left behind): seeking its mirror image would end 1.4 m away.
template <class T>
SlotError seek_the_slot_of_a_parked_leader(Pose2<double> f, double t_s) {
  FollowerController<T, 360> follower;
  const double l_d = 1.2, psi_d = 2.53;
  const FormationSlot<T> slot{T(l_d), T(psi_d)};
  const Pose2<double> leader{0, 0, 0.4};
  const std::vector<testing::Disc> leader_disc = {{leader.x, leader.y, 0.25, 0}};
  RayScan<T, 360> scan;
  bool sought = false;
  for (int k = 0; k < static_cast<int>(t_s / 0.1); ++k) {
    const Pose2<T> ft{T(f.x), T(f.y), T(f.theta)};
    testing::scan_at(ft, {}, leader_disc, scan);
    const LeaderObservation<T> z =
        observe(ft, Pose2<T>{T(leader.x), T(leader.y), T(leader.theta)}, true);
    Command<T> cmd;
    EXPECT_TRUE(is_usable(follower.step(ft, z, slot, scan, T(0.1), cmd)));
    sought = sought || (follower.info().mode != Mode::kFollow &&
                        follower.info().mode != Mode::kAvoid && k > 25);
    f = integrate_unicycle(f, Command<double>{double(cmd.v), double(cmd.omega)}, 0.1);
  }
  EXPECT_TRUE(sought) << "the goal controller never drove";
  return slot_error(f, leader, l_d, psi_d);
}

TYPED_TEST(FollowerTyped, SeeksTheSlotOfAParkedLeader) {
  // from the right of the leader, past the mirror image of the slot
  const SlotError e = seek_the_slot_of_a_parked_leader<TypeParam>(Pose2<double>{-0.5, -2.5, 0}, 60);
  EXPECT_LT(std::abs(e.l), 0.1);
  EXPECT_LT(std::abs(e.psi), 0.1);
}

TEST(Follower, NeverSeenLeaderStops) {
  FollowerController<double, 16> f;
  RayScan<double, 16> s;
  Command<double> cmd{1, 1};
  LeaderObservation<double> z;  // not visible
  EXPECT_EQ(f.step(Pose2<double>{}, z, FormationSlot<double>{}, s, 0.1, cmd),
            Status::kLeaderUnknown);
  EXPECT_EQ(cmd.v, 0.0);
  EXPECT_EQ(cmd.omega, 0.0);
}

TEST(Follower, OccludedLongerThanDeadReckoningHoldsTheEstimate) {
  FollowerController<double, 16> f;
  RayScan<double, 16> s;
  Command<double> cmd;
  LeaderObservation<double> z;
  z.visible = true;
  // leader ahead, moving +x at 0.3 m/s (consecutive measurements 3 cm apart)
  for (int k = 0; k < 30; ++k) {
    z.range = 1.2 + 0.03 * k;
    z.bearing = 0;
    ASSERT_EQ(f.step(Pose2<double>{}, z, FormationSlot<double>{1.2, kPi<double>}, s, 0.1, cmd),
              Status::kOk);
  }
  EXPECT_NEAR(f.leader_estimate().speed, 0.3, 0.01);
  z.visible = false;
  for (int k = 0; k < 60; ++k) {
    ASSERT_EQ(f.step(Pose2<double>{}, z, FormationSlot<double>{1.2, kPi<double>}, s, 0.1, cmd),
              Status::kOk);
  }
  // dead reckoning for 3 s at 0.3 m/s moved the estimate 0.9 m, then it held
  EXPECT_NEAR(f.leader_estimate().position.x(), 1.2 + 0.03 * 29 + 0.9, 0.05);
  EXPECT_FALSE(f.info().leader_visible);
}

TEST(Follower, CommandIsInvariantUnderARigidMotionOfTheWholeScene) {
  // the follower's command depends only on relative geometry
  const Pose2<double> f0{0.3, -0.2, 0.4};
  const Pose2<double> l0{1.5, 0.5, 0.1};
  const double rot = 1.1, tx = 5.0, ty = -3.0;
  auto move = [&](const Pose2<double>& p) {
    return Pose2<double>{tx + std::cos(rot) * p.x - std::sin(rot) * p.y,
                         ty + std::sin(rot) * p.x + std::cos(rot) * p.y, wrap(p.theta + rot)};
  };
  RayScan<double, 16> s;
  FollowerController<double, 16> a, b;
  Command<double> ca, cb;
  const FormationSlot<double> slot{1.2, 2.53};
  ASSERT_EQ(a.step(f0, observe(f0, l0, true), slot, s, 0.1, ca), Status::kOk);
  ASSERT_EQ(b.step(move(f0), observe(move(f0), move(l0), true), slot, s, 0.1, cb), Status::kOk);
  EXPECT_NEAR(ca.v, cb.v, 1e-9);
  EXPECT_NEAR(ca.omega, cb.omega, 1e-9);
}

}  // namespace
}  // namespace vpf

namespace vpf {
namespace {

// a deterministic normal draw for noisy measurements (Box-Muller on a fixed LCG)
struct Noise {
  std::uint64_t s = 12345;

  double u01() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(s >> 11) + 0.5) * 0x1p-53;
  }

  double normal(double sigma) {
    return sigma * std::sqrt(-2 * std::log(u01())) * std::cos(2 * kPi<double> * u01());
  }
};

TEST(LeaderEstimator, HoldsTheHeadingOfAStoppedLeaderUnderNoise) {
  // the leader drives +x and stops at x = 3 the way the VP law arrives (speed
  // 0.4 (1 - exp(-rho/0.5))), then stands for 30 s; measurements: sigma 2 cm, 0.5 degree
  LeaderEstimator<double> est;
  const Params<double> p = default_follower_params<double>();
  Noise n;
  double lx = 1.2;
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    const double rho = 3.0 - lx;
    lx += rho > 0.05 ? 0.1 * 0.4 * (1 - std::exp(-rho / 0.5)) : 0.0;
    LeaderObservation<double> z;
    z.visible = true;
    z.range = lx + n.normal(0.02);
    z.bearing = n.normal(0.0087);
    est.update(Pose2<double>{}, z, 0.1, p);
    if (k > 30) {
      worst = std::max(worst, std::abs(wrap(est.estimate().heading)));
    }
  }
  // finite differences would spin it round; the fit and the confidence weight keep it
  EXPECT_LT(worst, 0.5);  // 200 noise seeds: worst 0.44 rad
  EXPECT_LT(est.estimate().speed, 0.05);
}

TEST(LeaderEstimator, FollowerKeepsItsLeaderEstimateWhileFollowingAnotherRobot) {
  FollowerController<double, 16> f;
  RayScan<double, 16> s;
  Command<double> c;
  const FormationSlot<double> slot{1.2, kPi<double>};
  // leader (id 0) ahead and to the left, heading +y, moving at 0.3 m/s (relative heading)
  LeaderObservation<double> z;
  z.robot_id = 0;
  z.visible = true;
  z.has_heading = true;
  z.relative_heading = kPi<double> / 2;
  for (int k = 0; k < 20; ++k) {
    z.range = 1.5;
    z.bearing = 0.5;
    ASSERT_EQ(f.step(Pose2<double>{}, z, slot, s, 0.1, c), Status::kOk);
  }
  const double heading = f.leader_estimate().heading;
  // follow robot 7 for 2 s (a chain while the leader is occluded)
  LeaderObservation<double> y;
  y.robot_id = 7;
  y.visible = true;
  y.range = 1.0;
  y.bearing = 0.0;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(f.step(Pose2<double>{}, y, slot, s, 0.1, c), Status::kOk);
  }
  ASSERT_NE(f.estimate_of(0), nullptr);
  EXPECT_NEAR(f.estimate_of(0)->heading, heading, 1e-9);
  EXPECT_NEAR(f.estimate_of(0)->occluded_time, 0.0, 1e-9);  // not yet advanced
  // back to the leader, not visible at first: the gap counts as occlusion
  z.visible = false;
  ASSERT_EQ(f.step(Pose2<double>{}, z, slot, s, 0.1, c), Status::kOk);
  EXPECT_NEAR(f.leader_estimate().occluded_time, 2.1, 1e-6);
  EXPECT_NEAR(f.leader_estimate().heading, heading, 1e-9);
}

}  // namespace
}  // namespace vpf
