// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/neighbours.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/neighbours.hpp>

template struct vpf::NeighbourMessage<float>;
template struct vpf::NeighbourMessage<double>;
template struct vpf::NeighbourParams<float>;
template struct vpf::NeighbourParams<double>;
template class vpf::NeighbourTable<float, 8>;
template class vpf::NeighbourTable<double, 64>;
template vpf::Status vpf::NeighbourTable<float, 8>::classify<64>(
    const vpf::Pose2<float>&, float, vpf::RayScan<float, 64>&,
    const vpf::Vec2<float>*) const noexcept;
template vpf::Status vpf::NeighbourTable<double, 64>::classify<360>(
    const vpf::Pose2<double>&, double, vpf::RayScan<double, 360>&,
    const vpf::Vec2<double>*) const noexcept;
