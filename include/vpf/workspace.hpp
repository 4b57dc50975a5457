// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// Workspace: the scratch memory of one control step, apart from the state a controller keeps
/// between steps (issue #21).

#include <cstdint>
#include <type_traits>

#include <vpf/detail/dwa.hpp>
#include <vpf/detail/obstacles.hpp>
#include <vpf/detail/rays.hpp>
#include <vpf/detail/robots.hpp>

namespace vpf {

/// What a controller computes from one scan and forgets before the next: the obstacle
/// window, its find-union forest and raw clusters, the robot centres the scan implies, the
/// scan with standing robots relabelled, DWA's points. Most of a controller's size at a large
/// MaxRays.
///
/// A controller owns one by default (Scratch::kOwn: self-contained, and the step's stack use
/// stays small on firmware). With Scratch::kShared it keeps only its state and is handed a
/// workspace at every step: one workspace then serves every controller stepped in turn on one
/// thread (never two steps at once), which is what keeps a simulator's 1,000 robots at a few
/// kilobytes each. Its contents mean nothing between steps, so which workspace a step gets
/// never changes what it returns.
template <class T, int MaxRays, int MaxClusters = 32>
struct Workspace {
  detail::FieldScratch<T, MaxRays, MaxClusters> field{};
  detail::StationaryScratch<T, MaxRays> stationary{};
  detail::ScanPoints<T, MaxRays> points;           ///< DWA's returns in reach (filled by each step)
  detail::RayDirections<T, MaxRays> directions{};  ///< the rays' unit vectors, robot frame
};

/// Where a controller's Workspace lives.
enum class Scratch : std::uint8_t {
  kOwn,     ///< inside the controller; step() without a workspace argument
  kShared,  ///< outside: every step() is handed one
};

namespace detail {
/// The member a Scratch::kShared controller keeps instead of a workspace.
struct NoWorkspace {};

template <class W, Scratch S>
using OwnWorkspace = std::conditional_t<S == Scratch::kOwn, W, NoWorkspace>;
}  // namespace detail

}  // namespace vpf
