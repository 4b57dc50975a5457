// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/obstacles.hpp> (internal) stands alone without exceptions, RTTI or
// heap.
#include <vpf/detail/obstacles.hpp>

template class vpf::detail::ObstacleField<float, 64, 8>;
template class vpf::detail::ObstacleField<double, 360, 32>;
