// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: bytes -> leader observations, slots, scans -> follower steps, and the
// formation manager's chain and re-assignment rules.
#include <vpf/formation.hpp>

#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vpf::fuzz::Input in(data, size);
  vpf::FollowerController<float, 32, 4> f;
  vpf::RayScan<float, 32> scan;
  const int ticks = 1 + in.byte() % 8;
  for (int t = 0; t < ticks && !in.empty(); ++t) {
    scan.clear();
    const int n = in.byte() % 40;
    for (int k = 0; k < n; ++k) {
      (void)scan.push_back(in.take<float>(), in.take<float>(),
                           static_cast<vpf::HitClass>(in.byte() % 3), in.byte());
    }
    vpf::LeaderObservation<float> z;
    const std::uint8_t flags = in.byte();
    z.visible = (flags & 1) != 0;
    z.has_heading = (flags & 2) != 0;
    z.oracle = (flags & 4) != 0;
    z.range = in.take<float>();
    z.bearing = in.take<float>();
    z.relative_heading = in.take<float>();
    z.oracle_pose = vpf::Pose2<float>{in.take<float>(), in.take<float>(), in.take<float>()};
    z.oracle_v = in.take<float>();
    z.oracle_omega = in.take<float>();
    const vpf::FormationSlot<float> slot{in.take<float>(), in.take<float>()};
    const vpf::Pose2<float> pose{in.take<float>(), in.take<float>(), in.take<float>()};
    vpf::Command<float> cmd{7, 7};
    const vpf::Status s = f.step(pose, z, slot, scan, (flags & 8) ? in.take<float>() : 0.1f, cmd);
    vpf::fuzz::check(cmd, vpf::is_usable(s), f.params());
  }
  // formation logic on the same bytes
  vpf::FormationManager<double, 8> m;
  int ids[8];
  vpf::FormationSlot<double> slots[8];
  vpf::Vec2<double> pos[8];
  const int count = in.byte() % 10;
  for (int i = 0; i < 8; ++i) {
    ids[i] = in.byte();
    slots[i] = vpf::FormationSlot<double>{in.take<double>(), in.take<double>()};
    pos[i] = vpf::Vec2<double>(in.take<double>(), in.take<double>());
  }
  if (m.configure(0, ids, slots, count) == vpf::Status::kOk) {
    const int lost = in.byte() % 10;
    (void)m.mark_lost(lost, vpf::Pose2<double>{in.take<double>(), in.take<double>(), 0}, pos);
    for (int i = 0; i < m.follower_count(); ++i) {
      const vpf::FormationSlot<double> s = m.slot_of(i);
      if (!(s.range == s.range)) {
        std::abort();
      }
    }
  }
  vpf::ChainCandidate<double> c[4];
  for (auto& cc : c) {
    cc.id = in.byte();
    cc.visible = (in.byte() & 1) != 0;
    cc.position = vpf::Vec2<double>(in.take<double>(), in.take<double>());
  }
  const int pick = vpf::chain_target(vpf::Vec2<double>(in.take<double>(), in.take<double>()),
                                     vpf::Vec2<double>(in.take<double>(), in.take<double>()), c, 4);
  if (pick < -1 || pick >= 4) {
    std::abort();
  }
  return 0;
}
