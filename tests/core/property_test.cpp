// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Property: any input gives a finite, bounded command, or a stop with a status saying why.
// Our own generator (reproducible everywhere); VPF_PROPERTY_ITERATIONS sets the count
// (the `full` CI mode runs millions), VPF_PROPERTY_SEED the seed.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include <vpf/controller.hpp>

#include "scalar_names.hpp"

namespace vpf {
namespace {

class Gen {
 public:
  explicit Gen(std::uint64_t seed) : s_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  double u01() { return static_cast<double>(next() >> 11) * 0x1p-53; }

  double uniform(double a, double b) { return a + (b - a) * u01(); }

  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

  /// A value that is usually sensible and sometimes adversarial.
  double adversarial(double lo, double hi) {
    switch (below(16)) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -std::numeric_limits<double>::infinity();
      case 3:
        return 0.0;
      case 4:
        return uniform(-1e30, 1e30);
      case 5:
        return std::numeric_limits<double>::denorm_min();
      case 6:
        return -uniform(lo, hi);
      default:
        return uniform(lo, hi);
    }
  }

 private:
  std::uint64_t s_;
};

long iterations() {
  const char* e = std::getenv("VPF_PROPERTY_ITERATIONS");
  return e != nullptr ? std::atol(e) : 1000000;
}

std::uint64_t seed() {
  const char* e = std::getenv("VPF_PROPERTY_SEED");
  return e != nullptr ? std::strtoull(e, nullptr, 10) : 20261212ULL;
}

template <class T, int N>
void fill_random_scan(Gen& g, RayScan<T, N>& s) {
  s.clear();
  s.full_circle = g.below(4) != 0;
  s.range_max = T(g.below(10) == 0 ? g.adversarial(0.1, 10) : g.uniform(0.5, 10));
  const int n = g.below(N + 1);
  const bool sorted = g.below(8) != 0;
  for (int k = 0; k < n; ++k) {
    const double a = sorted ? -M_PI + (k + 0.5) * 2 * M_PI / n : g.adversarial(-4, 4);
    double r = g.below(3) == 0 ? g.adversarial(0, 6) : g.uniform(0, 6);
    const HitClass c = static_cast<HitClass>(g.below(3));
    (void)s.push_back(T(a), T(r), c, g.below(5));
  }
  if (g.below(50) == 0) {
    s.overflow = true;
  }
}

template <class T>
Params<T> random_params(Gen& g) {
  Params<T> p = default_params<T>();
  p.method = static_cast<Method>(g.below(6));  // 5: not an enumerator, the VP law
  p.escape = g.below(2) == 0;
  p.omega_mode = g.below(3) == 0 ? OmegaMode::kPaperSum : OmegaMode::kResultant;
  p.speed_mode = g.below(3) == 0 ? SpeedMode::kMagnitude : SpeedMode::kProjection;
  p.obstacle_mode = g.below(3) == 0 ? ObstacleMode::kClosest : ObstacleMode::kAllClusters;
  p.vortex_sign = static_cast<VortexSign>(g.below(5));  // 4: not an enumerator, the goal rule
  p.k_t = T(g.uniform(0, 1));
  p.k_n = T(g.uniform(0, 1));
  p.trap_window = T(g.uniform(0.5, 10));
  if (g.below(20) == 0) {
    p.v_max = T(g.adversarial(0, 2));  // sometimes invalid
  }
  if (g.below(20) == 0) {
    p.rho_floor = T(g.adversarial(0, 0.1));
  }
  return p;
}

template <class T>
void check_command(const Command<T>& c, Status s, const Params<T>& p, long i) {
  ASSERT_TRUE(std::isfinite(c.v) && std::isfinite(c.omega)) << "iteration " << i;
  if (!is_usable(s)) {
    ASSERT_EQ(c.v, T(0)) << "iteration " << i << " status " << to_string(s);
    ASSERT_EQ(c.omega, T(0)) << "iteration " << i;
    return;
  }
  ASSERT_LE(std::abs(c.v), p.v_max) << "iteration " << i;
  ASSERT_LE(std::abs(c.omega), p.omega_max) << "iteration " << i;
}

// up to 5 neighbours anywhere, moving anyhow, some of them not finite (kOrca reads them)
template <class T>
Neighbours<T> random_neighbours(Gen& g, std::array<NeighbourState<T>, 5>& buf) {
  const int n = static_cast<int>(g.below(6));
  for (int k = 0; k < n; ++k) {
    auto& s = buf[static_cast<std::size_t>(k)];
    s.id = static_cast<std::int32_t>(g.below(8)) - 1;
    s.position = Vec2<T>(T(g.adversarial(-20, 20)), T(g.adversarial(-20, 20)));
    s.velocity = Vec2<T>(T(g.adversarial(-2, 2)), T(g.adversarial(-2, 2)));
    s.radius = T(g.adversarial(0, 1));
  }
  return Neighbours<T>{g.below(20) == 0 ? nullptr : buf.data(), n};
}

template <class T>
class PropertyTyped : public ::testing::Test {};

TYPED_TEST_SUITE(PropertyTyped, testing::Scalars, testing::ScalarNames);

TYPED_TEST(PropertyTyped, GoalControllerAlwaysFiniteAndBounded) {
  using T = TypeParam;
  Gen g(seed());
  RayScan<T, 64> scan;
  GoalController<T, 64, 8> ctl;
  const long n = iterations();
  for (long i = 0; i < n; ++i) {
    if (i % 200 == 0) {
      ctl.set_params(random_params<T>(g));  // keep state across ticks in between
    }
    fill_random_scan(g, scan);
    const Pose2<T> pose{T(g.adversarial(-20, 20)), T(g.adversarial(-20, 20)),
                        T(g.adversarial(-7, 7))};
    const Vec2<T> goal(T(g.adversarial(-20, 20)), T(g.adversarial(-20, 20)));
    const T dt = T(g.below(10) == 0 ? g.adversarial(0, 1) : 0.1);
    Command<T> cmd{T(123), T(456)};
    std::array<NeighbourState<T>, 5> buf{};
    const Status s = ctl.step(pose, goal, scan, random_neighbours(g, buf), dt, cmd);
    check_command(cmd, s, ctl.params(), i);
    if (::testing::Test::HasFatalFailure()) {
      return;
    }
  }
}

TYPED_TEST(PropertyTyped, FollowerAlwaysFiniteAndBounded) {
  using T = TypeParam;
  Gen g(seed() + 1);
  RayScan<T, 64> scan;
  FollowerController<T, 64, 8> ctl;
  const long n = iterations();
  for (long i = 0; i < n; ++i) {
    if (i % 200 == 0) {
      ctl.set_params(random_params<T>(g));
    }
    fill_random_scan(g, scan);
    const Pose2<T> pose{T(g.adversarial(-20, 20)), T(g.adversarial(-20, 20)),
                        T(g.adversarial(-7, 7))};
    LeaderObservation<T> z;
    z.visible = g.below(4) != 0;
    z.range = T(g.adversarial(0, 5));
    z.bearing = T(g.adversarial(-4, 4));
    z.has_heading = g.below(2) == 0;
    z.relative_heading = T(g.adversarial(-4, 4));
    z.oracle = g.below(10) == 0;
    z.oracle_pose = Pose2<T>{T(g.adversarial(-20, 20)), T(g.adversarial(-20, 20)), T(0)};
    z.oracle_v = T(g.adversarial(0, 1));
    const FormationSlot<T> slot{T(g.adversarial(0.5, 2)), T(g.adversarial(-4, 4))};
    const T dt = T(g.below(10) == 0 ? g.adversarial(0, 1) : 0.1);
    Command<T> cmd{T(123), T(456)};
    std::array<NeighbourState<T>, 5> buf{};
    const Status s = ctl.step(pose, z, slot, scan, random_neighbours(g, buf), dt, cmd);
    check_command(cmd, s, ctl.params(), i);
    if (::testing::Test::HasFatalFailure()) {
      return;
    }
  }
}

}  // namespace
}  // namespace vpf
