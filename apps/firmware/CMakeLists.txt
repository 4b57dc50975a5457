# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# Firmware in the loop (issue #24): the replay program fw_replay.cpp built twice from one source,
# as the Cortex-M4F image for QEMU's mps2-an386 (arm-none-eabi-g++, newlib with semihosting;
# built with `all` when the cross compiler is installed) and for the host in float
# (fw_replay_host), plus fw_compare, which compares their replies per tick.

add_executable(fw_replay_host fw_replay.cpp)
target_link_libraries(fw_replay_host PRIVATE vpf::core vpf_warnings)
target_compile_options(fw_replay_host PRIVATE -fno-exceptions -fno-rtti)
target_compile_definitions(fw_replay_host PRIVATE EIGEN_NO_MALLOC)

add_executable(fw_compare fw_compare.cpp)
target_link_libraries(fw_compare PRIVATE vpf::core vpf_warnings)

find_program(VPF_ARM_CXX arm-none-eabi-g++)
set(VPF_FIRMWARE_ELF "")
if(VPF_ARM_CXX)
  # the flags of tests/firmware/build.cmake (the README's): hard float on the FPv4-SP FPU
  set(arch -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
  set(flags ${arch} -std=c++17 -Os -fno-exceptions -fno-rtti -ffunction-sections
    -fdata-sections -fstack-usage -DEIGEN_DONT_VECTORIZE -DEIGEN_MAX_STATIC_ALIGN_BYTES=0
    -DEIGEN_NO_MALLOC -DNDEBUG -DVPF_FW_TARGET -Wall -Wextra -Wdouble-promotion -Werror)
  set(out ${CMAKE_CURRENT_BINARY_DIR})
  file(GLOB_RECURSE core_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/vpf/*.hpp)
  add_custom_command(OUTPUT ${out}/fw_replay.o
    COMMAND ${VPF_ARM_CXX} ${flags} -I${PROJECT_SOURCE_DIR}/include -isystem ${EIGEN3_INCLUDE_DIR}
      -c ${CMAKE_CURRENT_SOURCE_DIR}/fw_replay.cpp -o ${out}/fw_replay.o
    DEPENDS fw_replay.cpp fw_io.hpp ${core_headers}
    WORKING_DIRECTORY ${out} COMMENT "firmware: fw_replay.cpp for the Cortex-M4F" VERBATIM)
  add_custom_command(OUTPUT ${out}/startup.o
    COMMAND ${VPF_ARM_CXX} ${flags} -c ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp -o ${out}/startup.o
    DEPENDS startup.cpp WORKING_DIRECTORY ${out} VERBATIM)
  add_custom_command(OUTPUT ${out}/fw_replay.elf
    COMMAND ${VPF_ARM_CXX} ${arch} --specs=rdimon.specs -nostartfiles
      -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld -Wl,--gc-sections
      ${out}/startup.o ${out}/fw_replay.o -o ${out}/fw_replay.elf
    DEPENDS ${out}/startup.o ${out}/fw_replay.o mps2_an386.ld
    COMMENT "firmware: fw_replay.elf (mps2-an386)" VERBATIM)
  add_custom_target(vpf_firmware_image ALL DEPENDS ${out}/fw_replay.elf)
  set(VPF_FIRMWARE_ELF ${out}/fw_replay.elf)
else()
  message(WARNING "arm-none-eabi-g++ not found: no firmware image; vpfsim --firmware and the "
    "firmware.* tests will fail (run scripts/setup.sh)")
endif()
set(VPF_FIRMWARE_ELF ${VPF_FIRMWARE_ELF} PARENT_SCOPE)
