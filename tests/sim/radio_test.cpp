// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// The simulated radio and the scan labels of issue #19: what is heard (range, latency, loss,
// noise), that it is deterministic, and runs with each kind of labels.

#include "run/radio.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpf/sim/run.hpp>
#include <vpf/sim/scenario.hpp>

namespace vpf {
namespace {

using sim::CommsSpec;
using sim::Pose2d;
using sim::Radio;
using sim::RadioState;
using sim::Scenario;

// three robots on a line: A at x = 1, B at x = 4, C at x = 30 (out of B's 10 m range)
Scenario three_robots(const CommsSpec& comms) {
  Scenario s;
  s.world_min = {0, 0};
  s.world_max = {40, 10};
  s.comms = comms;
  for (const char* name : {"A", "B", "C"}) {
    sim::RobotSpec r;
    r.name = name;
    s.robots.push_back(r);
  }
  return s;
}

std::vector<RadioState> states(double t) {
  std::vector<RadioState> out(3);
  out[0].pose = Pose2d{1 + 0.4 * t, 5, 0};  // A drives +x at 0.4 m/s
  out[0].v = 0.4;
  out[1].pose = Pose2d{4, 5, 0};
  out[2].pose = Pose2d{30, 5, 0};
  for (auto& s : out) {
    s.radius = 0.25;
    s.sent_pose = s.pose;  // each knows its pose exactly, now
    s.sent_stamp = t;
  }
  return out;
}

CommsSpec exact() {
  CommsSpec c;
  c.loss = 0;
  c.position_sigma = 0;
  c.heading_sigma = 0;
  return c;
}

TEST(RadioTest, HeardAfterTheLatencyWithinRangeOnly) {
  const Scenario s = three_robots(exact());
  Radio radio(s, 1, {true, true, true});
  Pose2d p;
  radio.tick(0.0, states(0.0));
  EXPECT_FALSE(radio.table(1).predicted(0, 0.0, p));  // still on the air (latency 0.1 s)
  radio.tick(0.1, states(0.1));
  ASSERT_TRUE(radio.table(1).predicted(0, 0.1, p));
  EXPECT_NEAR(p.x, 1.04, 1e-12);  // sent at t = 0 from x = 1, predicted 0.1 s at 0.4 m/s
  EXPECT_TRUE(radio.table(0).predicted(1, 0.1, p));
  EXPECT_FALSE(radio.table(1).predicted(2, 0.1, p));  // C is 26 m away
  EXPECT_FALSE(radio.table(2).predicted(1, 0.1, p));
  EXPECT_FALSE(radio.table(1).predicted(1, 0.1, p));  // nobody hears itself
  // a robot that does not listen keeps an empty table
  Radio deaf(s, 1, {true, false, true});
  deaf.tick(0.0, states(0.0));
  deaf.tick(0.1, states(0.1));
  EXPECT_EQ(deaf.table(1).size(), 0);
  EXPECT_EQ(deaf.table(0).size(), 1);
}

TEST(RadioTest, LossAndNoiseAreDrawnPerSeedAndReproducible) {
  CommsSpec c;  // the defaults: 5 % loss, 5 cm and 1 degree of noise
  c.loss = 0.5;
  const Scenario s = three_robots(c);
  const auto heard = [&](std::uint64_t seed) {
    Radio radio(s, seed, {true, true, true});
    std::vector<double> xs;
    for (int k = 0; k < 40; ++k) {
      const double t = 0.1 * k;
      radio.tick(t, states(t));
      Pose2d p;
      xs.push_back(radio.table(1).predicted(0, t, p) ? p.x : -1.0);
    }
    return xs;
  };
  const std::vector<double> a = heard(7);
  EXPECT_EQ(a, heard(7));
  EXPECT_NE(a, heard(8));
  // at 50 % loss some message reaches B, and the estimate is near the truth when it does
  int known = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] >= 0) {
      ++known;
      EXPECT_NEAR(a[k], 1 + 0.4 * 0.1 * static_cast<double>(k), 0.2) << k;
    }
  }
  EXPECT_GT(known, 20);
  // everything lost: nothing heard
  c.loss = 1;
  Radio silent(three_robots(c), 7, {true, true, true});
  for (int k = 0; k < 10; ++k) {
    silent.tick(0.1 * k, states(0.1 * k));
  }
  EXPECT_EQ(silent.table(1).size(), 0);
}

TEST(RadioTest, LabelsOfAScan) {
  sim::Scan scan;
  ASSERT_TRUE(scan.push_back(0.0, 1.0, HitClass::kRobot, 2));
  ASSERT_TRUE(scan.push_back(0.5, 2.0, HitClass::kStatic, -1));
  ASSERT_TRUE(scan.push_back(1.0, kInf<double>, HitClass::kNone, -1));
  sim::SensorSpec spec;
  spec.labels = sim::SensorSpec::Labels::kOracle;  // the ablation (the default is kNeighbours)
  sim::Scan oracle = scan;
  sim::label_scan(spec, nullptr, Pose2d{}, 0.0, oracle);
  EXPECT_EQ(oracle.hit[0], HitClass::kRobot);
  EXPECT_EQ(oracle.robot_id[0], 2);
  for (const auto labels : {sim::SensorSpec::Labels::kNone, sim::SensorSpec::Labels::kNeighbours}) {
    spec.labels = labels;
    sim::Scan plain = scan;
    sim::label_scan(spec, nullptr, Pose2d{}, 0.0, plain);  // no table: nothing known
    EXPECT_EQ(plain.hit[0], HitClass::kStatic);
    EXPECT_EQ(plain.robot_id[0], -1);
    EXPECT_EQ(plain.hit[1], HitClass::kStatic);
    EXPECT_EQ(plain.hit[2], HitClass::kNone);
  }
}

TEST(RadioTest, NeighbourLabelsCrossTheNarrowPassage) {
  // the first seeds of the formation through the 1.0 m gap, with the labels a robot's own
  // firmware can know; the same bytes twice
  const Scenario s = sim::load_scenario("narrow_passage", {{"sensor.labels", "\"neighbours\""}});
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const sim::SeedResult a = sim::run_seed(s, seed, sim::RunOptions{});
    EXPECT_EQ(a.outcome, "success") << seed;
    EXPECT_EQ(a.collisions, 0) << seed;
    const sim::SeedResult b = sim::run_seed(s, seed, sim::RunOptions{});
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
    for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
      ASSERT_EQ(a.trajectory[k].x_m, b.trajectory[k].x_m) << seed << " " << k;
      ASSERT_EQ(a.trajectory[k].y_m, b.trajectory[k].y_m) << seed << " " << k;
    }
  }
}

}  // namespace
}  // namespace vpf
