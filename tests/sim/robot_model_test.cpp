// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The robot model between ground truth and a controller (issue #19): the localisation's error
// statistics and dead reckoning, the drive's latency and acceleration limits, and the keys
// that choose them.

#include "run/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf::sim {
namespace {

constexpr double kTc = 0.1;

LocalisationSpec model(double rate_hz, double tau_s, double odometry_sigma) {
  LocalisationSpec s;
  s.mode = LocalisationSpec::Mode::kModel;
  s.rate_hz = rate_hz;
  s.correlation_time = tau_s;
  s.odometry_sigma = odometry_sigma;
  return s;
}

TEST(LocaliserTest, OracleIsTheTruth) {
  LocalisationSpec oracle;
  oracle.mode = LocalisationSpec::Mode::kOracle;
  Localiser loc(oracle, kTc, Rng(1, 2, Purpose::kLocalisation));
  const Pose2d p{1.5, -2.0, 0.3};
  const Pose2d e = loc.update(p);
  EXPECT_EQ(e.x, p.x);
  EXPECT_EQ(e.y, p.y);
  EXPECT_EQ(e.theta, p.theta);
  EXPECT_EQ(loc.odometry().x, p.x);
  EXPECT_EQ(loc.odometry().theta, p.theta);
}

// The odometry frame (REP-105) starts at the first fix and then only integrates odometry: on
// a straight drive with fixes every tick it moves by the drive, tick by tick, while the
// map-frame estimate jumps with every fix.
TEST(LocaliserTest, OdometryFrameDoesNotJumpAtFixes) {
  Localiser loc(model(10, 0, 0), kTc, Rng(5, 9, Purpose::kLocalisation));
  Pose2d truth{0, 0, 0};
  const Pose2d first = loc.update(truth);
  EXPECT_EQ(loc.odometry().x, first.x);
  EXPECT_EQ(loc.odometry().y, first.y);
  double largest_map_step = 0;
  Pose2d last_map = first, last_odometry = loc.odometry();
  for (int k = 1; k < 50; ++k) {
    truth.x += 0.04;
    const Pose2d e = loc.update(truth);
    const Pose2d o = loc.odometry();
    EXPECT_NEAR(std::hypot(o.x - last_odometry.x, o.y - last_odometry.y), 0.04, 1e-9);
    EXPECT_NEAR(o.theta, first.theta, 1e-12);
    largest_map_step =
        std::max(largest_map_step, std::abs(std::hypot(e.x - last_map.x, e.y - last_map.y) - 0.04));
    last_map = e;
    last_odometry = o;
  }
  EXPECT_GT(largest_map_step, 0.03);  // white fixes of sigma 3 cm per axis
}

// A fix every tick with white error: the error has the configured standard deviation.
TEST(LocaliserTest, FixErrorHasTheConfiguredSpread) {
  Localiser loc(model(10, 0, 0), kTc, Rng(7, 3, Purpose::kLocalisation));
  double sx = 0, sxx = 0, st = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Pose2d truth{0.01 * k, 2.0, 0.5};
    const Pose2d e = loc.update(truth);
    sx += e.x - truth.x;
    sxx += (e.x - truth.x) * (e.x - truth.x);
    st += (e.theta - truth.theta) * (e.theta - truth.theta);
  }
  EXPECT_NEAR(sx / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sxx / n), 0.03, 0.002);
  EXPECT_NEAR(std::sqrt(st / n), 0.017453292519943295, 0.001);
}

// Gauss-Markov: consecutive fixes 0.2 s apart with tau = 2 s correlate by exp(-0.1).
TEST(LocaliserTest, FixErrorWandersWithTheCorrelationTime) {
  Localiser loc(model(5, 2.0, 0), kTc, Rng(11, 5, Purpose::kLocalisation));
  std::vector<double> err;
  for (int k = 0; k < 40000; ++k) {
    const Pose2d truth{0, 0, 0};
    const Pose2d e = loc.update(truth);
    if (k % 2 == 0) {
      err.push_back(e.x);
    }
  }
  double c0 = 0, c1 = 0;
  for (std::size_t i = 1; i < err.size(); ++i) {
    c0 += err[i] * err[i];
    c1 += err[i] * err[i - 1];
  }
  EXPECT_NEAR(c1 / c0, std::exp(-0.1), 0.02);
  EXPECT_NEAR(std::sqrt(c0 / static_cast<double>(err.size())), 0.03, 0.003);
}

// Between fixes the estimate follows the robot's motion: without odometry noise its error stays
// the last fix's; with noise it drifts, more the farther the robot drives.
TEST(LocaliserTest, DeadReckonsBetweenFixes) {
  Localiser exact(model(1, 0, 0), kTc, Rng(3, 1, Purpose::kLocalisation));
  Pose2d truth{0, 0, 0};
  const Pose2d first = exact.update(truth);
  const double et = first.theta - truth.theta;
  for (int k = 1; k < 10; ++k) {  // 0.9 s of a straight drive at 0.4 m/s: no fix (1 Hz)
    truth.x += 0.04;
    const Pose2d e = exact.update(truth);
    // the estimate moved 0.04 m per tick along its own (slightly wrong) heading
    EXPECT_NEAR(e.theta - truth.theta, et, 1e-12);
    EXPECT_NEAR(e.x, first.x + 0.04 * k * std::cos(first.theta), 1e-9);
    EXPECT_NEAR(e.y, first.y + 0.04 * k * std::sin(first.theta), 1e-9);
  }
  double drift_short = 0, drift_long = 0;
  for (int trial = 0; trial < 400; ++trial) {
    LocalisationSpec s = model(1, 0, 0.05);
    s.sigma_xy = 0;
    s.sigma_theta = 0;
    Localiser noisy(s, kTc,
                    Rng(static_cast<std::uint64_t>(100 + trial), 1, Purpose::kLocalisation));
    Pose2d t{0, 0, 0};
    (void)noisy.update(t);
    for (int k = 1; k < 10; ++k) {
      t.x += 0.04;
      const Pose2d e = noisy.update(t);
      const double d = std::hypot(e.x - t.x, e.y - t.y);
      if (k == 2) {
        drift_short += d;  // after 0.08 m
      } else if (k == 9) {
        drift_long += d;  // after 0.36 m
      }
    }
  }
  EXPECT_GT(drift_short, 0.0);
  EXPECT_GT(drift_long, 2.0 * drift_short);
}

ActuatorSpec ideal_drive() {
  ActuatorSpec a;
  a.a_max = 0;
  a.alpha_max = 0;
  a.latency = 0;
  return a;
}

TEST(DriveTest, LatencyDelaysTheCommandByWholeTicks) {
  ActuatorSpec a = ideal_drive();
  a.latency = 0.2;
  Drive d(a, kTc);
  EXPECT_EQ(d.step({0.3, 0.1}).v, 0.0);
  EXPECT_EQ(d.step({0.2, 0.0}).v, 0.0);
  EXPECT_EQ(d.step({0.1, 0.0}).v, 0.3);
  EXPECT_EQ(d.step({0.0, 0.0}).v, 0.2);
  EXPECT_EQ(d.step({0.0, 0.0}).v, 0.1);
  Drive ideal(ideal_drive(), kTc);
  EXPECT_EQ(ideal.step({0.3, -0.2}).omega, -0.2);  // zero limits and latency: an ideal drive
}

TEST(DriveTest, AccelerationLimitsRampTheVelocity) {
  ActuatorSpec a = ideal_drive();
  a.a_max = 1.0;
  a.alpha_max = 3.0;
  Drive d(a, kTc);
  EXPECT_NEAR(d.step({0.4, 1.0}).v, 0.1, 1e-12);
  EXPECT_NEAR(d.actual().omega, 0.3, 1e-12);
  EXPECT_NEAR(d.step({0.4, 1.0}).v, 0.2, 1e-12);
  EXPECT_NEAR(d.step({0.4, 1.0}).v, 0.3, 1e-12);
  EXPECT_NEAR(d.step({0.4, 1.0}).v, 0.4, 1e-12);
  EXPECT_NEAR(d.step({0.0, 0.0}).v, 0.3, 1e-12);  // braking is limited too
}

// The keys: top-level defaults, a robot's own table over them, and the canonical text.
TEST(RobotModelKeysTest, TablesSetEveryRobotAndARobotsOwnWins) {
  const Scenario s = load_scenario("narrow_passage", {{"localisation.mode", "\"model\""},
                                                      {"localisation.sigma_xy", "0.05"},
                                                      {"actuators.a_max", "0.8"},
                                                      {"actuators.latency", "0.2"}});
  for (const RobotSpec& r : s.robots) {
    EXPECT_EQ(r.localisation.mode, LocalisationSpec::Mode::kModel) << r.name;
    EXPECT_EQ(r.localisation.sigma_xy, 0.05) << r.name;
    EXPECT_EQ(r.actuators.a_max, 0.8) << r.name;
    EXPECT_EQ(r.actuators.latency, 0.2) << r.name;
  }
  const std::string text = canonical_text(s);
  EXPECT_NE(text.find("[robots.localisation]\nmode = \"model\"\nrate_hz = 5.0\nsigma_xy = 0.05\n"),
            std::string::npos);
  EXPECT_NE(text.find("[robots.actuators]\na_max = 0.8\n"), std::string::npos);
  // the defaults are a real robot (issue #19): localised, a drive with limits and one period
  // of latency, labels from its own radio
  const Scenario d = load_scenario("narrow_passage");
  for (const RobotSpec& r : d.robots) {
    EXPECT_EQ(r.localisation.mode, LocalisationSpec::Mode::kModel) << r.name;
    EXPECT_EQ(r.actuators.a_max, 1.0) << r.name;
    EXPECT_EQ(r.actuators.alpha_max, 3.0) << r.name;
    EXPECT_EQ(r.actuators.latency, d.control_period) << r.name;
    EXPECT_EQ(r.sensor.labels, SensorSpec::Labels::kNeighbours) << r.name;
  }
  // the latency's default is one control period, whatever the period
  const Scenario slow = load_scenario("narrow_passage", {{"run.control_period", "0.2"}});
  EXPECT_EQ(slow.robots[0].actuators.latency, 0.2);
}

// The models act in a run: a late, limited drive makes the same seed take longer, and the
// outputs stay deterministic.
TEST(RobotModelKeysTest, ARealDriveAndLocalisationChangeTheRunDeterministically) {
  const Scenario ideal = load_scenario("transfer_1", {{"localisation.mode", "\"oracle\""},
                                                      {"actuators.a_max", "0"},
                                                      {"actuators.alpha_max", "0"},
                                                      {"actuators.latency", "0"}});
  const Scenario real = load_scenario("transfer_1");
  const SeedResult a = run_seed(ideal, 0);
  const SeedResult b = run_seed(real, 0);
  const SeedResult b2 = run_seed(real, 0);
  ASSERT_EQ(a.outcome, "success");
  ASSERT_EQ(b.outcome, "success");
  EXPECT_NE(a.path_length_m, b.path_length_m);
  EXPECT_EQ(b.path_length_m, b2.path_length_m);
  EXPECT_EQ(b.time_s, b2.time_s);
  EXPECT_EQ(b.collisions, 0);
}

}  // namespace
}  // namespace vpf::sim
