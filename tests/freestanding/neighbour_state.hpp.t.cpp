// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/neighbour_state.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/neighbour_state.hpp>

template struct vpf::NeighbourState<float>;
template struct vpf::NeighbourState<double>;
template struct vpf::Neighbours<float>;
template struct vpf::Neighbours<double>;
