// SPDX-FileCopyrightText: 2026 The vpf authors
// SPDX-License-Identifier: Apache-2.0
#pragma once
// Typed tests over the scalars of the firmware contract, named float/double in test output.
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

namespace vpf::testing {

using Scalars = ::testing::Types<float, double>;

struct ScalarNames {
  template <class T>
  static std::string GetName(int /*index*/) {  // NOLINT(readability-identifier-naming): gtest API
    return std::is_same_v<T, float> ? "float" : "double";
  }
};

}  // namespace vpf::testing
