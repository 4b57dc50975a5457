// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file
/// What a controller is told of the robots around it: each one's position, velocity and size
/// now, in the frame of the pose it is given. The input of Params::method = kOrca (issue #23);
/// NeighbourTable::states() fills it from what the radio received.

#include <cstdint>

#include <vpf/types.hpp>

namespace vpf {

/// One neighbour now.
template <class T>
struct NeighbourState {
  std::int32_t id = -1;  ///< its id (the robot_id its scan returns are labelled with), -1 none
  Vec2<T> position{};    ///< centre [m]
  Vec2<T> velocity{};    ///< velocity of its centre [m/s]
  T radius = T(0);       ///< body radius [m], > 0
};

/// A read-only view of `count` neighbour states at `items` (not owned; no copy is made).
template <class T>
struct Neighbours {
  const NeighbourState<T>* items = nullptr;
  int count = 0;
};

}  // namespace vpf
