# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (clang only, VPF_FUZZ=ON). Each <name>_fuzz.cpp becomes <name>_fuzz and a
# ctest fuzz.<name> (label fuzz) that runs it for VPF_FUZZ_SECONDS on tests/fuzz/corpus/<name>,
# plus fuzz.<name>.regressions that replays tests/fuzz/regressions/<name>/ (past findings).
set(VPF_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzz target runs in ctest")
file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src IN LISTS targets)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" unit ${name})
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE vpf::core)
  if(TARGET vpf_sim)
    target_link_libraries(${name} PRIVATE vpf::sim tomlplusplus::tomlplusplus
      nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/apps/vpfsim)
  endif()
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${unit})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${unit})
  add_test(NAME fuzz.${unit} COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
    $<TARGET_FILE:${name}> -max_total_time=${VPF_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
    -print_final_stats=1 ${work} ${corpus})
  set_tests_properties(fuzz.${unit} PROPERTIES LABELS fuzz RUN_SERIAL TRUE
    FIXTURES_REQUIRED fuzz.${unit}.dir)
  add_test(NAME fuzz.${unit}.mkdir COMMAND ${CMAKE_COMMAND} -E make_directory ${work})
  set_tests_properties(fuzz.${unit}.mkdir PROPERTIES FIXTURES_SETUP fuzz.${unit}.dir LABELS fuzz)
  set(reg ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${unit})
  if(EXISTS ${reg})
    add_test(NAME fuzz.${unit}.regressions COMMAND $<TARGET_FILE:${name}> -runs=0 ${reg})
    set_tests_properties(fuzz.${unit}.regressions PROPERTIES LABELS "fuzz;unit")
  endif()
endforeach()
