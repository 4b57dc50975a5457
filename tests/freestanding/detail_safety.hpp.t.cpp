// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/safety.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/safety.hpp>

template float vpf::detail::safety_limit(const vpf::RayScan<float, 64>&, const vpf::Params<float>&,
                                         float, const vpf::Vec2<float>*, float) noexcept;
template double vpf::detail::safety_limit(const vpf::RayScan<double, 360>&,
                                          const vpf::Params<double>&, double,
                                          const vpf::Vec2<double>*, double) noexcept;
template float vpf::detail::arc_travel(float, float, float, float, float) noexcept;
template double vpf::detail::arc_travel(double, double, double, double, double) noexcept;
template vpf::Command<float> vpf::detail::bounded(vpf::Command<float>,
                                                  const vpf::Params<float>&) noexcept;
template vpf::Command<double> vpf::detail::bounded(vpf::Command<double>,
                                                   const vpf::Params<double>&) noexcept;
template void vpf::detail::scan_clearances(const vpf::RayScan<float, 64>&, float, float&,
                                           float&) noexcept;
template void vpf::detail::scan_clearances(const vpf::RayScan<double, 360>&, double, double&,
                                           double&) noexcept;
