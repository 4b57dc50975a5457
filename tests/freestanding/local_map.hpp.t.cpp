// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/local_map.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/local_map.hpp>

template class vpf::LocalMap<float, 64>;
template class vpf::LocalMap<double, 128>;
template void vpf::LocalMap<float, 64>::integrate<64>(const vpf::Pose2<float>&,
                                                      const vpf::RayScan<float, 64>&) noexcept;
