// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Internal: static obstacles in the scan (method.md §2.2-2.4): clusters with their sign latch
/// and the spiral-vortex obstacle term (§2.3). Reading rays is in detail/rays.hpp, the
/// inter-robot term (§3) in detail/robots.hpp, the safety layer (§2.6) in detail/safety.hpp.
/// Not API: may change without notice.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>

#include <vpf/config.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/params.hpp>
#include <vpf/scan.hpp>
#include <vpf/types.hpp>

namespace vpf::detail {

/// The sign rule a field's update() takes, from the parameter: kTraffic gives the crowd's
/// sense (kCounterClockwise) and kIsland the island rule only with someone to meet (a robot
/// ahead, moving, or for kIsland standing too, not of the own group); without, both are the
/// goal's side (§2.4).
constexpr VortexSign resolve_sign_rule(VortexSign rule, bool someone_to_meet) noexcept {
  if (rule != VortexSign::kTraffic && rule != VortexSign::kIsland) {
    return rule;
  }
  if (!someone_to_meet) {
    return VortexSign::kGoal;
  }
  return rule == VortexSign::kTraffic ? VortexSign::kCounterClockwise : VortexSign::kIsland;
}

/// One obstacle cluster of this tick (§2.2 step 3).
template <class T>
struct Cluster {
  Vec2<T> normal_sum = Vec2<T>::Zero();              ///< N_C (weighted mean normal, |N_C| <= 1)
  Vec2<T> normal = Vec2<T>::Zero();                  ///< unit N_C
  Vec2<T> tangent = Vec2<T>::Zero();                 ///< R(s pi/2) N_C
  T clearance = std::numeric_limits<T>::infinity();  ///< rho_C [m]
  std::int8_t sign = 1;                              ///< s_C
  bool is_new = true;
};

/// This tick's clusters as the escape mode reads them.
template <class T>
struct ClusterSet {
  const Cluster<T>* items = nullptr;
  int n = 0;
  bool is_engaged = false;

  const Cluster<T>& cluster(int i) const noexcept { return items[i]; }

  int count() const noexcept { return n; }

  /// An obstacle has been inside the window and has not been beyond release for long.
  bool engaged() const noexcept { return is_engaged; }
};

/// Result of the obstacle field for one tick.
template <class T>
struct ObstacleTerm {
  Vec2<T> velocity = Vec2<T>::Zero();                ///< O [m/s]
  T weight = T(0);                                   ///< w_O = max_C w(rho_C)
  T clearance = std::numeric_limits<T>::infinity();  ///< rho_O: min static clearance [m]
  int closest = -1;                                  ///< index of the closest cluster, -1 when none
  int clusters = 0;
  bool overflow = false;  ///< more clusters than capacity (closest kept)
};

/// A cluster before the capacity cut: sums over its window rays (§2.2 step 3).
template <class T>
struct RawCluster {
  Vec2<T> sum = Vec2<T>::Zero();
  T weight = T(0);
  T clearance = std::numeric_limits<T>::infinity();
  Vec2<T> closest_normal = Vec2<T>(1, 0);
  int rays = 0;
};

/// Hit points kept per cluster for the association of §2.2 step 4.
inline constexpr int kClusterSamples = 12;

/// The largest outline kIsland calls an island: a box diagonal [m] (hall stations: up to 4 x 2).
inline constexpr double kIslandSize = 5.0;

/// Scratch of ObstacleField::update() for one step (see vpf::Workspace): every entry is
/// written before it is read within the step, so one serves any number of fields in turn.
template <class T, int MaxRays, int MaxClusters>
struct FieldScratch {
  template <class U, int Size>
  using Buf = std::array<U, static_cast<std::size_t>(Size)>;

  Buf<Cluster<T>, MaxClusters> clusters{};  ///< this tick's (ObstacleField::clusters())
  Buf<int, MaxClusters> samples_n{};
  Buf<int, MaxClusters> rays{};
  Buf<int, MaxClusters> seen{};
  Buf<int, MaxClusters> first_ray{};  ///< a cluster's first window ray (kIsland's start)
  Buf<Buf<Vec2<T>, kClusterSamples>, MaxClusters> samples{};
  Buf<bool, MaxRays> in_window{};
  Buf<int, MaxRays> window{};
  Buf<int, MaxRays> pos_of_ray{};
  Buf<T, MaxRays> clear{};
  Buf<Vec2<T>, MaxRays> dir{};  ///< a window ray's direction in the world
  Buf<Vec2<T>, MaxRays> hit{};
  Buf<int, MaxRays> parent{};
  Buf<int, MaxRays> root_slot{};
  Buf<int, MaxRays> run_first{};
  Buf<int, MaxRays> run_last{};
  Buf<RawCluster<T>, MaxRays> raw{};
  Buf<int, MaxRays> order{};
  Buf<int, MaxRays> slot_of_raw{};
};

/// Static obstacles seen in the scan, clustered and latched across ticks (§2.2-§2.4).
/// Keeps, between ticks, each cluster's sample hit points (world frame) and sign.
/// @tparam MaxClusters clusters kept per tick; beyond it the closest are kept (a status).
template <class T, int MaxRays, int MaxClusters>
class ObstacleField {
 public:
  static constexpr int kSamples = kClusterSamples;  ///< hit points kept per cluster
  using Scratch = FieldScratch<T, MaxRays, MaxClusters>;

  /// Forgets every latched cluster.
  void reset() noexcept {
    prev_count_ = 0;
    count_ = 0;
    engaged_ = false;
    far_time_ = T(0);
  }

  /// An obstacle has been inside the window and has not been beyond release for long.
  bool engaged() const noexcept { return engaged_; }

  /// This tick's clusters, in the workspace of the last update() (valid while it is unused).
  ClusterSet<T> clusters(const Scratch& ws) const noexcept {
    return {ws.clusters.data(), count_, engaged_};
  }

  /// Computes O for this tick. `g_ref` is the unit reference direction for new signs (§2.4).
  /// `sign_rule` is the rule new clusters take their sign by: resolve_sign_rule() of
  /// p.vortex_sign (the caller knows whether someone is there to meet).
  ObstacleTerm<T> update(const Pose2<T>& pose, const RayScan<T, MaxRays>& scan,
                         const Vec2<T>& g_ref, VortexSign sign_rule, const Params<T>& p, T k_n,
                         T k_t, T dt, Scratch& ws) noexcept {
    ObstacleTerm<T> out;
    const Vec2<T> p_WR = pose.position();
    // window rays: static returns with clearance below rho_OR, in angular order
    // (the loop's invariants in locals: a bool stored may alias them, and they were read back
    // from memory every ray; issue #21)
    int nw = 0;
    const int n = scan.count;
    const T radius = p.radius;
    const T rho_or = p.rho_or;
    const T theta = pose.theta;
    T clearance = out.clearance;
    for (int k = 0; k < n; ++k) {
      T r;
      bool has_return;
      const auto ku = static_cast<std::size_t>(k);
      if (scan.hit[ku] != HitClass::kStatic || !ray_range(scan, k, r, has_return) || !has_return) {
        ws.in_window[ku] = false;
        continue;
      }
      const T c = r - radius;
      const bool in = c < rho_or;
      ws.in_window[ku] = in;
      clearance = std::min(clearance, c);
      if (in) {
        ws.window[static_cast<std::size_t>(nw)] = k;
        ws.clear[ku] = c;
        ws.dir[ku] = unit(theta + scan.angle[ku]);  // the cluster normal needs it too
        ws.hit[ku] = p_WR + r * ws.dir[ku];
        ++nw;
      }
    }
    out.clearance = clearance;
    // engagement is released only after release_time beyond release_factor * rho_OR
    if (out.clearance > p.release_factor * p.rho_or) {
      far_time_ += dt;
      if (engaged_ && far_time_ > p.release_time) {
        engaged_ = false;
        prev_count_ = 0;
      }
    } else {
      far_time_ = T(0);
    }
    if (nw == 0) {
      count_ = 0;
      return out;
    }
    engaged_ = true;
    label_window(scan, nw, p, ws);
    build_clusters(nw, p, out, ws);
    associate_and_sign(scan, nw, pose, g_ref, sign_rule, p, ws);
    // the spiral-vortex element of each cluster (eqs 13, 18, 19, 22)
    T best = std::numeric_limits<T>::infinity();
    for (int c = 0; c < count_; ++c) {
      Cluster<T>& cl = ws.clusters[static_cast<std::size_t>(c)];
      cl.tangent = cl.sign > 0 ? perp(cl.normal) : Vec2<T>(-perp(cl.normal));
      if (cl.clearance < best) {
        best = cl.clearance;
        out.closest = c;
      }
    }
    for (int c = 0; c < count_; ++c) {
      if (p.obstacle_mode == ObstacleMode::kClosest && c != out.closest) {
        continue;
      }
      const Cluster<T>& cl = ws.clusters[static_cast<std::size_t>(c)];
      const T w = window_weight(cl.clearance, p.rho_or);
      const T scale = w * cl.normal_sum.norm() / std::max(cl.clearance, p.rho_floor);
      out.velocity += scale * (k_n * cl.normal + k_t * cl.tangent);
      out.weight = std::max(out.weight, w);
    }
    out.clusters = count_;
    remember(nw, ws);
    return out;
  }

 private:
  // find-union over window positions (indices into ws.window)
  static int find(Scratch& ws, int i) noexcept {
    while (ws.parent[static_cast<std::size_t>(i)] != i) {
      const auto iu = static_cast<std::size_t>(i);
      ws.parent[iu] = ws.parent[static_cast<std::size_t>(ws.parent[iu])];
      i = ws.parent[iu];
    }
    return i;
  }

  static void unite(Scratch& ws, int a, int b) noexcept {
    a = find(ws, a);
    b = find(ws, b);
    if (a != b) {
      ws.parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }

  static T hit_distance(const Scratch& ws, int ka, int kb) noexcept {
    return (ws.hit[static_cast<std::size_t>(ka)] - ws.hit[static_cast<std::size_t>(kb)]).norm();
  }

  // §2.2 steps 2 and 2b: link neighbouring window rays, then close see-through gaps
  static void label_window(const RayScan<T, MaxRays>& scan, int nw, const Params<T>& p,
                           Scratch& ws) noexcept {
    const int n = scan.count;
    for (int i = 0; i < nw; ++i) {
      ws.parent[static_cast<std::size_t>(i)] = i;
      ws.pos_of_ray[static_cast<std::size_t>(ws.window[static_cast<std::size_t>(i)])] = i;
    }
    for (int i = 0; i < nw; ++i) {
      const int k = ws.window[static_cast<std::size_t>(i)];
      int prev = k - 1;
      if (prev < 0) {
        if (!scan.full_circle) {
          continue;
        }
        prev = n - 1;
      }
      if (prev != k && ws.in_window[static_cast<std::size_t>(prev)] &&
          hit_distance(ws, k, prev) < p.d_link) {
        unite(ws, i, ws.pos_of_ray[static_cast<std::size_t>(prev)]);
      }
    }
    if (!p.gap_close || nw < 2) {
      return;
    }
    // maximal runs of consecutive window rays (circular for a full scan)
    int runs = 0;
    for (int i = 0; i < nw; ++i) {
      const int k = ws.window[static_cast<std::size_t>(i)];
      if (i == 0 || ws.window[static_cast<std::size_t>(i - 1)] != k - 1) {
        ws.run_first[static_cast<std::size_t>(runs)] = i;
        ++runs;
      }
      ws.run_last[static_cast<std::size_t>(runs - 1)] = i;
    }
    if (scan.full_circle && runs > 1 && ws.window[0] == 0 &&
        ws.window[static_cast<std::size_t>(nw - 1)] == n - 1) {
      // the first and the last run touch across the seam: one run
      ws.run_first[0] = ws.run_first[static_cast<std::size_t>(runs - 1)];
      --runs;
    }
    if (runs < 2) {
      return;
    }
    const int pairs = scan.full_circle ? runs : runs - 1;
    for (int u = 0; u < pairs; ++u) {
      const int a = ws.run_last[static_cast<std::size_t>(u)];
      const int b = ws.run_first[static_cast<std::size_t>((u + 1) % runs)];
      if (hit_distance(ws, ws.window[static_cast<std::size_t>(a)],
                       ws.window[static_cast<std::size_t>(b)]) < p.d_link) {
        unite(ws, a, b);
      }
    }
  }

  // §2.2 step 3: weighted normal, clearance and sample points of each cluster
  void build_clusters(int nw, const Params<T>& p, ObstacleTerm<T>& out, Scratch& ws) noexcept {
    int roots = 0;
    for (int i = 0; i < nw; ++i) {
      if (find(ws, i) == i) {
        ws.root_slot[static_cast<std::size_t>(i)] = roots++;
      }
    }
    // raw clusters may exceed capacity: accumulate all, keep the closest MaxClusters
    for (int c = 0; c < roots; ++c) {
      ws.raw[static_cast<std::size_t>(c)] = RawCluster<T>{};
    }
    for (int i = 0; i < nw; ++i) {
      const int k = ws.window[static_cast<std::size_t>(i)];
      const auto ku = static_cast<std::size_t>(k);
      RawCluster<T>& rc =
          ws.raw[static_cast<std::size_t>(ws.root_slot[static_cast<std::size_t>(find(ws, i))])];
      const T c = ws.clear[ku];
      const T q = window_weight(c, p.rho_or) / std::max(c, p.rho_floor);
      const Vec2<T> n = -ws.dir[ku];
      rc.sum += q * n;
      rc.weight += q;
      if (c < rc.clearance) {
        rc.clearance = c;
        rc.closest_normal = n;
      }
      ++rc.rays;
    }
    for (int c = 0; c < roots; ++c) {
      ws.order[static_cast<std::size_t>(c)] = c;
    }
    int keep = roots;
    if (roots > MaxClusters) {
      out.overflow = true;
      keep = MaxClusters;
      // partial selection sort by clearance: clusters are few in practice
      for (int a = 0; a < keep; ++a) {
        int best = a;
        for (int b = a + 1; b < roots; ++b) {
          if (ws.raw[static_cast<std::size_t>(ws.order[static_cast<std::size_t>(b)])].clearance <
              ws.raw[static_cast<std::size_t>(ws.order[static_cast<std::size_t>(best)])]
                  .clearance) {
            best = b;
          }
        }
        std::swap(ws.order[static_cast<std::size_t>(a)], ws.order[static_cast<std::size_t>(best)]);
      }
    }
    for (int c = 0; c < roots; ++c) {
      ws.slot_of_raw[static_cast<std::size_t>(c)] = -1;
    }
    count_ = keep;
    for (int c = 0; c < keep; ++c) {
      const int r = ws.order[static_cast<std::size_t>(c)];
      ws.slot_of_raw[static_cast<std::size_t>(r)] = c;
      const RawCluster<T>& rc = ws.raw[static_cast<std::size_t>(r)];
      Cluster<T>& cl = ws.clusters[static_cast<std::size_t>(c)];
      cl = Cluster<T>{};
      cl.normal_sum = rc.weight > T(0) ? Vec2<T>(rc.sum / rc.weight) : Vec2<T>(Vec2<T>::Zero());
      const T len = cl.normal_sum.norm();
      cl.normal = len > T(1e-9) ? Vec2<T>(cl.normal_sum / len) : rc.closest_normal;
      cl.clearance = rc.clearance;
      ws.samples_n[static_cast<std::size_t>(c)] = 0;
      ws.rays[static_cast<std::size_t>(c)] = rc.rays;
      ws.seen[static_cast<std::size_t>(c)] = 0;
    }
    // sample points for association: evenly spaced over each cluster's rays
    for (int i = 0; i < nw; ++i) {
      const int slot = ws.slot_of_raw[static_cast<std::size_t>(
          ws.root_slot[static_cast<std::size_t>(find(ws, i))])];
      if (slot < 0) {
        continue;
      }
      const auto su = static_cast<std::size_t>(slot);
      const int idx = ws.seen[su]++;
      if (idx == 0) {
        ws.first_ray[su] = ws.window[static_cast<std::size_t>(i)];
      }
      const int rays = ws.rays[su];
      // keep ray idx when it falls on one of kSamples even positions (first and last included)
      const int want = ws.samples_n[su];
      if (want < kSamples && (rays <= kSamples || idx * (kSamples - 1) >= want * (rays - 1))) {
        ws.samples[su][static_cast<std::size_t>(want)] =
            ws.hit[static_cast<std::size_t>(ws.window[static_cast<std::size_t>(i)])];
        ws.samples_n[su] = want + 1;
      }
    }
  }

  // §2.2 step 4 and §2.4: inherit the sign of a nearby previous cluster, else choose it
  void associate_and_sign(const RayScan<T, MaxRays>& scan, int nw, const Pose2<T>& pose,
                          const Vec2<T>& g_ref, VortexSign sign_rule, const Params<T>& p,
                          Scratch& ws) noexcept {
    (void)nw;
    const T radius = p.d_assoc + p.v_max * p.control_period;
    for (int c = 0; c < count_; ++c) {
      const auto cu = static_cast<std::size_t>(c);
      Cluster<T>& cl = ws.clusters[cu];
      T best = std::numeric_limits<T>::infinity();
      // the square whose root is `best`: sqrt is monotone, so a pair whose square is not below
      // it is not nearer, and only a nearer one needs its root (issue #21: the roots were a
      // quarter of this function); the same comparisons of the same roots decide
      T best_sq = std::numeric_limits<T>::infinity();
      int match = -1;
      for (int q = 0; q < prev_count_; ++q) {
        const auto qu = static_cast<std::size_t>(q);
        for (int a = 0; a < ws.samples_n[cu]; ++a) {
          for (int b = 0; b < prev_samples_n_[qu]; ++b) {
            const T sq = (ws.samples[cu][static_cast<std::size_t>(a)] -
                          prev_samples_[qu][static_cast<std::size_t>(b)])
                             .squaredNorm();
            if (!(sq < best_sq)) {
              continue;
            }
            const T d = std::sqrt(sq);
            if (d < best) {
              best = d;
              best_sq = sq;
              match = q;
            }
          }
        }
      }
      if (match >= 0 && best < radius) {
        cl.sign = prev_sign_[static_cast<std::size_t>(match)];
        cl.is_new = false;
        continue;
      }
      cl.is_new = true;
      // A fixed sense is a traffic rule: where four flows cross between stations (warehouse_1000)
      // robots that each took their goal's side met head-on at every station corner; with one
      // sense for all, as the inter-robot term's keep-right already is, the flows go round.
      // kTraffic (resolved by the caller) applies it only where there is someone to meet.
      if (sign_rule == VortexSign::kCounterClockwise || sign_rule == VortexSign::kClockwise) {
        cl.sign = sign_rule == VortexSign::kCounterClockwise ? 1 : -1;
        continue;
      }
      // kIsland (resolved by the caller like kTraffic): the crowd's sense only round an island
      if (sign_rule == VortexSign::kIsland && is_island(scan, pose, ws.first_ray[cu], p)) {
        cl.sign = 1;
        continue;
      }
      const Vec2<T> t_plus = perp(cl.normal);
      const T tau = t_plus.dot(g_ref);
      if (std::abs(tau) > p.tau_tie) {
        cl.sign = tau > T(0) ? 1 : -1;
      } else {
        const T f_plus = free_space(scan, pose, t_plus);
        const T f_minus = free_space(scan, pose, Vec2<T>(-t_plus));
        // equal within a centimetre is a tie (rounding of a symmetric scan): s = +1
        cl.sign = f_plus >= f_minus - T(0.01) ? 1 : -1;
      }
    }
  }

  /// The outline through ray `k0`, followed ray by ray beyond the window at any range while
  /// consecutive static hit points lie within d_link, ends on both sides (a ray that passes it,
  /// one with no return, or a robot in front of it) within a box of diagonal kIslandSize:
  /// a station's outline does, a corridor's or a hall's wall runs on. Unknown (false) where it
  /// runs out of a partial scan's field of view or closes round the robot.
  static bool is_island(const RayScan<T, MaxRays>& scan, const Pose2<T>& pose, int k0,
                        const Params<T>& p) noexcept {
    const int n = scan.count;
    const Vec2<T> p_WR = pose.position();
    const auto hit_at = [&](int k, Vec2<T>& h) {
      T r;
      bool has_return;
      if (scan.hit[static_cast<std::size_t>(k)] != HitClass::kStatic ||
          !ray_range(scan, k, r, has_return) || !has_return) {
        return false;
      }
      h = p_WR + r * unit(pose.theta + scan.angle[static_cast<std::size_t>(k)]);
      return true;
    };
    Vec2<T> h0;
    if (k0 < 0 || k0 >= n || !hit_at(k0, h0)) {
      return false;
    }
    Vec2<T> lo = h0;
    Vec2<T> hi = h0;
    const T size_sq = T(kIslandSize * kIslandSize);
    const T link_sq = p.d_link * p.d_link;
    int steps = 0;
    for (const int step : {1, -1}) {
      Vec2<T> prev = h0;
      int k = k0;
      for (;;) {
        k += step;
        if (k < 0 || k >= n) {
          if (!scan.full_circle) {
            return false;
          }
          k = (k + n) % n;
        }
        if (k == k0 || ++steps > n) {
          return false;
        }
        Vec2<T> h;
        if (!hit_at(k, h) || !((h - prev).squaredNorm() < link_sq)) {
          break;
        }
        lo = lo.cwiseMin(h);
        hi = hi.cwiseMax(h);
        if ((hi - lo).squaredNorm() > size_sq) {
          return false;
        }
        prev = h;
      }
    }
    return true;
  }

  // mean range of the rays within +-45 degrees of a world direction (no return = range_max)
  static T free_space(const RayScan<T, MaxRays>& scan, const Pose2<T>& pose,
                      const Vec2<T>& dir_W) noexcept {
    const T a_R = std::atan2(dir_W.y(), dir_W.x()) - pose.theta;
    T sum = T(0);
    int n = 0;
    for (int k = 0; k < scan.count; ++k) {
      T r;
      bool has_return;
      if (!ray_range(scan, k, r, has_return)) {
        continue;
      }
      if (std::abs(wrap(scan.angle[static_cast<std::size_t>(k)] - a_R)) < kPi<T> / T(4)) {
        sum += has_return ? std::min(r, scan.range_max) : scan.range_max;
        ++n;
      }
    }
    return n > 0 ? sum / T(n) : T(0);
  }

  void remember(int nw, const Scratch& ws) noexcept {
    (void)nw;
    prev_count_ = count_;
    for (int c = 0; c < count_; ++c) {
      const auto cu = static_cast<std::size_t>(c);
      prev_sign_[cu] = ws.clusters[cu].sign;
      prev_samples_n_[cu] = ws.samples_n[cu];
      prev_samples_[cu] = ws.samples[cu];
    }
  }

  template <class U, int Size>
  using Buf = std::array<U, static_cast<std::size_t>(Size)>;

  // state kept between ticks
  int prev_count_ = 0;
  Buf<std::int8_t, MaxClusters> prev_sign_{};
  Buf<int, MaxClusters> prev_samples_n_{};
  Buf<Buf<Vec2<T>, kSamples>, MaxClusters> prev_samples_{};
  bool engaged_ = false;
  T far_time_ = T(0);
  int count_ = 0;  // this tick's clusters (in the workspace)
};

}  // namespace vpf::detail
