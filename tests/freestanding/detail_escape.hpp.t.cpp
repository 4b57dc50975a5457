// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/detail/escape.hpp> (internal) stands alone without exceptions, RTTI or heap.
#include <vpf/detail/escape.hpp>

template class vpf::detail::TrapEscape<float, 64, 8, 512>;
template class vpf::detail::TrapEscape<double, 360, 32, 512>;
