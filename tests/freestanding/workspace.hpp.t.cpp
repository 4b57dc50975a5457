// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/workspace.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/workspace.hpp>

template struct vpf::Workspace<float, 64, 8>;
template struct vpf::Workspace<double, 360, 32>;
