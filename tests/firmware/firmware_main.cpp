// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// A bare-metal Cortex-M4F image that links the core: per "control interrupt", one radio message
// into the neighbour table, the laser scan labelled from it, one goal step and one follower step.
// Built by tests/firmware/build.cmake; it is never run, the link is the test.
#include <vpf/vpf.hpp>

namespace {
vpf::GoalController<float, 64, 8> g_goal;          // NOLINT: firmware singletons
vpf::FollowerController<float, 64, 8> g_follower;  // NOLINT
vpf::RayScan<float, 64> g_scan;                    // NOLINT
vpf::NeighbourTable<float, 8> g_neighbours;        // NOLINT
volatile float g_range_register[64];               // NOLINT: stands in for the sensor
volatile float g_radio_register[6];                // NOLINT: stands in for the radio
volatile float g_out[4];                           // NOLINT: stands in for the motor driver
}  // namespace

extern "C" __attribute__((noinline)) void vpf_control_tick() {
  g_scan.clear();
  for (int k = 0; k < 64; ++k) {
    const float a = -3.14159265f + (static_cast<float>(k) + 0.5f) * 0.0981747704f;
    (void)g_scan.push_back(a, g_range_register[k], vpf::HitClass::kStatic);
  }
  vpf::NeighbourMessage<float> m;
  m.id = 1;
  m.pose = vpf::Pose2<float>{g_radio_register[0], g_radio_register[1], g_radio_register[2]};
  m.v = g_radio_register[3];
  m.omega = g_radio_register[4];
  m.stamp = g_radio_register[5];
  (void)g_neighbours.receive(m, vpf::Vec2<float>(0.f, 0.f));
  (void)g_neighbours.classify(vpf::Pose2<float>{}, 0.1f, g_scan);
  vpf::Command<float> cmd;
  (void)g_goal.step(vpf::Pose2<float>{0.f, 0.f, 0.f}, vpf::Vec2<float>(5.f, 1.f), g_scan, 0.1f,
                    cmd);
  g_out[0] = cmd.v;
  g_out[1] = cmd.omega;
  vpf::LeaderObservation<float> z;
  z.visible = true;
  z.range = g_range_register[0];
  z.bearing = g_range_register[1];
  (void)g_follower.step(vpf::Pose2<float>{}, z, vpf::FormationSlot<float>{}, g_scan, 0.1f, cmd);
  g_out[2] = cmd.v;
  g_out[3] = cmd.omega;
}

int main() {
  for (;;) {
    vpf_control_tick();
  }
}
