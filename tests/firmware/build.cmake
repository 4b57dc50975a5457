# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# Cross-compiles tests/firmware/firmware_main.cpp for a Cortex-M4F and reports code size and
# the stack use of the control tick. Arguments: CXX, SRC, INCLUDE, EIGEN, OUT.
set(flags -std=c++17 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os
  -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections -fstack-usage
  -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_STATIC_ALIGN_BYTES=0 -DEIGEN_NO_MALLOC -DNDEBUG
  -Wall -Wextra -Wdouble-promotion -Werror)
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${CXX} ${flags} -I${INCLUDE} -isystem ${EIGEN} -c ${SRC} -o ${OUT}/fw.o
  RESULT_VARIABLE rc ERROR_VARIABLE err WORKING_DIRECTORY ${OUT})
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cross compile failed:\n${err}")
endif()
execute_process(COMMAND ${CXX} -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
  --specs=nosys.specs -Wl,--gc-sections ${OUT}/fw.o -o ${OUT}/fw.elf
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cross link failed:\n${err}")
endif()
get_filename_component(bindir ${CXX} DIRECTORY)
execute_process(COMMAND ${bindir}/arm-none-eabi-size ${OUT}/fw.elf OUTPUT_VARIABLE size)
file(GLOB su ${OUT}/*.su)
file(READ ${su} stack)
string(REGEX MATCHALL "[^\n]*vpf_control_tick[^\n]*" tick "${stack}")
message(STATUS "Cortex-M4F image:\n${size}stack of the control tick (frame, callees inlined): ${tick}")
