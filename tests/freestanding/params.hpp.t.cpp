// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/params.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/params.hpp>

template vpf::Status vpf::validate(const vpf::Params<float>&) noexcept;
template vpf::Status vpf::validate(const vpf::Params<double>&) noexcept;
