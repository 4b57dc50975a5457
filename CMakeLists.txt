# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(vpf VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Velocity-potential-field control of self-organizing robot formations")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VPF_BUILD_SIM "Build the simulator library and vpfsim" ${PROJECT_IS_TOP_LEVEL})
option(VPF_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(VPF_BUILD_BENCH "Build the benchmarks (registered in ctest, label bench)" ${PROJECT_IS_TOP_LEVEL})
option(VPF_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(VPF_WERROR "Treat warnings as errors (CI)" OFF)
set(VPF_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")
option(VPF_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
option(VPF_BUILD_PYTHON
  "Build the Python package vpf (pybind11; skipped with a message when pybind11 is not found)"
  ${PROJECT_IS_TOP_LEVEL})

if(VPF_SANITIZE)
  add_compile_options(-fsanitize=${VPF_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VPF_SANITIZE})
endif()
if(VPF_FUZZ)
  # coverage instrumentation everywhere; the fuzz mains link -fsanitize=fuzzer themselves
  add_compile_options(-fsanitize=fuzzer-no-link)
  # toml++ asserts on some malformed keys in header-only debug builds (dependencies.md §4.4);
  # Debian's toml++ is a compiled library built with NDEBUG, so only our own TUs matter
  add_compile_options("-DTOML_ASSERT(e)=((void)0)")
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# warnings for our own targets only (dependencies are consumed as SYSTEM imported targets)
add_library(vpf_warnings INTERFACE)
target_compile_options(vpf_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  # golden outputs must not depend on whether the compiler fuses multiply-adds
  -ffp-contract=off
  $<$<BOOL:${VPF_WERROR}>:-Werror>)

# ---- vpf::core: header-only, Eigen only ---------------------------------------------------------
add_library(vpf_core INTERFACE)
add_library(vpf::core ALIAS vpf_core)
set_target_properties(vpf_core PROPERTIES EXPORT_NAME core)
target_compile_features(vpf_core INTERFACE cxx_std_17)
target_include_directories(vpf_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vpf_core INTERFACE Eigen3::Eigen)

# ---- vpf::sim and vpfsim ------------------------------------------------------------------------
if(VPF_BUILD_SIM)
  find_package(box2d 2.4 REQUIRED CONFIG)
  find_package(fcl 0.7 REQUIRED CONFIG)
  find_package(tomlplusplus 3 REQUIRED)
  find_package(CLI11 2 REQUIRED CONFIG)
  find_package(Threads REQUIRED)
  find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
  find_package(nlohmann_json 3.11 REQUIRED CONFIG)
  find_package(PNG REQUIRED)      # floor-plan images (issue #22)
  find_package(LibXml2 REQUIRED)  # SVG floor plans (issue #22)
  # compressed trajectories, vpfsim --compress zstd (issue #21): Debian's libzstd-dev
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ZSTD IMPORTED_TARGET libzstd)
  if(NOT ZSTD_FOUND)
    message(FATAL_ERROR "vpf: libzstd not found by pkg-config (compressed trajectories, "
      "vpfsim --compress zstd); Debian: apt-get install libzstd-dev (scripts/setup.sh)")
  endif()

  # src/<role>/*.cpp: world/, scenario/, run/, render/, io/, common/ (README.md, Layout)
  file(GLOB_RECURSE VPF_SIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
  add_library(vpf_sim STATIC ${VPF_SIM_SOURCES})
  add_library(vpf::sim ALIAS vpf_sim)
  set_target_properties(vpf_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON)
  target_include_directories(vpf_sim PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(vpf_sim PRIVATE
    VPF_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/data/scenarios"
    VPF_VERSION_STRING="${PROJECT_VERSION}")
  target_link_libraries(vpf_sim PUBLIC vpf::core
    PRIVATE box2d::box2d fcl ccd tomlplusplus::tomlplusplus Threads::Threads
    PNG::PNG LibXml2::LibXml2 OpenSSL::Crypto PkgConfig::ZSTD
    $<BUILD_INTERFACE:vpf_warnings>)

  file(GLOB VPFSIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/vpfsim/*.cpp)
  add_executable(vpfsim ${VPFSIM_SOURCES})
  # the app sees the simulator only through its public headers (include/vpf/sim/)
  target_include_directories(vpfsim PRIVATE ${PROJECT_SOURCE_DIR}/apps/vpfsim)
  target_compile_definitions(vpfsim PRIVATE VPF_VERSION_STRING="${PROJECT_VERSION}")
  target_link_libraries(vpfsim PRIVATE vpf::sim CLI11::CLI11 OpenSSL::Crypto nlohmann_json::nlohmann_json
    vpf_warnings)
  # the commit the binary is built from, refreshed at every build (manifest.json `binary`)
  add_custom_target(vpf_git_commit
    COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
      -DOUT=${PROJECT_BINARY_DIR}/generated/vpf_git_commit.hpp -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
    BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/vpf_git_commit.hpp
    COMMENT "vpfsim: git commit of the sources" VERBATIM)
  add_dependencies(vpfsim vpf_git_commit)
  target_include_directories(vpfsim PRIVATE ${PROJECT_BINARY_DIR}/generated)
  # firmware in the loop (issue #24): the record format and the image vpfsim --firmware runs
  add_subdirectory(apps/firmware)
  target_include_directories(vpfsim PRIVATE ${PROJECT_SOURCE_DIR}/apps/firmware)
  if(VPF_FIRMWARE_ELF)
    target_compile_definitions(vpfsim PRIVATE VPF_FIRMWARE_IMAGE="${VPF_FIRMWARE_ELF}")
  endif()
endif()

# ---- the Python package vpf (issue #25) ---------------------------------------------------------
set(VPF_PYTHON_BUILT OFF)
if(VPF_BUILD_PYTHON AND (VPF_SANITIZE OR VPF_FUZZ))
  # an instrumented module does not load into an uninstrumented interpreter
  message(STATUS "vpf: Python package skipped in a sanitizer/fuzzer build")
elseif(VPF_BUILD_SIM AND VPF_BUILD_PYTHON)
  # Debian's interpreter: python3-numpy, -pandas, -pybind11, -pytest install for it (a pyenv or
  # venv python3 earlier on PATH would not see them); -DPython3_EXECUTABLE=... chooses another
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the vpf package is built for")
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
    set(VPF_PYTHON_BUILT ON)
  else()
    message(STATUS "vpf: Python package skipped (needs python3-dev and pybind11-dev)")
  endif()
endif()

# ---- tests and benchmarks -----------------------------------------------------------------------
if(VPF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install and package ------------------------------------------------------------------------
if(VPF_INSTALL)
  install(DIRECTORY include/vpf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    PATTERN "sim" EXCLUDE)
  install(TARGETS vpf_core EXPORT vpfTargets)
  if(VPF_BUILD_SIM)
    install(TARGETS vpfsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY data/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/vpf)
  endif()
  set(VPF_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/vpf)
  install(EXPORT vpfTargets NAMESPACE vpf:: DESTINATION ${VPF_CMAKE_DIR})
  configure_package_config_file(cmake/vpfConfig.cmake.in
    ${PROJECT_BINARY_DIR}/vpfConfig.cmake INSTALL_DESTINATION ${VPF_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/vpfConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/vpfConfig.cmake ${PROJECT_BINARY_DIR}/vpfConfigVersion.cmake
    DESTINATION ${VPF_CMAKE_DIR})
  # build-tree package, so that tests can consume it without installing
  export(EXPORT vpfTargets NAMESPACE vpf:: FILE ${PROJECT_BINARY_DIR}/vpfTargets.cmake)
endif()
