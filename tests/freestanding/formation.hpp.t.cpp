// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/formation.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/formation.hpp>

template class vpf::FormationManager<float, 4>;
template class vpf::FormationManager<double, 8>;
