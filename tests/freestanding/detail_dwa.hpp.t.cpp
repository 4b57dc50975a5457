// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/dwa.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/dwa.hpp>

template vpf::Command<float> vpf::detail::dwa_command(
    const vpf::Pose2<float>&, const vpf::Vec2<float>&, const vpf::RayScan<float, 64>&,
    const vpf::Command<float>&, const vpf::Params<float>&, vpf::detail::ScanPoints<float, 64>&,
    vpf::Mode&) noexcept;
template vpf::Command<double> vpf::detail::dwa_command(
    const vpf::Pose2<double>&, const vpf::Vec2<double>&, const vpf::RayScan<double, 360>&,
    const vpf::Command<double>&, const vpf::Params<double>&, vpf::detail::ScanPoints<double, 360>&,
    vpf::Mode&) noexcept;
