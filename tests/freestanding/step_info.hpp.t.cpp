// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/step_info.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/step_info.hpp>

template struct vpf::StepInfo<float>;
template struct vpf::StepInfo<double>;
static_assert(vpf::to_string(vpf::Mode::kCirculate)[0] == 'c');
