# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# Fails when a core header (outside include/vpf/sim) uses a facility the firmware contract forbids.
file(GLOB_RECURSE headers ${ROOT}/*.hpp)
set(bad "")
foreach(h IN LISTS headers)
  if(h MATCHES "/vpf/sim/")
    continue()
  endif()
  file(STRINGS ${h} lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n}+1")
    string(REGEX REPLACE "//.*$" "" code "${line}")
    if(code MATCHES "#include <(iostream|ostream|istream|vector|string|map|unordered_map|list|deque|functional|memory|sstream|fstream|stdexcept|cstdio|stdio.h)>"
       OR code MATCHES "(^|[^_a-zA-Z])(throw|typeid|dynamic_cast|malloc|calloc|realloc|free)[ (]"
       OR code MATCHES "(^|[^_a-zA-Z])new[ (]")
      string(APPEND bad "${h}:${n}: ${line}\n")
    endif()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "forbidden facility in the firmware core:\n${bad}")
endif()
message(STATUS "core headers: ${CMAKE_MATCH_COUNT}ok")
