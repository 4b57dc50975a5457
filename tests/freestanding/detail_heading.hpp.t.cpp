// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/heading.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/heading.hpp>

template vpf::Command<float> vpf::detail::map_resultant(const vpf::Vec2<float>&, float,
                                                        const vpf::Params<float>&) noexcept;
template vpf::Command<double> vpf::detail::map_resultant(const vpf::Vec2<double>&, double,
                                                         const vpf::Params<double>&) noexcept;
template float vpf::detail::paper_sum_omega(const vpf::Vec2<float>&, float, const vpf::Vec2<float>&,
                                            float, const vpf::detail::RobotTerm<float>&, float,
                                            const vpf::Params<float>&) noexcept;
template double vpf::detail::paper_sum_omega(const vpf::Vec2<double>&, double,
                                             const vpf::Vec2<double>&, double,
                                             const vpf::detail::RobotTerm<double>&, double,
                                             const vpf::Params<double>&) noexcept;
