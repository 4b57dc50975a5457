// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#include "run/radio.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vpf::sim {

namespace {

// uniform [0, 1) of (seed, sender, receiver, message): whether that receiver misses it
double link_draw(std::uint64_t seed, std::uint64_t from, std::uint64_t to, std::uint64_t seq) {
  std::uint64_t h = seed ^ 0x5EED0F4AD10ull;
  const std::uint64_t parts[] = {from, to * 0xD6E8FEB86659FD93ull, seq * 0xA0761D6478BD642Full};
  for (const std::uint64_t k : parts) {
    h = splitmix64(h) ^ k;
  }
  return static_cast<double>(splitmix64(h) >> 11) * 0x1p-53;
}

// grid cell of p, as a sortable key (cell >= range: a query looks at the 3 x 3 cells around)
std::int64_t cell_key(const Vec2d& p, const Vec2d& origin, double cell) {
  const auto index = [&](double x) {
    return static_cast<std::int64_t>(std::clamp(std::floor(x / cell), 0.0, 2147483647.0));
  };
  return index(p.x() - origin.x()) * (std::int64_t{1} << 32) + index(p.y() - origin.y());
}

}  // namespace

Radio::Radio(const Scenario& scenario, std::uint64_t seed, const std::vector<bool>& listens)
    : spec_(scenario.comms), seed_(seed), period_(1.0 / scenario.comms.rate_hz), listens_(listens) {
  const std::size_t n = scenario.robots.size();
  keys_.resize(n);
  next_send_.assign(n, 0.0);
  seq_.assign(n, 0);
  tables_.reserve(n);
  noise_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RobotSpec& r = scenario.robots[i];
    keys_[i] = robot_key(r.name.c_str());
    noise_.emplace_back(seed, keys_[i], Purpose::kRadio);
    vpf::NeighbourParams<double> p = vpf::default_neighbour_params<double>();
    p.margin = r.sensor.label_margin;
    p.depth = r.sensor.label_depth;
    p.stale_time = spec_.stale_s;
    p.radius = r.params.radius;
    p.self_id = static_cast<std::int32_t>(i);
    tables_.emplace_back(p);
  }
  // cells no smaller than the range, and few enough per axis for the key
  origin_ = scenario.world_min;
  const Vec2d extent = scenario.world_max - scenario.world_min;
  cell_ = std::max({spec_.range, extent.x() / 65536.0, extent.y() / 65536.0, 1e-6});
}

void Radio::tick(double t, const std::vector<RadioState>& robots, Workers* workers) {
  // on the air: the broadcasts due now (all robots, listening or not)
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (t + 1e-9 < next_send_[i]) {
      continue;
    }
    while (next_send_[i] <= t + 1e-9) {
      next_send_[i] += period_;  // at most one broadcast per tick
    }
    const RadioState& s = robots[i];
    Broadcast b;
    b.arrival = t + spec_.latency_s;
    b.from = static_cast<std::uint32_t>(i);
    b.seq = seq_[i]++;
    b.msg.id = static_cast<std::int32_t>(i);
    // every draw made on every broadcast: the stream does not depend on who hears it
    b.msg.pose.x = noise_[i].normal(s.sent_pose.x, spec_.position_sigma);
    b.msg.pose.y = noise_[i].normal(s.sent_pose.y, spec_.position_sigma);
    b.msg.pose.theta = vpf::wrap(noise_[i].normal(s.sent_pose.theta, spec_.heading_sigma));
    b.msg.v = s.v;
    b.msg.omega = s.omega;
    b.msg.radius = s.radius;
    b.msg.stamp = s.sent_stamp;
    air_.push_back(b);
  }
  if (air_.empty() || air_.front().arrival > t + 1e-9) {
    return;
  }
  // received: every listener in range of the sender, in a fixed order
  cells_.clear();
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (listens_[j] && robots[j].pose.finite()) {
      cells_.emplace_back(cell_key(robots[j].pose.position(), origin_, cell_),
                          static_cast<std::uint32_t>(j));
    }
  }
  std::sort(cells_.begin(), cells_.end());
  due_.clear();
  while (!air_.empty() && air_.front().arrival <= t + 1e-9) {
    due_.push_back(air_.front());
    air_.pop_front();
  }
  // who hears what: each broadcast on its own (a tenth of a crowd's step, and serial before)
  if (heard_.size() < due_.size()) {
    heard_.resize(due_.size());
  }
  for_each_index(workers, due_.size(), [&](int /*worker*/, std::size_t q) {
    heard_[q].clear();
    deliver(due_[q], robots, heard_[q]);
  });
  // grouped by receiver, each receiver's messages in the order they were heard
  const std::size_t n = robots.size();
  first_.assign(n + 1, 0);
  std::size_t deliveries = 0;
  for (std::size_t q = 0; q < due_.size(); ++q) {
    for (const std::uint32_t j : heard_[q]) {
      ++first_[j + 1];
    }
    deliveries += heard_[q].size();
  }
  for (std::size_t j = 0; j < n; ++j) {
    first_[j + 1] += first_[j];
  }
  by_receiver_.resize(deliveries);
  fill_.assign(first_.begin(), first_.end() - 1);
  for (std::size_t q = 0; q < due_.size(); ++q) {
    for (const std::uint32_t j : heard_[q]) {
      by_receiver_[fill_[j]++] = static_cast<std::uint32_t>(q);
    }
  }
  const auto receive = [&](int /*worker*/, std::size_t j) {
    const Vec2d at = robots[j].pose.position();
    for (std::uint32_t k = first_[j]; k < first_[j + 1]; ++k) {
      // overflow (more than kNeighbourCapacity heard) keeps the nearest: data, not an error
      (void)tables_[j].receive(due_[by_receiver_[k]].msg, at);
    }
  };
  for_each_index(workers, n, receive);
}

void Radio::deliver(const Broadcast& b, const std::vector<RadioState>& robots,
                    std::vector<std::uint32_t>& heard) const {
  const Vec2d from = robots[b.from].pose.position();
  if (!all_finite(from.x(), from.y())) {
    return;
  }
  const std::int64_t centre = cell_key(from, origin_, cell_);
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const std::int64_t key = centre + dx * (std::int64_t{1} << 32) + dy;
      auto it = std::lower_bound(cells_.begin(), cells_.end(), std::make_pair(key, 0u));
      for (; it != cells_.end() && it->first == key; ++it) {
        const std::uint32_t j = it->second;
        const Vec2d at = robots[j].pose.position();
        if (j == b.from || (at - from).squaredNorm() > spec_.range * spec_.range ||
            link_draw(seed_, keys_[b.from], keys_[j], b.seq) < spec_.loss) {
          continue;
        }
        heard.push_back(j);
      }
    }
  }
}

void label_scan(const SensorSpec& spec, const NeighbourTableD* table, const Pose2d& pose, double t,
                Scan& scan, const Vec2d* directions) {
  if (spec.labels == SensorSpec::Labels::kOracle) {
    return;
  }
  if (spec.labels == SensorSpec::Labels::kNeighbours && table != nullptr) {
    // a non-finite pose leaves the scan unlabelled, which is what kNone gives
    (void)table->classify(pose, t, scan, directions);
    return;
  }
  for (int k = 0; k < scan.count; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (scan.hit[ku] == vpf::HitClass::kRobot) {
      scan.hit[ku] = vpf::HitClass::kStatic;
    }
    scan.robot_id[ku] = -1;
  }
}

}  // namespace vpf::sim
