// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "common/rng.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace vpf::sim {
namespace {

TEST(RngTest, SplitMix64MatchesReferenceValues) {
  // reference outputs of SplitMix64 from state 0 (Vigna's splitmix64.c)
  std::uint64_t s = 0;
  EXPECT_EQ(splitmix64(s), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(s), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(splitmix64(s), 0x06C45D188009454Full);
}

TEST(RngTest, SameKeySameStreamDifferentKeysDiffer) {
  Rng a(42, 3, Purpose::kLaser);
  Rng b(42, 3, Purpose::kLaser);
  Rng c(42, 4, Purpose::kLaser);
  Rng d(42, 3, Purpose::kLeader);
  Rng e(43, 3, Purpose::kLaser);
  int same_c = 0, same_d = 0, same_e = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t x = a.next();
    ASSERT_EQ(x, b.next());
    same_c += x == c.next() ? 1 : 0;
    same_d += x == d.next() ? 1 : 0;
    same_e += x == e.next() ? 1 : 0;
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
  EXPECT_EQ(same_e, 0);
}

TEST(RngTest, PinnedFirstValuesOfAStream) {
  // pins the stream derivation and the distributions (same on every standard library): a
  // change here changes every seed's results and must be deliberate
  Rng a(0, 0, Purpose::kStartPose);
  EXPECT_EQ(a.next(), 0xEBD5E73C394CFA1Full);
  EXPECT_EQ(a.u01(), 0.48635121195197373);
  Rng b(12345, 7, Purpose::kLaser);
  EXPECT_NEAR(b.normal(), -0.020845789627164345, 1e-15);  // libm log/sin/cos may differ by 1 ulp
  EXPECT_EQ(b.bounded(1000), 276u);
}

TEST(RngTest, RobotKeyIsFnv1aOfTheName) {
  EXPECT_EQ(robot_key("a"), 0xAF63DC4C8601EC8Cull);  // FNV-1a 64 reference value
  EXPECT_NE(robot_key("R0"), robot_key("R1"));
  EXPECT_NE(robot_key(""), kWorldStream);
}

TEST(RngTest, U01InUnitIntervalWithUniformMoments) {
  Rng r(7, 0, Purpose::kLaser);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double u = r.u01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
}

TEST(RngTest, BoundedIsInRangeAndUniform) {
  Rng r(9, 1, Purpose::kClutter);
  const std::uint64_t n = 7;
  std::vector<int> counts(n, 0);
  const int draws = 70000;
  for (int k = 0; k < draws; ++k) {
    const std::uint64_t x = r.bounded(n);
    ASSERT_LT(x, n);
    ++counts[static_cast<std::size_t>(x)];
  }
  double chi2 = 0;
  const double expect = static_cast<double>(draws) / static_cast<double>(n);
  for (int c : counts) {
    chi2 += (c - expect) * (c - expect) / expect;
  }
  EXPECT_LT(chi2, 22.5);  // 6 dof, p = 0.001
  EXPECT_EQ(r.bounded(0), 0u);
  EXPECT_EQ(r.bounded(1), 0u);
}

TEST(RngTest, NormalHasUnitMomentsAndIsFinite) {
  Rng r(11, 2, Purpose::kLeader);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = r.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.015);
  Rng q(11, 2, Purpose::kLeader);
  EXPECT_EQ(q.normal(3.0, 0.0), 3.0);  // sigma 0: no draw, exact mean
}

}  // namespace
}  // namespace vpf::sim
