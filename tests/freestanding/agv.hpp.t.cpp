// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/agv.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/agv.hpp>

template class vpf::AgvController<float, 64, 8>;
template class vpf::AgvController<double, 360, 64>;
