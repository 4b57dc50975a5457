// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/route.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/route.hpp>

template int vpf::detail::advance_segment(const vpf::Vec2<float>*, int, int,
                                          const vpf::Vec2<float>&) noexcept;
template vpf::Vec2<double> vpf::detail::route_lookahead(const vpf::Vec2<double>*, int, int,
                                                        const vpf::Vec2<double>&, double) noexcept;
