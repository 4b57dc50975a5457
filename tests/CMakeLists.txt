# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
include(GoogleTest)

# one test binary per area; a new tests/<area>/*_test.cpp is picked up on the next configure
function(vpf_test_area area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${area}_tests ${sources})
  target_link_libraries(${area}_tests PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main
    vpf_warnings)
  target_compile_definitions(${area}_tests PRIVATE
    VPF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VPF_BINARY_DIR="${PROJECT_BINARY_DIR}"
    $<$<TARGET_EXISTS:vpfsim>:VPFSIM_EXE="$<TARGET_FILE:vpfsim>">)
  gtest_discover_tests(${area}_tests PROPERTIES LABELS ${area} DISCOVERY_TIMEOUT 60)
endfunction()

vpf_test_area(core vpf::core)
if(VPF_BUILD_SIM)
  vpf_test_area(sim vpf::sim)
  # the private sim headers are part of what the sim tests check
  if(TARGET sim_tests)
    target_include_directories(sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(sim_tests PRIVATE box2d::box2d fcl ccd tomlplusplus::tomlplusplus PNG::PNG)
  endif()
  vpf_test_area(app vpf::sim)
  # the README's outcome table (issue #17): its first seeds in the default suite (label
  # outcome), the 100-seed bars under `full`; one binary, split by the gtest filter
  add_executable(outcome_tests outcome/outcome_test.cpp)
  target_link_libraries(outcome_tests PRIVATE vpf::sim GTest::gtest GTest::gtest_main vpf_warnings)
  gtest_discover_tests(outcome_tests TEST_FILTER "-*OutcomeBars*"
    PROPERTIES LABELS outcome DISCOVERY_TIMEOUT 60)
  add_test(NAME full.outcome_bars COMMAND outcome_tests
    --gtest_filter=*OutcomeBars*:-*OutcomeBarsFamilies*:*OutcomeBarsHall*:*OutcomeBarsScaleAblations*:*OutcomeBarsScaleSeeds*)
  set_tests_properties(full.outcome_bars PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 3600)
  # the procedural families' 100-seed bars (issue #20, seeds 1000:1100): 24 cells, about 20
  # minutes on 2 cores, apart so neither outgrows its timeout
  add_test(NAME full.outcome_families COMMAND outcome_tests --gtest_filter=*OutcomeBarsFamilies*)
  set_tests_properties(full.outcome_families PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 3600)
  # the hall family's five seeds of up to 1,000 robots, one pallet each and as a 1,200 s loop
  # (issue #20): about 36 minutes on 2 cores
  add_test(NAME full.outcome_hall COMMAND outcome_tests --gtest_filter=*OutcomeBarsHall.*)
  set_tests_properties(full.outcome_hall PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 3600)
  # the same five halls under the memory mode (README, "Memory mode"): about 37 minutes
  add_test(NAME full.outcome_hall_memory COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsHallMemory.*)
  set_tests_properties(full.outcome_hall_memory PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # warehouse_1000 seed 0 with one part of the robot ideal at a time (issue #19): seven runs of
  # 1,000 robots, two at a time, about 30 minutes on 2 cores
  add_test(NAME full.outcome_warehouse_ablations COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsScaleAblations.*)
  set_tests_properties(full.outcome_warehouse_ablations PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # warehouse_1000's ten seeds with the defaults (issue #19's 90 % bar): about 25 minutes on 2 cores
  add_test(NAME full.outcome_warehouse_seeds COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsScaleSeedsDefault.*)
  set_tests_properties(full.outcome_warehouse_seeds PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # ... with the simulator's labels (issue #19): seed 0 is not typical; about 25 minutes
  add_test(NAME full.outcome_warehouse_oracle_labels COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsScaleSeeds.*)
  set_tests_properties(full.outcome_warehouse_oracle_labels PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # ... and without the traffic exit of an escape (docs/method-extensions.md §4.6): about 25 minutes
  add_test(NAME full.outcome_warehouse_traffic_exit COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsScaleSeedsNoTrafficExit.*)
  set_tests_properties(full.outcome_warehouse_traffic_exit PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # ... and under the island sign rule in place of the scenario's "ccw" (issue #20): about 25 minutes
  add_test(NAME full.outcome_warehouse_island COMMAND outcome_tests
    --gtest_filter=*OutcomeBarsScaleSeedsIsland.*)
  set_tests_properties(full.outcome_warehouse_island PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # a real single-node Slurm: array + merge equal a local run byte for byte (issue #6)
  add_test(NAME cluster.slurm_roundtrip
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/slurm_cluster_test.sh $<TARGET_FILE:vpfsim>)
  set_tests_properties(cluster.slurm_roundtrip PROPERTIES LABELS cluster RUN_SERIAL TRUE TIMEOUT 900)
  # 10,000 seeds with flat memory (issue #10); heavy: only in the `full` mode
  add_test(NAME soak.narrow_passage
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/soak_test.sh $<TARGET_FILE:vpfsim>)
  set_tests_properties(soak.narrow_passage PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 3600)
  # broken and extreme scenarios (issue #16): each refused with file:line:col, or one seed run to
  # an outcome within 60 s under ulimit -v 3000000; 80 in the fast suite, 400 in `full`
  # under a sanitizer: no address-space limit (ASan and TSan reserve terabytes of shadow memory)
  # and more time per file, on a smaller sample (the whole family runs in the Release build)
  if(VPF_SANITIZE)
    set(hostile_args 16 0 600)
  else()
    set(hostile_args 80 3000000 60)
  endif()
  add_test(NAME app.hostile_scenarios
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/hostile_scenarios_test.sh $<TARGET_FILE:vpfsim>
      ${PROJECT_SOURCE_DIR} ${hostile_args})
  set_tests_properties(app.hostile_scenarios PROPERTIES LABELS app RUN_SERIAL TRUE TIMEOUT 900)
  add_test(NAME full.hostile_scenarios_400
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/hostile_scenarios_test.sh $<TARGET_FILE:vpfsim>
      ${PROJECT_SOURCE_DIR} 400)
  set_tests_properties(full.hostile_scenarios_400 PROPERTIES LABELS full RUN_SERIAL TRUE
    TIMEOUT 3600)
  # kill -9 at random moments of a 200-seed run, 20 times, then --resume: byte-identical
  add_test(NAME faults.kill_resume_200
    COMMAND app_tests --gtest_filter=VpfsimE2E.RepeatedKillsAtRandomMomentsThenResume)
  set_tests_properties(faults.kill_resume_200 PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 3600
    ENVIRONMENT "VPFSIM_KILL_SEEDS=200;VPFSIM_KILL_ROUNDS=20")
  if(TARGET app_tests)
    add_dependencies(app_tests vpfsim)
    target_include_directories(app_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/vpfsim
      ${PROJECT_SOURCE_DIR}/apps/firmware)
    target_link_libraries(app_tests PRIVATE OpenSSL::Crypto nlohmann_json::nlohmann_json)
    target_compile_definitions(app_tests PRIVATE VPF_APP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/app")
    if(VPF_SANITIZE)
      target_compile_definitions(app_tests PRIVATE VPF_SANITIZED=1)
    endif()
  endif()
endif()

# the Python API (issue #25): pytest under the interpreter the package was built for (Debian's),
# one ctest per file so that they run in parallel; label `python`, in the default suite
if(VPF_PYTHON_BUILT)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t IN LISTS python_tests)
    get_filename_component(name ${t} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 900
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VPFSIM=$<TARGET_FILE:vpfsim>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# every public core header compiles alone, without exceptions or RTTI, for float and double
file(GLOB freestanding CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/freestanding/*.cpp)
if(freestanding)
  add_library(vpf_freestanding OBJECT ${freestanding})
  target_link_libraries(vpf_freestanding PRIVATE vpf::core vpf_warnings)
  target_compile_options(vpf_freestanding PRIVATE -fno-exceptions -fno-rtti -Werror)
  target_compile_definitions(vpf_freestanding PRIVATE EIGEN_NO_MALLOC EIGEN_NO_IO)
endif()

# the no-heap and no-forbidden-facility rules of the firmware contract
add_test(NAME core.forbidden_includes
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/include/vpf
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_forbidden.cmake)
set_tests_properties(core.forbidden_includes PROPERTIES LABELS core)

# a consumer project finds the package and builds against vpf::core without exceptions/RTTI
add_test(NAME package.consumer
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
  ${CMAKE_CURRENT_SOURCE_DIR}/package ${CMAKE_CURRENT_BINARY_DIR}/package
  --build-generator ${CMAKE_GENERATOR}
  --build-options -Dvpf_DIR=${PROJECT_BINARY_DIR} -DCMAKE_BUILD_TYPE=Release
  --test-command consumer)
set_tests_properties(package.consumer PROPERTIES LABELS package)

if(VPF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(VPF_FUZZ)
  add_subdirectory(fuzz)
endif()

# the core links into a real Cortex-M4F image (Debian gcc-arm-none-eabi + newlib libstdc++)
find_program(VPF_ARM_CXX arm-none-eabi-g++)
if(VPF_ARM_CXX)
  add_test(NAME firmware.cortex_m4 COMMAND ${CMAKE_COMMAND} -DCXX=${VPF_ARM_CXX}
    -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/firmware/firmware_main.cpp
    -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DEIGEN=${EIGEN3_INCLUDE_DIR}
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/build.cmake)
else()
  # fail, not skip: the firmware contract is part of what the suite checks
  add_test(NAME firmware.cortex_m4 COMMAND ${CMAKE_COMMAND} -E false)
  message(WARNING "arm-none-eabi-g++ not found: firmware.cortex_m4 will fail (run scripts/setup.sh)")
endif()
set_tests_properties(firmware.cortex_m4 PROPERTIES LABELS firmware)

if(VPF_BUILD_SIM)
  # firmware in the loop (issue #24): narrow_passage seed 0 recorded for the leader and a
  # follower, replayed on the image under QEMU and on the host float build, compared per tick.
  # The tolerance (README, "Firmware in the loop") covers newlib's vs glibc's float libm and
  # the fused multiply-adds of the M4F build.
  find_program(VPF_QEMU_ARM qemu-system-arm)
  foreach(rays 360 64)
    add_test(NAME firmware.replay_${rays} COMMAND ${CMAKE_COMMAND}
      -DVPFSIM=$<TARGET_FILE:vpfsim> -DQEMU=${VPF_QEMU_ARM} -DIMAGE=${VPF_FIRMWARE_ELF}
      -DHOST=$<TARGET_FILE:fw_replay_host> -DCOMPARE=$<TARGET_FILE:fw_compare>
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware_replay/${rays} -DROBOTS=L\;F1
      -DSCENARIO=narrow_passage -DSEED=0 -DSETS=sensor.rays=${rays}
      -DTOL_V=1e-4 -DTOL_OMEGA=1e-4 -DMIN_TICKS=300
      -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/replay.cmake)
    set_tests_properties(firmware.replay_${rays} PROPERTIES LABELS firmware TIMEOUT 900)
  endforeach()
  # the memory mode's map and wavefront on the image (64 x 64 cells), the leader only
  add_test(NAME firmware.replay_memory COMMAND ${CMAKE_COMMAND}
    -DVPFSIM=$<TARGET_FILE:vpfsim> -DQEMU=${VPF_QEMU_ARM} -DIMAGE=${VPF_FIRMWARE_ELF}
    -DHOST=$<TARGET_FILE:fw_replay_host> -DCOMPARE=$<TARGET_FILE:fw_compare>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware_replay/memory -DROBOTS=L
    -DSCENARIO=narrow_passage -DSEED=0 -DCONTROLLER=vpf-memory
    -DTOL_V=1e-4 -DTOL_OMEGA=1e-4 -DMIN_TICKS=150
    -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/replay.cmake)
  set_tests_properties(firmware.replay_memory PROPERTIES LABELS firmware TIMEOUT 900)
  # closed loop: the leader driven by the image, twice (deterministic), beside the host run
  add_test(NAME firmware.closed_loop COMMAND ${CMAKE_COMMAND} -DVPFSIM=$<TARGET_FILE:vpfsim>
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware_closed_loop -DROBOT=L -DSCENARIO=narrow_passage
    -DSEED=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/closed_loop.cmake)
  set_tests_properties(firmware.closed_loop PROPERTIES LABELS firmware TIMEOUT 900)
endif()

# the README's firmware example compiles exactly as printed
add_test(NAME readme.firmware_example COMMAND ${CMAKE_COMMAND}
  -DREADME=${PROJECT_SOURCE_DIR}/README.md -DCXX=${CMAKE_CXX_COMPILER}
  -DINCLUDE=${PROJECT_SOURCE_DIR}/include -DEIGEN=${EIGEN3_INCLUDE_DIR}
  -DOUT=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cmake)
set_tests_properties(readme.firmware_example PROPERTIES LABELS package)
