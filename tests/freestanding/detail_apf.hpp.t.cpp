// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/apf.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/apf.hpp>

template vpf::Command<float> vpf::detail::apf_command(
    const vpf::Pose2<float>&, const vpf::Vec2<float>&, const vpf::RayScan<float, 64>&,
    const vpf::detail::RobotTerm<float>&, const vpf::Params<float>&, vpf::Mode&) noexcept;
template vpf::Command<double> vpf::detail::apf_command(
    const vpf::Pose2<double>&, const vpf::Vec2<double>&, const vpf::RayScan<double, 360>&,
    const vpf::detail::RobotTerm<double>&, const vpf::Params<double>&, vpf::Mode&) noexcept;
