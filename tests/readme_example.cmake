# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# Extracts the first ```cpp block under the README heading that mentions "firmware" and
# compiles it as firmware would: no exceptions, no RTTI, warnings as errors.
# Arguments: README, CXX, INCLUDE, EIGEN, OUT.
file(READ ${README} text)
string(REGEX MATCH "\n## [^\n]*[Ff]irmware[^\n]*\n" heading "${text}")
if(NOT heading)
  message(FATAL_ERROR "README has no heading that mentions firmware")
endif()
string(FIND "${text}" "${heading}" at)
string(SUBSTRING "${text}" ${at} -1 rest)
string(FIND "${rest}" "```cpp\n" start)
if(start EQUAL -1)
  message(FATAL_ERROR "no ```cpp block under '${heading}'")
endif()
math(EXPR start "${start}+7")
string(SUBSTRING "${rest}" ${start} -1 rest)
string(FIND "${rest}" "```" stop)
string(SUBSTRING "${rest}" 0 ${stop} code)
string(REGEX MATCHALL "\n" lines "${code}")
list(LENGTH lines n)
message(STATUS "README firmware example: ${n} lines")
if(n GREATER 32)
  message(FATAL_ERROR "the README firmware example has ${n} lines (at most ~30)")
endif()
file(WRITE ${OUT}/readme_example.cpp "${code}")
execute_process(COMMAND ${CXX} -std=c++17 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic
  -Wshadow -Wconversion -Wdouble-promotion -Werror -DEIGEN_NO_MALLOC -I${INCLUDE} -isystem ${EIGEN}
  -c ${OUT}/readme_example.cpp -o ${OUT}/readme_example.o
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the README firmware example does not compile:\n${err}")
endif()
