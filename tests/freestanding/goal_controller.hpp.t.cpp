// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/goal_controller.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/goal_controller.hpp>

template class vpf::GoalController<float, 64, 8>;
template class vpf::GoalController<double, 360, 32>;
template class vpf::GoalController<float, 64, 8, vpf::Scratch::kShared>;
template class vpf::GoalController<double, 360, 32, vpf::Scratch::kShared>;
