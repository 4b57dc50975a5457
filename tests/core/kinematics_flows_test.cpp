// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include <cmath>

#include <gtest/gtest.h>

#include <vpf/flows.hpp>
#include <vpf/kinematics.hpp>

namespace vpf {
namespace {

TEST(Kinematics, ArcIntegrationIsExact) {
  // a quarter circle of radius 1: v = 1, omega = 1 for pi/2 seconds
  const Pose2<double> p =
      integrate_unicycle(Pose2<double>{}, Command<double>{1, 1}, kPi<double> / 2);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 1.0, 1e-12);
  EXPECT_NEAR(p.theta, kPi<double> / 2, 1e-12);
  // many small steps give the same pose as one big one (exact, not Euler)
  Pose2<double> q{};
  for (int i = 0; i < 1000; ++i) {
    q = integrate_unicycle(q, Command<double>{1, 1}, kPi<double> / 2000);
  }
  EXPECT_NEAR(q.x, p.x, 1e-9);
  EXPECT_NEAR(q.y, p.y, 1e-9);
}

TEST(Kinematics, StraightLineAndNonFiniteInput) {
  const Pose2<double> p = integrate_unicycle(Pose2<double>{1, 2, 0.5}, Command<double>{2, 0}, 0.5);
  EXPECT_NEAR(p.x, 1 + std::cos(0.5), 1e-12);
  EXPECT_NEAR(p.y, 2 + std::sin(0.5), 1e-12);
  const Pose2<double> same =
      integrate_unicycle(Pose2<double>{1, 2, 0.5}, Command<double>{std::nan(""), 0}, 0.5);
  EXPECT_EQ(same.x, 1.0);
}

TEST(Kinematics, WheelSaturationKeepsCurvature) {
  const Command<double> want{0.8, 4.0};
  const Command<double> got = saturate_wheels(want, 0.33, 1.0);
  const WheelSpeeds<double> w = to_wheels(got, 0.33);
  EXPECT_LE(std::max(std::abs(w.left), std::abs(w.right)), 1.0 + 1e-12);
  EXPECT_NEAR(got.omega / got.v, want.omega / want.v, 1e-12);
  const Command<double> small = saturate_wheels(Command<double>{0.1, 0.1}, 0.33, 1.0);
  EXPECT_EQ(small.v, 0.1);  // within limits: unchanged
}

TEST(Kinematics, AccelerationLimits) {
  const Command<double> c =
      limit_acceleration(Command<double>{0, 0}, Command<double>{1, -3}, 0.5, 2.0, 0.1);
  EXPECT_NEAR(c.v, 0.05, 1e-12);
  EXPECT_NEAR(c.omega, -0.2, 1e-12);
}

TEST(Flows, SourceIsRadialAndDecaysAsOneOverR) {
  const Vec2<double> c(1, 1);
  const Vec2<double> u1 = flow::source(Vec2<double>(2, 1), c, 2 * kPi<double>);
  const Vec2<double> u2 = flow::source(Vec2<double>(3, 1), c, 2 * kPi<double>);
  EXPECT_NEAR(u1.x(), 1.0, 1e-12);
  EXPECT_NEAR(u1.y(), 0.0, 1e-12);
  EXPECT_NEAR(u2.x(), 0.5, 1e-12);
  const Vec2<double> sink = flow::source(Vec2<double>(2, 1), c, -2 * kPi<double>);
  EXPECT_NEAR(sink.x(), -1.0, 1e-12);
}

TEST(Flows, VortexIsTangentialCounterClockwise) {
  const Vec2<double> u = flow::vortex(Vec2<double>(1, 0), Vec2<double>(0, 0), 2 * kPi<double>);
  EXPECT_NEAR(u.x(), 0.0, 1e-12);
  EXPECT_NEAR(u.y(), 1.0, 1e-12);
  const Vec2<double> s =
      flow::spiral_vortex(Vec2<double>(1, 0), Vec2<double>(0, 0), 2 * kPi<double>, 2 * kPi<double>);
  EXPECT_NEAR(std::atan2(s.y(), s.x()), kPi<double> / 4, 1e-12);  // 45-degree spiral
}

TEST(Flows, DoubletMatchesNumericalGradientOfItsPotential) {
  const double k = 1.7, dir = 0.3;
  const Vec2<double> c(0.5, -0.2), p(1.3, 0.9);
  auto phi = [&](double x, double y) {
    const Vec2<double> q = rotate(Vec2<double>(x - c.x(), y - c.y()), -dir);
    return -k * q.x() / (2 * kPi<double> * q.squaredNorm());
  };
  const double h = 1e-6;
  const Vec2<double> num((phi(p.x() + h, p.y()) - phi(p.x() - h, p.y())) / (2 * h),
                         (phi(p.x(), p.y() + h) - phi(p.x(), p.y() - h)) / (2 * h));
  const Vec2<double> u = flow::doublet(p, c, k, dir);
  EXPECT_NEAR(u.x(), num.x(), 1e-6);
  EXPECT_NEAR(u.y(), num.y(), 1e-6);
}

TEST(Flows, SingularPointGivesZeroNotNaN) {
  const Vec2<double> c(1, 1);
  EXPECT_EQ(flow::source(c, c, 1.0).norm(), 0.0);
  EXPECT_EQ(flow::vortex(c, c, 1.0).norm(), 0.0);
  EXPECT_EQ(flow::doublet(c, c, 1.0, 0.0).norm(), 0.0);
  EXPECT_NEAR(flow::uniform(2.0, kPi<double> / 2).y(), 2.0, 1e-12);
}

}  // namespace
}  // namespace vpf
