# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# tests/bench/<unit>_bench.cpp -> <unit>_bench, registered as ctest bench.<unit> (label bench)
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src IN LISTS benches)
  get_filename_component(name ${src} NAME_WE)
  # benchmarks of the simulator need it; a core-only build keeps the core ones
  file(READ ${src} text)
  if(NOT TARGET vpf_sim AND text MATCHES "#include (\"|<vpf/sim/)")
    string(REGEX MATCH "#include \"[^\"]*test_world" core_helper "${text}")
    if(NOT core_helper OR text MATCHES "<vpf/sim/")
      continue()
    endif()
  endif()
  string(REGEX REPLACE "_bench$" "" unit ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vpf::core benchmark::benchmark vpf_warnings)
  if(TARGET vpf_sim)
    target_link_libraries(${name} PRIVATE vpf::sim box2d::box2d fcl ccd)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(${name} PRIVATE VPFSIM_EXE="$<TARGET_FILE:vpfsim>")
    add_dependencies(${name} vpfsim)
  endif()
  add_test(NAME bench.${unit} COMMAND ${name} --benchmark_min_time=0.05
    --benchmark_out=${PROJECT_BINARY_DIR}/bench/${unit}.json --benchmark_out_format=json)
  set_tests_properties(bench.${unit} PROPERTIES LABELS bench RUN_SERIAL TRUE)
endforeach()

# the overhead of the Python step API (issue #25): a Python loop of sim.step with vpf's own
# commands against vpfsim on the same seeds of narrow_passage, reported as a ratio (goal <= 2)
if(VPF_PYTHON_BUILT)
  add_test(NAME bench.python_overhead
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_overhead.py
      --vpfsim $<TARGET_FILE:vpfsim> --out ${PROJECT_BINARY_DIR}/bench/python_overhead.json)
  set_tests_properties(bench.python_overhead PROPERTIES LABELS bench RUN_SERIAL TRUE TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endif()
