// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Consumer of the vpf package: one control step in float, as firmware would do it.
#include <vpf/vpf.hpp>

int main() {
  vpf::GoalController<float, 64> controller;
  vpf::RayScan<float, 64> scan;
  for (int k = 0; k < 64; ++k) {
    const float angle = -3.14159265f + (static_cast<float>(k) + 0.5f) * 0.09817477f;
    (void)scan.push_back(angle, 2.0f, vpf::HitClass::kStatic);
  }
  vpf::Command<float> cmd;
  const vpf::Status s = controller.step(vpf::Pose2<float>{0.f, 0.f, 0.f},
                                        vpf::Vec2<float>(5.f, 0.f), scan, 0.1f, cmd);
  // exit status 0 only when the step produced a usable, bounded command
  return (vpf::is_usable(s) && cmd.v >= 0.f && cmd.v <= 0.4f) ? 0 : 1;
}
