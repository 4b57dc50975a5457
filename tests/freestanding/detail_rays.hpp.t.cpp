// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/rays.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/rays.hpp>

template float vpf::detail::window_weight(float, float) noexcept;
template double vpf::detail::window_weight(double, double) noexcept;
template bool vpf::detail::ray_range(const vpf::RayScan<float, 64>&, int, float&, bool&) noexcept;
template bool vpf::detail::ray_range(const vpf::RayScan<double, 360>&, int, double&,
                                     bool&) noexcept;
template vpf::Status vpf::detail::check_scan(const vpf::RayScan<float, 64>&) noexcept;
template vpf::Status vpf::detail::check_scan(const vpf::RayScan<double, 360>&) noexcept;
template class vpf::detail::RayDirections<float, 64>;
template class vpf::detail::RayDirections<double, 360>;
