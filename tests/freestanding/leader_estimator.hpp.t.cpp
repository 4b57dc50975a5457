// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/leader_estimator.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/leader_estimator.hpp>

template struct vpf::LeaderObservation<float>;
template struct vpf::LeaderObservation<double>;
template struct vpf::LeaderEstimate<float>;
template struct vpf::LeaderEstimate<double>;
template class vpf::LeaderEstimator<float>;
template class vpf::LeaderEstimator<double>;
