// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// The simulated robot-to-robot radio of issue #19 and the scan labels a robot gets (SensorSpec
/// ::labels). Every robot broadcasts its pose (with Gaussian noise) and velocity at
/// CommsSpec::rate_hz, at most once per control tick; a broadcast reaches every listening robot
/// within CommsSpec::range of the sender after CommsSpec::latency_s unless that receiver misses
/// it (CommsSpec::loss, independently per receiver and message). Listeners keep what they hear
/// in the core's vpf::NeighbourTable, which is what their scans are classified with.
///
/// Deterministic per seed and independent of --jobs, robot order and of every other stream:
/// the noise of a robot's broadcasts comes from its own stream (Purpose::kRadio), and whether
/// receiver j misses message n of sender i is a hash of (seed, i, j, n) (robot keys, not
/// indices), so no draw depends on who else is in range.

#include <cstdint>
#include <deque>
#include <vector>

#include <vpf/neighbours.hpp>
#include <vpf/sim/scenario.hpp>

#include "common/rng.hpp"
#include "run/workers.hpp"
#include "world/world.hpp"

namespace vpf::sim {

/// Neighbours a simulated robot keeps (the nearest ones when more are heard).
inline constexpr int kNeighbourCapacity = 32;

using NeighbourTableD = vpf::NeighbourTable<double, kNeighbourCapacity>;

/// One robot's state for the radio this tick. What it sends is what it believes (issue #19):
/// the pose its localisation gave, stamped with the time of that estimate, and its last
/// command; the radio adds the channel's noise. Its true position only decides who is in range.
struct RadioState {
  Pose2d pose;            ///< true pose: range and reception
  Pose2d sent_pose;       ///< the pose it broadcasts: its localised estimate
  double sent_stamp = 0;  ///< when that estimate was made [s]
  double v = 0;
  double omega = 0;
  double radius = 0;
};

/// The radio of one seed.
class Radio {
 public:
  /// `listens[i]`: robot i keeps a neighbour table (its labels are kNeighbours).
  Radio(const Scenario& scenario, std::uint64_t seed, const std::vector<bool>& listens);

  /// At time t [s]: the broadcasts due now go on the air, then every broadcast whose latency has
  /// passed is received. `robots` holds every robot's state now, in scenario order.
  /// With `workers`, the tables are filled in parallel, receiver by receiver: each table gets
  /// the same messages in the same order for any number of workers.
  void tick(double t, const std::vector<RadioState>& robots, Workers* workers = nullptr);

  /// The neighbour table of robot i (empty for a robot that does not listen).
  const NeighbourTableD& table(std::size_t i) const { return tables_[i]; }

 private:
  struct Broadcast {
    double arrival = 0;      // when it is received [s]
    std::uint32_t from = 0;  // sender index
    std::uint64_t seq = 0;   // sender's message number
    vpf::NeighbourMessage<double> msg;
  };

  /// Who hears broadcast `b`, in a fixed order: appended to `heard`. Reads only (broadcasts are
  /// delivered in parallel, each into its own list).
  void deliver(const Broadcast& b, const std::vector<RadioState>& robots,
               std::vector<std::uint32_t>& heard) const;

  CommsSpec spec_;
  std::uint64_t seed_;
  double period_;
  std::vector<std::uint64_t> keys_;
  std::vector<bool> listens_;
  std::vector<Rng> noise_;
  std::vector<double> next_send_;
  std::vector<std::uint64_t> seq_;
  std::vector<NeighbourTableD> tables_;
  std::deque<Broadcast> air_;
  // listeners by grid cell (cell >= range): sorted (cell key, robot index) pairs
  double cell_ = 1;
  Vec2d origin_{0, 0};
  std::vector<std::pair<std::int64_t, std::uint32_t>> cells_;
  // this tick's received broadcasts, who heard each (heard_[q]: receivers of due_[q]), and
  // those grouped by receiver (counting sort: each receiver's messages in due_ order)
  std::vector<Broadcast> due_;
  std::vector<std::vector<std::uint32_t>> heard_;
  std::vector<std::uint32_t> by_receiver_, first_, fill_;
};

/// The labels of `spec` applied to a scan taken at `pose` at time t: kOracle keeps the world's,
/// kNone makes every return static (id -1), kNeighbours classifies with `table` (the core's
/// rule; a null table gives an unlabelled scan). `directions`: unit(scan.angle[k]) in the robot
/// frame, or null (the same labels, at a sine and cosine per return; NeighbourTable::classify).
void label_scan(const SensorSpec& spec, const NeighbourTableD* table, const Pose2d& pose, double t,
                Scan& scan, const Vec2d* directions = nullptr);

}  // namespace vpf::sim
