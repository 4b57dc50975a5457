// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/flows.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/flows.hpp>

template vpf::Vec2<float> vpf::flow::doublet(const vpf::Vec2<float>&, const vpf::Vec2<float>&,
                                             float, float) noexcept;
template vpf::Vec2<double> vpf::flow::spiral_vortex(const vpf::Vec2<double>&,
                                                    const vpf::Vec2<double>&, double,
                                                    double) noexcept;
