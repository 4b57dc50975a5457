// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
/// @file
/// Firmware in the loop (issue #24): reads a controller record ("vpfctl" stream, fw_io.hpp) from
/// argv[1], runs one GoalController<float> or FollowerController<float> tick by tick on it, as
/// the README's firmware example does, and writes one reply frame per tick to argv[2]. The same
/// source is the Cortex-M4F image (VPF_FW_TARGET: bare metal on QEMU's mps2-an386, files through
/// semihosting, step() timed with SysTick) and the host float replay, so that a difference
/// between the two is the compiler, its libm and the FPU, nothing else. argv[1]/argv[2] may be
/// FIFOs: `vpfsim --firmware` streams a run's ticks through them (a reply is flushed per tick).
/// The image with the one argument --calibrate prints how many SysTick counts a loop of 2e6
/// instructions takes (50000: 40 instructions a count). Exit status: 0 at the end of the
/// stream, 2 on a bad stream or file.

#include <cstdint>
#include <cstdio>

#include <vpf/vpf.hpp>

#include "fw_io.hpp"

namespace {

constexpr int kRays = vpf::fw::kImageRays;
// the memory mode's map (Params::memory): 64 x 64 cells, 9.6 m a side at the default 0.15 m,
// 4 kB, and the wavefront's 20 kB of scratch
constexpr int kMapCells = 64;
using Goal = vpf::GoalController<float, kRays, 32, vpf::Scratch::kOwn, 512, kMapCells>;
using Follower = vpf::FollowerController<float, kRays>;

Goal g_goal;                                // NOLINT: firmware singletons (state between ticks)
Goal::Map g_map;                            // NOLINT
Goal::MapWork g_map_work;                   // NOLINT
Follower g_follower;                        // NOLINT
vpf::RayScan<float, kRays> g_scan;          // NOLINT
std::uint32_t g_kind = vpf::fw::kKindGoal;  // NOLINT
// one input frame's bytes (head and rays); rays beyond the capacity are read and dropped
constexpr std::uint32_t kMaxFrameBytes = (vpf::fw::kFrameWords + 4u * kRays) * 4u;
unsigned char g_bytes[kMaxFrameBytes];  // NOLINT

#if defined(VPF_FW_TARGET)
// SysTick counts down at the processor clock QEMU gives the board (25 MHz); with
// `-icount shift=0` the virtual clock advances 1 ns per instruction, so one count is 40
// instructions (measured with a 2e6-instruction loop; README, "Firmware in the loop").
volatile std::uint32_t* const kSystCsr = reinterpret_cast<std::uint32_t*>(0xE000E010u);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<std::uint32_t*>(0xE000E014u);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<std::uint32_t*>(0xE000E018u);
constexpr std::uint32_t kPaint = 0xC0FFEE11u;
extern "C" std::uint32_t __stack_limit;  // NOLINT: linker symbol (mps2_an386.ld)

void timer_start() {
  *kSystRvr = 0x00FFFFFFu;
  *kSystCvr = 0;
  *kSystCsr = 0x5u;  // processor clock, no interrupt, enabled
}

std::uint32_t timer_now() {
  return *kSystCvr;
}

std::uint32_t timer_counts(std::uint32_t before, std::uint32_t after) {
  return (before - after) & 0x00FFFFFFu;  // counts down, 24 bits
}

/// Paints the free stack below the caller's frame; stack_used() finds the lowest word touched.
__attribute__((noinline)) std::uint32_t* paint_stack() {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (std::uint32_t* p = &__stack_limit; p < sp - 16; ++p) {
    *p = kPaint;
  }
  return sp;
}

/// SysTick counts of a loop of exactly 2,000,000 instructions (`subs` + `bne`, 1e6 times):
/// 50000 when one count is 40 instructions, as fw_compare assumes.
std::uint32_t calibrate() {
  timer_start();
  std::uint32_t n = 1000000;
  const std::uint32_t before = *kSystCvr;
  asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n));
  const std::uint32_t after = *kSystCvr;
  return (before - after) & 0x00FFFFFFu;
}

std::uint32_t stack_used(const std::uint32_t* sp) {
  const std::uint32_t* p = &__stack_limit;
  while (p < sp && *p == kPaint) {
    ++p;
  }
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(sp) -
                                    reinterpret_cast<std::uintptr_t>(p));
}
#else
void timer_start() {}

std::uint32_t timer_now() {
  return 0;
}

std::uint32_t timer_counts(std::uint32_t, std::uint32_t) {
  return 0;
}

std::uint32_t* paint_stack() {
  return nullptr;
}

std::uint32_t stack_used(const std::uint32_t*) {
  return 0;
}
#endif

bool read_bytes(std::FILE* f, unsigned char* b, std::uint32_t n) {
  return std::fread(b, 1, n, f) == n;
}

std::uint32_t word(std::uint32_t k) {
  return vpf::fw::load_u32(g_bytes + 4u * k);
}

/// One control tick, as the README's firmware example: the scan, one step, the command.
extern "C" __attribute__((noinline)) void vpf_replay_tick(const vpf::fw::InputFrame& in,
                                                          vpf::fw::ReplyFrame& out) {
  const vpf::Pose2<float> pose{in.x, in.y, in.theta};
  vpf::Command<float> cmd;
  vpf::Status st = vpf::Status::kOk;
  const vpf::StepInfo<float>* info = nullptr;
  std::uint32_t* sp = paint_stack();
  const std::uint32_t before = timer_now();
  if (g_kind == vpf::fw::kKindGoal) {
    st = g_goal.step(pose, vpf::Vec2<float>(in.goal_x, in.goal_y), g_scan, in.dt, cmd);
    info = &g_goal.info();
  } else {
    vpf::LeaderObservation<float> z;
    z.visible = (in.leader_flags & 1u) != 0;
    z.has_heading = (in.leader_flags & 2u) != 0;
    z.oracle = (in.leader_flags & 4u) != 0;
    z.robot_id = in.leader_id;
    z.range = in.range;
    z.bearing = in.bearing;
    z.relative_heading = in.rel_heading;
    z.oracle_pose = vpf::Pose2<float>{in.oracle_x, in.oracle_y, in.oracle_th};
    z.oracle_v = in.oracle_v;
    z.oracle_omega = in.oracle_omega;
    vpf::FormationSlot<float> slot;
    slot.range = in.slot_range;
    slot.bearing = in.slot_bearing;
    st = g_follower.step(pose, z, slot, g_scan, in.dt, cmd);
    info = &g_follower.info();
  }
  const std::uint32_t after = timer_now();
  out.timer_counts = timer_counts(before, after);
  out.stack_bytes = stack_used(sp);
  out.tick = in.tick;
  out.v = cmd.v;
  out.omega = cmd.omega;
  out.status = static_cast<std::uint32_t>(st);
  out.mode = static_cast<std::uint32_t>(info->mode);
  out.circulation_failed = info->circulation_failed ? 1u : 0u;
  out.circulation_episodes = info->circulation_episodes;
}

int fail(const char* what) {
  std::fprintf(stderr, "fw_replay: %s\n", what);
  return 2;
}

int replay(std::FILE* in, std::FILE* out) {
  // header: magic, version, kind, parameter count, parameters
  if (!read_bytes(in, g_bytes, 8 + 12)) {
    return fail("no header");
  }
  for (int k = 0; k < 8; ++k) {
    if (static_cast<char>(g_bytes[k]) != vpf::fw::kMagic[k]) {
      return fail("not a vpfctl stream");
    }
  }
  const std::uint32_t version = vpf::fw::load_u32(g_bytes + 8);
  g_kind = vpf::fw::load_u32(g_bytes + 12);
  const std::uint32_t nparams = vpf::fw::load_u32(g_bytes + 16);
  if (version != vpf::fw::kVersion || nparams != vpf::fw::kParamCount ||
      (g_kind != vpf::fw::kKindGoal && g_kind != vpf::fw::kKindFollower)) {
    return fail("unsupported version, kind or parameter count");
  }
  if (!read_bytes(in, g_bytes, 4 * nparams)) {
    return fail("truncated parameters");
  }
  vpf::Params<float> params;
  std::uint32_t k = 0;
  vpf::fw::for_each_param(params, [&k](auto& field) {
    vpf::fw::param_from_f32(field, vpf::fw::f32_of(word(k)));
    ++k;
  });
  if (g_kind == vpf::fw::kKindGoal) {
    g_goal.set_params(params);
    if (params.memory) {
      g_goal.attach_memory(g_map, g_map_work);
    }
  } else {
    g_follower.set_params(params);
  }
  timer_start();
  for (;;) {
    if (!read_bytes(in, g_bytes, 4)) {
      break;  // the end of the file
    }
    const std::uint32_t marker = word(0);
    if (marker == vpf::fw::kEndMarker) {
      break;
    }
    if (marker != vpf::fw::kTickMarker) {
      return fail("bad frame marker");
    }
    if (!read_bytes(in, g_bytes + 4, 4 * (vpf::fw::kFrameWords - 1))) {
      return fail("truncated frame");
    }
    std::uint32_t words[vpf::fw::kFrameWords];
    for (std::uint32_t w = 0; w < vpf::fw::kFrameWords; ++w) {
      words[w] = word(w);
    }
    vpf::fw::InputFrame f;
    vpf::fw::struct_from_words(f, words + 1);
    if (f.count > 4096u) {
      return fail("implausible ray count");
    }
    g_scan.clear();
    g_scan.full_circle = f.full_circle != 0;
    g_scan.range_max = f.range_max;
    for (std::uint32_t r = 0; r < f.count; ++r) {
      if (!read_bytes(in, g_bytes, 16)) {
        return fail("truncated rays");
      }
      // beyond the capacity: overflow is set and step() reports kScanOverflow, as on a robot
      (void)g_scan.push_back(vpf::fw::f32_of(word(0)), vpf::fw::f32_of(word(1)),
                             static_cast<vpf::HitClass>(word(2)),
                             static_cast<std::int32_t>(word(3)));
    }
    vpf::fw::ReplyFrame reply{};
    vpf_replay_tick(f, reply);
    std::uint32_t rw[vpf::fw::kReplyWords];
    rw[0] = vpf::fw::kReplyMarker;
    vpf::fw::struct_to_words(reply, rw + 1);
    unsigned char rb[4 * vpf::fw::kReplyWords];
    for (std::uint32_t w = 0; w < vpf::fw::kReplyWords; ++w) {
      vpf::fw::store_u32(rb + 4 * w, rw[w]);
    }
    if (std::fwrite(rb, 1, sizeof(rb), out) != sizeof(rb) || std::fflush(out) != 0) {
      return fail("cannot write the reply");
    }
  }
  return 0;
}

}  // namespace

#if defined(VPF_FW_TARGET)
extern "C" int vpf_fw_main(int argc, char** argv) {
#else
int main(int argc, char** argv) {
#endif
#if defined(VPF_FW_TARGET)
  if (argc == 2 && argv[1][0] == '-') {  // --calibrate: the instructions one SysTick count is
    std::printf("SysTick counts of 2000000 instructions: %lu\n",
                static_cast<unsigned long>(calibrate()));
    return 0;
  }
#endif
  if (argc != 3) {
    return fail("usage: fw_replay IN OUT (vpfctl record in, replies out)");
  }
  std::FILE* in = std::fopen(argv[1], "rb");
  if (in == nullptr) {
    return fail("cannot open the input");
  }
  std::FILE* out = std::fopen(argv[2], "wb");
  if (out == nullptr) {
    std::fclose(in);
    return fail("cannot open the output");
  }
  const int rc = replay(in, out);
  std::fclose(in);
  return std::fclose(out) == 0 ? rc : 2;
}
