// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/follower_controller.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/follower_controller.hpp>

template struct vpf::FormationSlot<float>;
template struct vpf::FormationSlot<double>;
template class vpf::FollowerController<float, 64, 8>;
template class vpf::FollowerController<double, 360, 32>;
template class vpf::FollowerController<float, 64, 8, vpf::Scratch::kShared>;
template class vpf::FollowerController<double, 360, 32, vpf::Scratch::kShared>;
