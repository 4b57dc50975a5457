// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The controller record ("vpfctl" stream, issue #24): what one robot's controller received and
/// returned each tick, in float, as little-endian 32-bit words. One format for three uses:
/// `vpfsim --record-controller` writes it to a file, the firmware image
/// (apps/firmware/fw_replay.cpp) and its host float build replay it, and `vpfsim --firmware`
/// streams it to the image through a FIFO tick by tick (closed loop). Freestanding: compiles for
/// the MCU (no heap, no exceptions).
///
/// Stream = header, then frames, then kEndMarker (or the end of the file).
/// Header: 8 bytes "vpfctl\0\0", then words: version (kVersion), kind (0 goal seeker, 1 follower),
/// parameter count (kParamCount), then the parameters as f32 in for_each_param() order (bool and
/// enum fields as their integer value).
/// Input frame: kTickMarker, then kFrameWords - 1 words (InputFrame, in that order), then `count`
/// rays of 4 words each: angle f32 [rad], range f32 [m] (REP-117, +inf = no return), hit class
/// u32 (vpf::HitClass), robot id i32.
/// Reply frame (the image's answer, ReplyFrame): kReplyMarker and kReplyWords - 1 words.
/// A reader rejects a stream whose magic, version or parameter count differ.

#include <cstdint>
#include <cstring>
#include <type_traits>

#include <vpf/params.hpp>

namespace vpf::fw {

inline constexpr char kMagic[8] = {'v', 'p', 'f', 'c', 't', 'l', '\0', '\0'};
/// 2: a_brake, command_latency (issue #19); 3: DWA, VFH+; 4: ORCA; 5: memory mode;
/// 6: slide_clearance; 7: safety_arc; 8: traffic_exit_time
inline constexpr std::uint32_t kVersion = 8;
inline constexpr std::uint32_t kTickMarker = 0x4B434954u;   ///< "TICK"
inline constexpr std::uint32_t kEndMarker = 0x20444E45u;    ///< "END "
inline constexpr std::uint32_t kReplyMarker = 0x20444D43u;  ///< "CMD "
inline constexpr std::uint32_t kKindGoal = 0, kKindFollower = 1;
/// The scan capacity of the image's controllers (narrow_passage's laser); more rays in a frame
/// make step() report kScanOverflow, as on a robot.
inline constexpr int kImageRays = 360;

/// Every field of vpf::Params, in stream order. Adding a field to Params breaks the
/// static_assert below on purpose: add it here (at the end) and bump kVersion.
template <class P, class F>
void for_each_param(P& p, F&& f) {
  f(p.method), f(p.radius), f(p.v_max), f(p.v_min), f(p.omega_max), f(p.control_period);
  f(p.k_a), f(p.rho_gr), f(p.eps_goal), f(p.gnron), f(p.rho_or), f(p.k_n), f(p.k_t);
  f(p.rho_floor), f(p.d_link), f(p.d_assoc), f(p.tau_tie), f(p.gap_close), f(p.obstacle_mode);
  f(p.vortex_sign), f(p.release_factor), f(p.release_time), f(p.omega_mode), f(p.speed_mode);
  f(p.k_h), f(p.tau_h), f(p.k_o), f(p.c_stop), f(p.c_slow), f(p.safety_sector), f(p.rho_rr);
  f(p.k_nr), f(p.k_tr), f(p.stationary_time), f(p.escape), f(p.trap_window), f(p.trap_progress);
  f(p.leave_margin), f(p.c_ref), f(p.k_c), f(p.circulation_timeout), f(p.loop_radius);
  f(p.traffic_clearance), f(p.traffic_patience), f(p.stall_time), f(p.apf_d_star), f(p.apf_rho0);
  f(p.apf_eta), f(p.offset_d), f(p.a1), f(p.a2), f(p.est_alpha), f(p.est_v_threshold);
  f(p.slot_seek_time), f(p.slot_seek_near), f(p.est_window), f(p.dead_reckon_time);
  f(p.agv_lookahead), f(p.agv_safety_distance), f(p.agv_safety_sector);
  f(p.a_brake), f(p.command_latency);
  f(p.turn_accel), f(p.dwa_horizon), f(p.dwa_w_heading), f(p.dwa_w_clearance), f(p.dwa_w_speed);
  f(p.dwa_clearance_cap), f(p.vfh_window), f(p.vfh_tau_low), f(p.vfh_tau_high), f(p.vfh_h_m);
  f(p.vfh_mu_goal), f(p.vfh_mu_heading), f(p.vfh_mu_previous);
  f(p.orca_horizon), f(p.orca_horizon_static), f(p.orca_margin);
  f(p.memory), f(p.memory_cell), f(p.memory_lookahead);
  f(p.slide_clearance), f(p.safety_arc), f(p.traffic_exit_time);
}

inline constexpr std::uint32_t kParamCount = 84;
// 84 fields with their padding: a new one changes the size (and the count: kParamCount)
static_assert(sizeof(Params<float>) == 324, "vpf::Params changed: update for_each_param");

/// A parameter as the f32 the stream carries.
template <class X>
float param_to_f32(const X& x) {
  if constexpr (std::is_enum_v<X>) {
    return static_cast<float>(static_cast<int>(x));
  } else if constexpr (std::is_same_v<X, bool>) {
    return x ? 1.f : 0.f;
  } else {
    return static_cast<float>(x);
  }
}

/// The stream's f32 back into a parameter.
template <class X>
void param_from_f32(X& x, float v) {
  if constexpr (std::is_enum_v<X>) {
    x = static_cast<X>(static_cast<int>(v));
  } else if constexpr (std::is_same_v<X, bool>) {
    x = v != 0.f;
  } else {
    x = static_cast<X>(v);
  }
}

/// The words of an input frame after its marker (f = f32, u = u32, i = i32).
struct InputFrame {
  std::uint32_t tick;                   ///< u: control tick of the run
  float t, dt;                          ///< f: time [s], control period passed to step() [s]
  float x, y, theta;                    ///< f: the pose the controller got (localised)
  float goal_x, goal_y;                 ///< f: goal seekers: the goal
  std::uint32_t leader_flags;           ///< u: bit 0 visible, 1 has_heading, 2 oracle
  std::int32_t leader_id;               ///< i: LeaderObservation::robot_id
  float range, bearing, rel_heading;    ///< f: LeaderObservation fields
  float oracle_x, oracle_y, oracle_th;  ///< f: oracle leader pose (oracle only)
  float oracle_v, oracle_omega;         ///< f
  float slot_range, slot_bearing;       ///< f: FormationSlot
  std::uint32_t count;                  ///< u: rays that follow
  std::uint32_t full_circle;            ///< u: RayScan::full_circle
  float range_max;                      ///< f: RayScan::range_max
  float rec_v, rec_omega;               ///< f: the recording run's (double) command
  std::uint32_t rec_status, rec_mode;   ///< u: its Status and Mode
};

inline constexpr std::uint32_t kFrameWords = 1 + sizeof(InputFrame) / 4;
static_assert(sizeof(InputFrame) == 27 * 4, "InputFrame is packed 32-bit words");

/// The words of a reply frame after its marker.
struct ReplyFrame {
  std::uint32_t tick;
  float v, omega;                     ///< the command step() returned
  std::uint32_t status, mode;         ///< vpf::Status, vpf::Mode of info()
  std::uint32_t circulation_failed;   ///< info().circulation_failed
  std::int32_t circulation_episodes;  ///< info().circulation_episodes
  std::uint32_t timer_counts;         ///< MCU: SysTick counts of step() (0 on the host)
  std::uint32_t stack_bytes;          ///< MCU: stack step() used (0 on the host)
};

inline constexpr std::uint32_t kReplyWords = 1 + sizeof(ReplyFrame) / 4;
static_assert(sizeof(ReplyFrame) == 9 * 4, "ReplyFrame is packed 32-bit words");

/// Little-endian 32-bit word <-> bytes (both targets are little-endian; memcpy keeps it exact).
inline std::uint32_t load_u32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8u) |
         (static_cast<std::uint32_t>(b[2]) << 16u) | (static_cast<std::uint32_t>(b[3]) << 24u);
}

inline void store_u32(unsigned char* b, std::uint32_t w) {
  b[0] = static_cast<unsigned char>(w & 0xFFu);
  b[1] = static_cast<unsigned char>((w >> 8u) & 0xFFu);
  b[2] = static_cast<unsigned char>((w >> 16u) & 0xFFu);
  b[3] = static_cast<unsigned char>((w >> 24u) & 0xFFu);
}

inline float f32_of(std::uint32_t w) {
  float f;
  std::memcpy(&f, &w, 4);
  return f;
}

inline std::uint32_t u32_of(float f) {
  std::uint32_t w;
  std::memcpy(&w, &f, 4);
  return w;
}

/// Words of a frame struct (all members 32-bit) into/out of `words`.
template <class S>
void struct_to_words(const S& s, std::uint32_t* words) {
  std::memcpy(words, &s, sizeof(S));
}

template <class S>
void struct_from_words(S& s, const std::uint32_t* words) {
  std::memcpy(&s, words, sizeof(S));
}

}  // namespace vpf::fw
