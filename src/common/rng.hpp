// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Deterministic random streams of the simulator (dependencies.md §4.1).
///
/// Every draw of a seed comes from a stream derived from (seed, robot, purpose) with SplitMix64,
/// so adding a robot or a noise source never shifts the draws of another. The engine is
/// xoshiro256** seeded by SplitMix64; the distributions are our own code (never std::
/// distributions, never std::random_device), so the numbers are identical across standard
/// libraries and toolchains.

#include <cmath>
#include <cstdint>

namespace vpf::sim {

namespace detail {
__extension__ typedef unsigned __int128 U128;  // NOLINT(modernize-use-using)
}  // namespace detail

/// What a stream is used for (part of the stream key; never renumber).
enum class Purpose : std::uint64_t {
  kStartPose = 1,     ///< start-pose jitter
  kLaser = 2,         ///< range-sensor noise (range, dropout, angular jitter)
  kLeader = 3,        ///< leader-measurement noise
  kClutter = 4,       ///< procedural clutter (world-level: robot = kWorldStream)
  kEvents = 5,        ///< scripted events (reserved)
  kRadio = 6,         ///< noise of a robot's radio broadcasts (issue #19)
  kLocalisation = 7,  ///< localisation fix error and odometry drift (issue #19)
  kChain = 8,         ///< a follower's measurements of chain candidates (issue #19)
  kPlacement = 9,     ///< load-time placement of free starts and goals on a map (issue #22)
  kLayout = 10,       ///< a procedural family's layout of a seed (issue #20)
  kPedestrian = 11,   ///< a pedestrian's turns (the people family, issue #20)
};

/// Robot index used for streams that belong to the world rather than a robot.
inline constexpr std::uint64_t kWorldStream = 0xFFFFFFFFFFFFFFFFull;

/// Stream key of a robot: FNV-1a of its (unique) name, so that adding, removing or reordering
/// robots never shifts another robot's draws.
inline std::uint64_t robot_key(const char* name) noexcept {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const char* c = name; *c != 0; ++c) {
    h ^= static_cast<unsigned char>(*c);
    h *= 0x100000001B3ull;
  }
  return h == kWorldStream ? h - 1 : h;  // never the world stream key
}

/// One SplitMix64 step: advances `state` and returns the next output.
inline std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A random stream: xoshiro256** with our own uniform, bounded-integer and normal draws.
class Rng {
 public:
  /// The stream of (seed, robot, purpose).
  Rng(std::uint64_t seed, std::uint64_t robot, Purpose purpose) noexcept {
    // hash the key through SplitMix64 one component at a time
    std::uint64_t h = seed;
    std::uint64_t k = splitmix64(h);
    h = k ^ (robot * 0xD6E8FEB86659FD93ull);
    k = splitmix64(h);
    h = k ^ (static_cast<std::uint64_t>(purpose) * 0xA0761D6478BD642Full);
    for (auto& s : s_) {
      s = splitmix64(h);
    }
  }

  /// Next raw 64-bit output.
  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1): (r >> 11) * 2^-53.
  double u01() noexcept { return static_cast<double>(next() >> 11) * 0x1p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * u01(); }

  /// Uniform integer in [0, n) by Lemire's multiply-and-reject; n = 0 returns 0.
  std::uint64_t bounded(std::uint64_t n) noexcept {
    if (n == 0) {
      return 0;
    }
    detail::U128 m = static_cast<detail::U128>(next()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<detail::U128>(next()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Standard normal by Box-Muller (the second value of each pair is kept for the next call).
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1] so that log(u1) is finite
    const double u1 = 1.0 - u01();
    const double u2 = u01();
    const double rad = std::sqrt(-2.0 * std::log(u1));
    const double ang = 2.0 * 3.141592653589793 * u2;
    spare_ = rad * std::sin(ang);
    has_spare_ = true;
    return rad * std::cos(ang);
  }

  /// Normal with mean `mu` and standard deviation `sigma` (sigma <= 0 returns mu, no draw).
  double normal(double mu, double sigma) noexcept { return sigma > 0 ? mu + sigma * normal() : mu; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4]{};
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace vpf::sim
