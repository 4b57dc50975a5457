// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> params, pose, goal, scan, dt -> several goal-controller steps.
#include <array>

#include <vpf/agv.hpp>
#include <vpf/controller.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vpf::fuzz::Input in(data, size);
  vpf::Params<double> p = vpf::default_params<double>();
  const std::uint8_t flags = in.byte();
  // bits 0, 6, 7: the law (VP, APF, DWA, VFH+, ORCA; 5..7 are no enumerator: the VP law)
  p.method = static_cast<vpf::Method>((flags & 1) | ((flags >> 5) & 6));
  p.escape = (flags & 2) != 0;
  p.omega_mode = (flags & 4) ? vpf::OmegaMode::kPaperSum : vpf::OmegaMode::kResultant;
  p.gap_close = (flags & 8) != 0;
  if (flags & 16) {
    p.k_t = in.take<double>();
    p.rho_or = in.take<double>();
    p.trap_window = in.take<double>();
  }
  vpf::GoalController<double, 32, 4> ctl(p);
  vpf::RayScan<double, 32> scan;
  const int ticks = 1 + in.byte() % 8;
  for (int t = 0; t < ticks && !in.empty(); ++t) {
    scan.clear();
    scan.full_circle = (in.byte() & 1) != 0;
    scan.range_max = in.take<double>();
    const int n = in.byte() % 40;  // may exceed the capacity of 32
    for (int k = 0; k < n; ++k) {
      const auto cls = static_cast<vpf::HitClass>(in.byte() % 3);
      (void)scan.push_back(in.take<float>(), in.take<float>(), cls, in.byte());
    }
    const vpf::Pose2<double> pose{in.take<double>(), in.take<double>(), in.take<double>()};
    const vpf::Vec2<double> goal(in.take<double>(), in.take<double>());
    const double dt = (flags & 32) ? in.take<double>() : 0.1;
    // up to 3 neighbours, any bytes (kOrca reads them)
    std::array<vpf::NeighbourState<double>, 3> near{};
    const int n_near = in.byte() % 4;
    for (int k = 0; k < n_near; ++k) {
      auto& s = near[static_cast<std::size_t>(k)];
      s.id = in.byte();
      s.position = vpf::Vec2<double>(in.take<double>(), in.take<double>());
      s.velocity = vpf::Vec2<double>(in.take<float>(), in.take<float>());
      s.radius = in.take<float>();
    }
    vpf::Command<double> cmd{7, 7};
    const vpf::Status s =
        ctl.step(pose, goal, scan, vpf::Neighbours<double>{near.data(), n_near}, dt, cmd);
    vpf::fuzz::check(cmd, vpf::is_usable(s), ctl.params());
  }
  return 0;
}
