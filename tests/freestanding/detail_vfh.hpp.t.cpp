// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/vfh.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/vfh.hpp>

template class vpf::detail::VfhPlus<float>;
template class vpf::detail::VfhPlus<double>;
template vpf::Command<float> vpf::detail::VfhPlus<float>::command<64>(
    const vpf::Pose2<float>&, const vpf::Vec2<float>&, const vpf::RayScan<float, 64>&, float,
    const vpf::Params<float>&, vpf::Mode&) noexcept;
template vpf::Command<double> vpf::detail::VfhPlus<double>::command<360>(
    const vpf::Pose2<double>&, const vpf::Vec2<double>&, const vpf::RayScan<double, 360>&, double,
    const vpf::Params<double>&, vpf::Mode&) noexcept;
