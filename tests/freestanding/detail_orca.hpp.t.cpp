// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/orca.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/orca.hpp>

template vpf::Command<float> vpf::detail::orca_command(
    const vpf::Pose2<float>&, const vpf::Vec2<float>&, const vpf::RayScan<float, 64>&,
    const vpf::Neighbours<float>&, const vpf::Command<float>&, const vpf::Params<float>&,
    vpf::Mode&, vpf::Vec2<float>*) noexcept;
template vpf::Command<double> vpf::detail::orca_command(
    const vpf::Pose2<double>&, const vpf::Vec2<double>&, const vpf::RayScan<double, 360>&,
    const vpf::Neighbours<double>&, const vpf::Command<double>&, const vpf::Params<double>&,
    vpf::Mode&, vpf::Vec2<double>*) noexcept;
