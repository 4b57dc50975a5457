# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# A firmware-like consumer: finds the installed (or build-tree) package and uses vpf::core
# without exceptions or RTTI.
cmake_minimum_required(VERSION 3.16)
project(vpf_consumer CXX)
find_package(vpf 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_compile_options(consumer PRIVATE -fno-exceptions -fno-rtti -Wall -Wextra -Werror)
target_link_libraries(consumer PRIVATE vpf::core)
