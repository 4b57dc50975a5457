# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# Firmware in the loop (issue #24): for each robot of ROBOTS (;-separated), records its
# controller on SCENARIO seed SEED with vpfsim (--record-controller; SETS: extra `--set`
# overrides, ;-separated), replays every tick of the record on the Cortex-M4F image under QEMU
# (IMAGE) and on the host float build (HOST), and compares them per tick with COMPARE
# (fw_compare: tolerances TOL_V, TOL_OMEGA, same modes). The robots' ticks together must be at
# least MIN_TICKS. Fails, never skips, when QEMU or the image is missing.
cmake_minimum_required(VERSION 3.25)
foreach(v VPFSIM QEMU IMAGE HOST COMPARE OUT ROBOTS SCENARIO SEED TOL_V TOL_OMEGA MIN_TICKS)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "replay.cmake: ${v} is not set (QEMU: apt-get install qemu-system-arm; "
      "IMAGE: arm-none-eabi-g++; both from scripts/setup.sh)")
  endif()
endforeach()
if(NOT EXISTS ${IMAGE})
  message(FATAL_ERROR "no firmware image at ${IMAGE}")
endif()
if(NOT EXISTS ${QEMU})
  message(FATAL_ERROR "qemu-system-arm not found (${QEMU}): apt-get install qemu-system-arm")
endif()
file(REMOVE_RECURSE ${OUT})
# the cost per tick counts SysTick ticks x 40 (fw_compare): a loop of 2e6 instructions must
# take 50000 counts under -icount shift=0
execute_process(COMMAND ${QEMU} -M mps2-an386 -nographic -monitor none -serial none
  -semihosting-config enable=on,target=native -icount shift=0 -kernel ${IMAGE}
  -append --calibrate TIMEOUT 60 RESULT_VARIABLE rc OUTPUT_VARIABLE cal ERROR_VARIABLE qerr)
if(NOT rc EQUAL 0 OR NOT cal MATCHES "instructions: 50000\n")
  message(FATAL_ERROR "the image's SysTick is not 40 instructions a count (${rc}): ${cal}${qerr}")
endif()
set(set_args "")
foreach(s ${SETS})
  list(APPEND set_args --set ${s})
endforeach()
if(DEFINED CONTROLLER AND NOT CONTROLLER STREQUAL "")
  list(APPEND set_args --controller ${CONTROLLER})
endif()
set(total 0)
set(failed "")
foreach(ROBOT ${ROBOTS})
  set(dir ${OUT}/${ROBOT})
  file(MAKE_DIRECTORY ${dir})
  execute_process(COMMAND ${VPFSIM} --scenario ${SCENARIO} --seeds ${SEED} ${set_args}
    --record-controller ${ROBOT} --record-out ${dir}/record.vpfctl --out ${dir}/run
    --no-trajectories --quiet --jobs 1
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "vpfsim --record-controller ${ROBOT} failed (${rc}): ${err}")
  endif()
  # relative paths: semihosting opens them in QEMU's working directory
  execute_process(COMMAND ${QEMU} -M mps2-an386 -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -icount shift=0 -kernel ${IMAGE}
    -append "record.vpfctl mcu.replies"
    WORKING_DIRECTORY ${dir} TIMEOUT 600 RESULT_VARIABLE rc OUTPUT_VARIABLE qout
    ERROR_VARIABLE qerr)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the image failed under QEMU (${rc}): ${qout}${qerr}")
  endif()
  execute_process(COMMAND ${HOST} record.vpfctl host.replies WORKING_DIRECTORY ${dir}
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the host float replay failed (${rc}): ${err}")
  endif()
  execute_process(COMMAND ${COMPARE} record.vpfctl mcu.replies host.replies --tol-v ${TOL_V}
    --tol-omega ${TOL_OMEGA} --min-ticks 1 WORKING_DIRECTORY ${dir}
    RESULT_VARIABLE rc OUTPUT_VARIABLE report)
  file(WRITE ${dir}/report.txt "${report}")
  message(STATUS "${SCENARIO} seed ${SEED}, robot ${ROBOT} ${SETS}:\n${report}")
  if(NOT rc EQUAL 0)
    list(APPEND failed ${ROBOT})
  endif()
  string(REGEX MATCH "([0-9]+) ticks recorded" m "${report}")
  math(EXPR total "${total} + ${CMAKE_MATCH_1}")
endforeach()
if(failed)
  message(FATAL_ERROR "the image's commands differ from the host float build's beyond the "
    "tolerance for ${failed} (${OUT}/<robot>/report.txt)")
endif()
if(total LESS MIN_TICKS)
  message(FATAL_ERROR "only ${total} ticks replayed (at least ${MIN_TICKS})")
endif()
message(STATUS "${total} ticks replayed within the tolerance")
