// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The loader's shape rules are the world's (issue #16): a property test over random shapes near
// every limit (weld distance, sliver area, collinear vertices, 1 mm sizes, float corners) that
// whatever the loader accepts, World builds without an exception or a Box2D abort; and the
// red team's regressions, each of which the loader used to accept.

#include "world/shape_rules.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

#include "shapes.hpp"
#include "world/world.hpp"

#include <unistd.h>

namespace vpf {
namespace {

using sim::Scenario;
using sim::ScenarioError;
using sim::Shape;
using sim::Vec2d;
using sim::World;

constexpr double kPi = 3.141592653589793;

// ---- a case that aborts inside Box2D kills the binary: say which case it was ----

std::array<char, 4096> g_current_case{};

extern "C" void report_case_and_abort(int sig) {
  const char head[] = "\nshape_rules_test: Box2D aborted on this case:\n";
  (void)!write(2, head, sizeof head - 1);
  (void)!write(2, g_current_case.data(), strnlen(g_current_case.data(), g_current_case.size()));
  (void)!write(2, "\n", 1);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void set_current_case(const std::string& text) {
  const std::size_t n = std::min(text.size(), g_current_case.size() - 1);
  std::memcpy(g_current_case.data(), text.data(), n);
  g_current_case[n] = '\0';
}

class AbortReporter {
 public:
  AbortReporter() { previous_ = std::signal(SIGABRT, report_case_and_abort); }

  ~AbortReporter() { std::signal(SIGABRT, previous_); }

  AbortReporter(const AbortReporter&) = delete;
  AbortReporter& operator=(const AbortReporter&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
};

// ---- deterministic random shapes near the limits ----

/// A fixed-seed generator with a portable mapping to [0, 1) (std distributions are not).
class Gen {
 public:
  explicit Gen(std::uint64_t seed) : rng_(seed) {}

  double u01() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  double uniform(double a, double b) { return a + (b - a) * u01(); }

  int integer(int lo, int hi) { return lo + static_cast<int>(u01() * (hi - lo + 1)); }

  /// 10^U(lo, hi).
  double log_uniform(double lo, double hi) { return std::pow(10.0, uniform(lo, hi)); }

  /// `limit` scaled by (1 + d) with |d| log-uniform in [1e-9, 1e-1], either sign.
  double near(double limit) {
    const double d = log_uniform(-9, -1);
    return limit * (u01() < 0.5 ? 1 - d : 1 + d);
  }

 private:
  std::mt19937_64 rng_;
};

constexpr double kWeld = 0.0025;     // 0.5 * b2_linearSlop [m]
constexpr double kEpsArea = 1.2e-7;  // about b2_epsilon [m^2]

std::vector<Vec2d> random_polygon(Gen& g, const Vec2d& c) {
  std::vector<Vec2d> p;
  switch (g.integer(0, 4)) {
    case 0: {  // a regular-ish polygon from 0.3 mm to 1 m across
      const int n = g.integer(3, 8);
      const double r = g.log_uniform(-3.5, 0);
      const double phase = g.uniform(0, 2 * kPi);
      for (int k = 0; k < n; ++k) {
        const double a = phase + 2 * kPi * (k + g.uniform(-0.3, 0.3)) / n;
        p.push_back(c + r * g.uniform(0.7, 1.0) * Vec2d(std::cos(a), std::sin(a)));
      }
      break;
    }
    case 1: {  // a regular polygon whose edges are about the weld distance
      const int n = g.integer(3, 8);
      const double edge = g.near(kWeld);
      const double r = edge / (2 * std::sin(kPi / n));
      const double phase = g.uniform(0, 2 * kPi);
      for (int k = 0; k < n; ++k) {
        const double a = phase + 2 * kPi * k / n;
        p.push_back(c + r * Vec2d(std::cos(a), std::sin(a)));
      }
      break;
    }
    case 2: {  // a sliver triangle of area about b2_epsilon
      const double len = g.log_uniform(-2, 1);
      const double h = 2 * g.near(kEpsArea) / len;
      const double a = g.uniform(0, 2 * kPi);
      const Vec2d e(std::cos(a), std::sin(a));
      const Vec2d nrm(-e.y(), e.x());
      p = {c, c + len * e, c + g.uniform(0.1, 0.9) * len * e + h * nrm};
      break;
    }
    case 3: {  // a box-like quad with one vertex pushed just off an edge (nearly collinear)
      const double w = g.log_uniform(-2, 0);
      const double off = g.log_uniform(-12, -4);
      const double a = g.uniform(0, 2 * kPi);
      const Vec2d e(std::cos(a), std::sin(a));
      const Vec2d nrm(-e.y(), e.x());
      p = {c, c + w * e, c + w * e + w * nrm, c + 0.5 * w * e + (w + off) * nrm, c + w * nrm};
      break;
    }
    default: {  // a triangle with two vertices about the weld distance apart
      const double len = g.log_uniform(-2, 0);
      const double a = g.uniform(0, 2 * kPi);
      const Vec2d e(std::cos(a), std::sin(a));
      const Vec2d nrm(-e.y(), e.x());
      const double d = g.near(kWeld);
      p = {c, c + len * e, c + len * e + d * (0.3 * e + nrm).normalized()};
      break;
    }
  }
  return p;
}

Shape random_shape(Gen& g) {
  const Vec2d c(g.uniform(-40, 40), g.uniform(-40, 40));
  Shape s;
  switch (g.integer(0, 4)) {
    case 0:
      s = sim::test::box(c.x(), c.y(), g.near(sim::kMinShapeSize),
                         g.u01() < 0.5 ? g.near(sim::kMinShapeSize) : g.log_uniform(-3, 0),
                         g.uniform(-kPi, kPi));
      break;
    case 1:
      s = sim::test::circle(c.x(), c.y(), g.near(sim::kMinShapeSize));
      break;
    case 2: {
      const double a = g.uniform(0, 2 * kPi);
      s = sim::test::segment(c, c + g.near(sim::kMinShapeSize) * Vec2d(std::cos(a), std::sin(a)));
      break;
    }
    default:
      s.kind = Shape::Kind::kPolygon;
      s.points = random_polygon(g, c);
      break;
  }
  return s;
}

std::string num(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);  // shortest round trip
  std::string out(buf, res.ptr);
  if (out.find_first_of(".eEn") == std::string::npos) {
    out += ".0";
  }
  return out;
}

std::string vec(const Vec2d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + "]";
}

/// A scenario file with one obstacle `s`, far from the robot's start and goal.
std::string scenario_text(const Shape& s) {
  std::string t =
      "description = \"shape rules property\"\n"
      "[world]\nmin = [-60, -60]\nmax = [60, 60]\n"
      "[[robots]]\nname = \"R0\"\nstart = { x = 50.0, y = 50.0 }\ngoal = [55, 55]\n"
      "[[obstacles]]\n";
  switch (s.kind) {
    case Shape::Kind::kBox:
      t += "center = " + vec(s.center) + "\nhalf_extents = " + vec(s.half_extents) +
           "\nangle_deg = " + num(s.angle * 180 / kPi) + "\n";
      break;
    case Shape::Kind::kCircle:
      t += "shape = \"circle\"\ncenter = " + vec(s.center) + "\nradius = " + num(s.radius) + "\n";
      break;
    case Shape::Kind::kPolygon:
    case Shape::Kind::kSegment: {
      t += std::string("shape = \"") + (s.kind == Shape::Kind::kPolygon ? "polygon" : "segment") +
           "\"\npoints = [";
      for (std::size_t k = 0; k < s.points.size(); ++k) {
        t += (k == 0 ? "" : ", ") + vec(s.points[k]);
      }
      t += "]\n";
      break;
    }
  }
  return t;
}

struct Tally {
  int accepted = 0;
  int rejected = 0;
};

TEST(ShapeRulesPropTest, WhateverTheLoaderAcceptsTheWorldBuilds) {
  const AbortReporter reporter;
  Gen g(20260116);
  Tally by_kind[4];
  for (int i = 0; i < 3000; ++i) {
    const Shape s = random_shape(g);
    const std::string text = scenario_text(s);
    set_current_case(text);
    Tally& tally = by_kind[static_cast<int>(s.kind)];
    Scenario sc;
    try {
      sc = sim::load_scenario_text(text, "prop.toml");
    } catch (const ScenarioError& e) {
      ++tally.rejected;
      continue;
    }
    ++tally.accepted;
    EXPECT_NO_THROW((void)World{sc}) << "case " << i << ":\n" << text;
  }
  // the generator straddles every limit: each kind is sometimes accepted, sometimes rejected
  for (const Tally& t : by_kind) {
    EXPECT_GT(t.accepted, 50);
    EXPECT_GT(t.rejected, 50);
  }
}

// the same rule without the TOML round trip, on more cases
TEST(ShapeRulesPropTest, WhateverShapeProblemAcceptsTheWorldBuilds) {
  const AbortReporter reporter;
  Gen g(7);
  int accepted = 0;
  for (int i = 0; i < 6000; ++i) {
    const Shape s = random_shape(g);
    set_current_case(scenario_text(s));
    if (!sim::shape_problem(s).empty()) {
      continue;
    }
    ++accepted;
    Scenario sc;
    sc.world_min = Vec2d(-60, -60);
    sc.world_max = Vec2d(60, 60);
    sc.obstacles.push_back({"o", s});
    EXPECT_NO_THROW((void)World{sc}) << "case " << i << ":\n" << scenario_text(s);
  }
  EXPECT_GT(accepted, 1500);
}

// boundary walls near the single-precision limit of far-out coordinates
TEST(ShapeRulesPropTest, WhateverWorldBoundsTheRulesAcceptTheWorldBuilds) {
  const AbortReporter reporter;
  Gen g(11);
  int accepted = 0;
  int rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    const double far = g.log_uniform(0, 6);
    const Vec2d lo(g.uniform(-far, far), g.uniform(-far, far));
    const double ulp = std::max(std::abs(lo.x()), std::abs(lo.y())) * 6e-8;
    const Vec2d size(g.uniform(0.005, 0.02) + g.uniform(0, 3) * ulp,
                     g.uniform(0.005, 0.02) + g.uniform(0, 3) * ulp);
    Scenario sc;
    sc.world_min = lo;
    sc.world_max = lo + size;
    set_current_case("world [" + num(lo.x()) + ", " + num(lo.y()) + "] + [" + num(size.x()) + ", " +
                     num(size.y()) + "]");
    if (!sim::world_bounds_problem(sc.world_min, sc.world_max).empty()) {
      ++rejected;
      continue;
    }
    ++accepted;
    EXPECT_NO_THROW((void)World{sc});
  }
  EXPECT_GT(accepted, 200);
  EXPECT_GT(rejected, 200);
}

// ---- the red team's shapes (issue #16): the loader used to accept them, World did not ----

std::string with_obstacle(const std::string& obstacle) {
  return "description = \"red team\"\n"
         "[world]\nmin = [0, 0]\nmax = [10, 10]\n"
         "[[robots]]\nname = \"R0\"\nstart = { x = 1, y = 1 }\ngoal = [8, 8]\n"
         "[[obstacles]]\n" +
         obstacle;
}

void expect_rejected_at(const std::string& text, const std::string& where_key) {
  try {
    (void)sim::load_scenario_text(text, "rt.toml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("rt.toml:" + where_key), std::string::npos) << e.what();
  }
}

TEST(ShapeRulesTest, SliverTriangleIsRejectedAtItsPointsNotAbortedInBox2D) {
  expect_rejected_at(
      with_obstacle("shape = \"polygon\"\npoints = [[5.0,3.5],[7.0,3.5],[6.0,3.5000001]]\n"),
      "11:10: obstacles[0].points: polygon Box2D cannot build: area");
}

TEST(ShapeRulesTest, ShapesOfAMillimetreAreRejectedAtTheirKey) {
  expect_rejected_at(with_obstacle("shape = \"circle\"\ncenter = [5, 5]\nradius = 0.001\n"),
                     "12:10: obstacles[0].radius:");
  expect_rejected_at(with_obstacle("center = [5, 5]\nhalf_extents = [0.001, 0.5]\n"),
                     "11:16: obstacles[0].half_extents:");
  expect_rejected_at(with_obstacle("min = [5, 5]\nmax = [5.0015, 6]\n"), "11:7: obstacles[0].max:");
  expect_rejected_at(with_obstacle("shape = \"segment\"\npoints = [[5, 5], [5.0005, 5]]\n"),
                     "11:10: obstacles[0].points:");
  expect_rejected_at(with_obstacle("shape = \"polygon\"\n"
                                   "points = [[5, 5], [5.002, 5], [5.002, 5.002], [5, 5.002]]\n"),
                     "11:10: obstacles[0].points: polygon Box2D cannot build: vertices");
}

TEST(ShapeRulesTest, ATwoCentimetreOctagonIsAcceptedAndBuilt) {
  std::string pts;
  for (int k = 0; k < 8; ++k) {
    const double a = 0.1 + 2 * kPi * k / 8;
    pts += (k == 0 ? "" : ", ") + vec(Vec2d(5 + 0.01 * std::cos(a), 5 + 0.01 * std::sin(a)));
  }
  const Scenario sc = sim::load_scenario_text(
      with_obstacle("shape = \"polygon\"\npoints = [" + pts + "]\n"), "rt.toml");
  EXPECT_NO_THROW((void)World{sc});
}

TEST(ShapeRulesTest, WorldCornersThatCollapseInSinglePrecisionAreRejectedAtWorldMax) {
  expect_rejected_at(
      "description = \"far and small\"\n"
      "[randomization]\nstart_xy = 0\n"
      "[world]\nmin = [999999.98, 999999.98]\nmax = [1000000, 1000000]\n"
      "[controller]\nradius = 0.001\nv_max = 0.01\neps_goal = 0.0001\n"
      "[[robots]]\nname = \"R0\"\nstart = { x = 999999.99, y = 999999.99 }\n"
      "goal = [999999.991, 999999.991]\n",
      "6:7: world.max:");
}

TEST(ShapeRulesTest, ClutterSmallerThanTheWorldBuildsIsRejected) {
  const std::string base = with_obstacle("center = [5, 5]\nhalf_extents = [0.5, 0.5]\n");
  expect_rejected_at(base + "[clutter]\nbox_half_min = 0.0005\n", "13:16: clutter.box_half_min:");
  expect_rejected_at(base + "[clutter]\npillar_radius_min = 0.001\n",
                     "13:21: clutter.pillar_radius_min:");
}

TEST(ShapeRulesTest, WorldRefusesWhatTheRulesRefuseWithTheSameMessage) {
  Scenario sc;
  sc.world_min = Vec2d(0, 0);
  sc.world_max = Vec2d(10, 10);
  Shape sliver;
  sliver.kind = Shape::Kind::kPolygon;
  sliver.points = {Vec2d(5.0, 3.5), Vec2d(7.0, 3.5), Vec2d(6.0, 3.5000001)};
  sc.obstacles.push_back({"s", sliver});
  try {
    (void)World{sc};
    ADD_FAILURE() << "World built a sliver Box2D asserts on";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "world: " + sim::shape_problem(sliver));
  }
}

}  // namespace
}  // namespace vpf
