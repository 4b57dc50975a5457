// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/robots.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/robots.hpp>

template struct vpf::detail::RobotTerm<float>;
template struct vpf::detail::RobotTerm<double>;
template vpf::detail::RobotTerm<float> vpf::detail::robot_term(const vpf::Pose2<float>&,
                                                               const vpf::RayScan<float, 64>&,
                                                               const vpf::Params<float>&) noexcept;
template vpf::detail::RobotTerm<double> vpf::detail::robot_term(
    const vpf::Pose2<double>&, const vpf::RayScan<double, 360>&,
    const vpf::Params<double>&) noexcept;
template class vpf::detail::StationaryRobots<float, 64>;
template class vpf::detail::StationaryRobots<double, 360>;
