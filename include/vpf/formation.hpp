// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Formation slot logic (method.md §4, issue #5): which slot each follower holds, whom it
/// follows when its leader is occluded (a chain), and re-assignment when a member is lost.
/// The control law itself is FollowerController (controller.hpp). Heap-free, bounded.

#include <array>
#include <cstdint>
#include <limits>
#include <utility>

#include <vpf/controller.hpp>
#include <vpf/status.hpp>
#include <vpf/types.hpp>

namespace vpf {

/// Slot for following the robot in front in a column: 1 m directly behind it (§9 l_d, psi_d).
template <class T>
constexpr FormationSlot<T> column_slot() noexcept {
  return FormationSlot<T>{T(1), kPi<T>};
}

/// World position of a slot's controlled point for a leader at `leader` (§5.1:
/// p = p_L + l_d e(theta_L + psi_d)).
template <class T>
Vec2<T> slot_position(const Pose2<T>& leader, const FormationSlot<T>& slot) noexcept {
  return leader.position() + slot.range * unit(leader.theta + slot.bearing);
}

/// A group member another follower may see: its id and its position as measured [m].
template <class T>
struct ChainCandidate {
  int id = -1;
  bool visible = false;
  Vec2<T> position = Vec2<T>::Zero();
};

/// Chain rule for an occluded leader: among the visible members that are closer to the
/// (estimated) leader than this follower is, the one nearest to this follower; -1 if none.
/// Why: in a column through a passage the robot in front is exactly that member, and
/// following it keeps the rear follower moving toward the leader instead of dead-reckoning
/// a leader it cannot see. Ties go to the lower id (deterministic).
template <class T>
int chain_target(const Vec2<T>& self, const Vec2<T>& leader_estimate,
                 const ChainCandidate<T>* candidates, int count) noexcept {
  if (candidates == nullptr || count <= 0 || !all_finite(self.x(), self.y()) ||
      !all_finite(leader_estimate.x(), leader_estimate.y())) {
    return -1;
  }
  const T own = (self - leader_estimate).norm();
  int best = -1;
  T best_d = std::numeric_limits<T>::infinity();
  for (int i = 0; i < count; ++i) {
    const ChainCandidate<T>& c = candidates[i];
    if (!c.visible || !all_finite(c.position.x(), c.position.y())) {
      continue;
    }
    if (!((c.position - leader_estimate).norm() < own)) {
      continue;
    }
    const T d = (c.position - self).norm();
    if (d < best_d || (d == best_d && best >= 0 && c.id < candidates[best].id)) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

/// One formation: a leader, up to MaxFollowers followers and their slots.
///
/// Slot rule: slots are listed in priority order (the first ones matter most, e.g. the wedge
/// flanks). At configure() every follower gets its own slot. When a follower is marked lost
/// (stuck, collided, or out of sight for too long: the caller decides), the remaining active
/// followers are re-assigned to the highest-priority slots, keeping as many followers on
/// their current slot as possible and otherwise minimizing the total distance to travel
/// (exhaustive for up to 6 active followers, greedy beyond). Why: a lost member must not
/// leave a hole in front while a rear slot is filled; and nobody swaps without need.
/// @tparam MaxFollowers compile-time capacity of the group.
template <class T, int MaxFollowers>
class FormationManager {
  static_assert(MaxFollowers > 0, "MaxFollowers must be positive");

 public:
  /// Sets the group. Returns kInvalidParams (and keeps nothing) for count outside
  /// 0..MaxFollowers, null arrays with count > 0, or non-finite slots.
  [[nodiscard]] Status configure(int leader_id, const int* follower_ids,
                                 const FormationSlot<T>* slots, int count) noexcept {
    count_ = 0;
    if (count < 0 || count > MaxFollowers ||
        (count > 0 && (follower_ids == nullptr || slots == nullptr))) {
      return Status::kInvalidParams;
    }
    for (int i = 0; i < count; ++i) {
      if (!all_finite(slots[i].range, slots[i].bearing) || !(slots[i].range > T(0))) {
        return Status::kInvalidParams;
      }
    }
    leader_ = leader_id;
    count_ = count;
    for (int i = 0; i < count; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      ids_[iu] = follower_ids[i];
      slots_[iu] = slots[i];
      assigned_[iu] = i;
      active_[iu] = true;
    }
    return Status::kOk;
  }

  int leader() const noexcept { return leader_; }

  int follower_count() const noexcept { return count_; }

  /// Index of a follower id in this group, or -1.
  int index_of(int id) const noexcept {
    for (int i = 0; i < count_; ++i) {
      if (ids_[static_cast<std::size_t>(i)] == id) {
        return i;
      }
    }
    return -1;
  }

  /// The slot follower `index` currently holds (its own one if the index is bad).
  FormationSlot<T> slot_of(int index) const noexcept {
    if (index < 0 || index >= count_) {
      return column_slot<T>();
    }
    const int s = assigned_[static_cast<std::size_t>(index)];
    return s >= 0 ? slots_[static_cast<std::size_t>(s)] : column_slot<T>();
  }

  bool active(int index) const noexcept {
    return index >= 0 && index < count_ && active_[static_cast<std::size_t>(index)];
  }

  /// Marks follower `index` lost and re-assigns the others. `positions` are the followers'
  /// current positions and `leader` the leader pose (for travel distances). Returns true
  /// when some assignment changed.
  bool mark_lost(int index, const Pose2<T>& leader, const Vec2<T>* positions) noexcept {
    if (index < 0 || index >= count_ || !active_[static_cast<std::size_t>(index)]) {
      return false;
    }
    active_[static_cast<std::size_t>(index)] = false;
    assigned_[static_cast<std::size_t>(index)] = -1;
    return reassign(leader, positions);
  }

 private:
  // cost of a full assignment: followers moved off their slot first, then travel distance
  bool reassign(const Pose2<T>& leader, const Vec2<T>* positions) noexcept {
    int act[MaxFollowers];
    int n = 0;
    for (int i = 0; i < count_; ++i) {
      if (active_[static_cast<std::size_t>(i)]) {
        act[n++] = i;
      }
    }
    // the n highest-priority slots are the ones to fill
    std::array<int, MaxFollowers> best_assign{};
    for (int k = 0; k < n; ++k) {
      best_assign[static_cast<std::size_t>(k)] = assigned_[static_cast<std::size_t>(act[k])];
    }
    std::array<int, MaxFollowers> perm{};
    for (int k = 0; k < n; ++k) {
      perm[static_cast<std::size_t>(k)] = k;
    }
    auto cost = [&](const std::array<int, MaxFollowers>& a, T& moved_cost) {
      T total = T(0);
      int moved = 0;
      for (int k = 0; k < n; ++k) {
        const int i = act[k];
        const int s = a[static_cast<std::size_t>(k)];
        if (s != assigned_[static_cast<std::size_t>(i)]) {
          ++moved;
        }
        total += travel(leader, s, positions, i);
      }
      moved_cost = T(moved);
      return total;
    };
    T best_moved = std::numeric_limits<T>::infinity();
    T best_travel = std::numeric_limits<T>::infinity();
    if (n <= 6) {
      // exhaustive over permutations of the first n slots (at most 720)
      do {
        T moved;
        const T total = cost(perm, moved);
        if (moved < best_moved || (moved == best_moved && total < best_travel)) {
          best_moved = moved;
          best_travel = total;
          best_assign = perm;
        }
      } while (next_permutation(perm, n));
    } else {
      // greedy: keep followers already on a top-n slot, fill the rest by nearest
      std::array<bool, MaxFollowers> taken{};
      for (int k = 0; k < n; ++k) {
        const int s = assigned_[static_cast<std::size_t>(act[k])];
        best_assign[static_cast<std::size_t>(k)] = (s >= 0 && s < n) ? s : -1;
        if (s >= 0 && s < n) {
          taken[static_cast<std::size_t>(s)] = true;
        }
      }
      for (int k = 0; k < n; ++k) {
        if (best_assign[static_cast<std::size_t>(k)] >= 0) {
          continue;
        }
        int pick = -1;
        T pick_d = std::numeric_limits<T>::infinity();
        for (int s = 0; s < n; ++s) {
          if (taken[static_cast<std::size_t>(s)]) {
            continue;
          }
          const T d = travel(leader, s, positions, act[k]);
          if (pick < 0 || d < pick_d) {
            pick_d = d;
            pick = s;
          }
        }
        best_assign[static_cast<std::size_t>(k)] = pick;
        taken[static_cast<std::size_t>(pick)] = true;
      }
    }
    bool changed = false;
    for (int k = 0; k < n; ++k) {
      const auto iu = static_cast<std::size_t>(act[k]);
      if (assigned_[iu] != best_assign[static_cast<std::size_t>(k)]) {
        changed = true;
      }
      assigned_[iu] = best_assign[static_cast<std::size_t>(k)];
    }
    return changed;
  }

  // distance follower i travels to slot s; non-finite input counts as very far (never NaN,
  // so comparisons stay meaningful)
  T travel(const Pose2<T>& leader, int s, const Vec2<T>* positions, int i) const noexcept {
    if (positions == nullptr) {
      return T(0);
    }
    const T d = (slot_position(leader, slots_[static_cast<std::size_t>(s)]) - positions[i]).norm();
    return std::isfinite(d) ? d : std::numeric_limits<T>::max();
  }

  // lexicographic next permutation of the first n entries (std::next_permutation without
  // <algorithm> iterator requirements on firmware)
  static bool next_permutation(std::array<int, MaxFollowers>& a, int n) noexcept {
    int i = n - 2;
    while (i >= 0 && a[static_cast<std::size_t>(i)] >= a[static_cast<std::size_t>(i + 1)]) {
      --i;
    }
    if (i < 0) {
      return false;
    }
    int j = n - 1;
    while (a[static_cast<std::size_t>(j)] <= a[static_cast<std::size_t>(i)]) {
      --j;
    }
    std::swap(a[static_cast<std::size_t>(i)], a[static_cast<std::size_t>(j)]);
    for (int l = i + 1, r = n - 1; l < r; ++l, --r) {
      std::swap(a[static_cast<std::size_t>(l)], a[static_cast<std::size_t>(r)]);
    }
    return true;
  }

  int leader_ = -1;
  int count_ = 0;
  std::array<int, MaxFollowers> ids_{};
  std::array<FormationSlot<T>, MaxFollowers> slots_{};
  std::array<int, MaxFollowers> assigned_{};  ///< slot index per follower, -1 when lost
  std::array<bool, MaxFollowers> active_{};
};

}  // namespace vpf
