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
  endif()
  add_test(NAME bench.${unit} COMMAND ${name} --benchmark_min_time=0.05
    --benchmark_out=${PROJECT_BINARY_DIR}/bench/${unit}.json --benchmark_out_format=json)
  set_tests_properties(bench.${unit} PROPERTIES LABELS bench RUN_SERIAL TRUE)
endforeach()
