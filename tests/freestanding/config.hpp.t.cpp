// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
// Compile-only: <vpf/config.hpp> stands alone without exceptions, RTTI or heap.
#include <vpf/config.hpp>
