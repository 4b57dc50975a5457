# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
#
# The Python package vpf (issue #25): the pure-Python half (python/vpf/*.py) and the compiled
# module vpf._vpf (pybind11), assembled in <build>/python/vpf so that PYTHONPATH=<build>/python
# imports it; `cmake --install` puts the same package in VPF_PYTHON_INSTALL_DIR.

# NO_EXTRAS: no link-time optimisation (a slow serial LTO link, and lto-wrapper warnings)
pybind11_add_module(vpf_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(vpf_python PROPERTIES OUTPUT_NAME _vpf
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/vpf)
# the stepped Simulation is the sim library's private class (src/run/mission.hpp)
target_include_directories(vpf_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vpf_python PRIVATE vpf::sim vpf_warnings)

file(GLOB VPF_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vpf/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/vpf/py.typed)
set(VPF_PY_COPIES)
foreach(f IN LISTS VPF_PY_FILES)
  get_filename_component(name ${f} NAME)
  set(out ${PROJECT_BINARY_DIR}/python/vpf/${name})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${out} DEPENDS ${f}
    VERBATIM)
  list(APPEND VPF_PY_COPIES ${out})
endforeach()
add_custom_target(vpf_python_files ALL DEPENDS ${VPF_PY_COPIES})
add_dependencies(vpf_python vpf_python_files)

# type stubs of the whole package (mypy's stubgen, Debian python3-mypy), when it is there
# (Debian's mypy is compiled with mypyc: `python3 -m mypy.stubgen` does not run, its main() does)
# (one expression: a ';' would split the CMake argument)
set(VPF_STUBGEN_MAIN "__import__('mypy.stubgen').stubgen.main(__import__('sys').argv[1:])")
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mypy.stubgen"
  RESULT_VARIABLE VPF_NO_STUBGEN OUTPUT_QUIET ERROR_QUIET)
if(VPF_NO_STUBGEN EQUAL 0)
  set(stub ${PROJECT_BINARY_DIR}/python/vpf/_vpf.pyi)
  add_custom_command(OUTPUT ${stub}
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
      ${Python3_EXECUTABLE} -c ${VPF_STUBGEN_MAIN} -q -m vpf._vpf -o ${PROJECT_BINARY_DIR}/python
    DEPENDS vpf_python ${VPF_PY_COPIES}
    COMMENT "vpf: type stubs of vpf._vpf (stubgen)" VERBATIM)
  add_custom_target(vpf_python_stubs ALL DEPENDS ${stub})
else()
  message(STATUS "vpf: stubgen (python3-mypy) not found: no vpf/_vpf.pyi")
endif()

# Debian's python3 reads /usr/local/lib/python3.X/dist-packages (its own /usr/lib/python3/
# dist-packages belongs to dpkg): relative to the install prefix, so that the default prefix lands
# there and --prefix /opt/vpf puts it under /opt/vpf/lib/...; another interpreter (a venv): its
# own site-packages
set(vpf_site "${Python3_SITEARCH}")
if(vpf_site MATCHES "^/usr/(local/)?lib/python3")
  set(vpf_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(VPF_PYTHON_INSTALL_DIR "${vpf_site}" CACHE PATH
  "Where `cmake --install` puts the Python package vpf (relative: to the install prefix)")
if(VPF_INSTALL)
  install(TARGETS vpf_python LIBRARY DESTINATION ${VPF_PYTHON_INSTALL_DIR}/vpf)
  install(DIRECTORY ${PROJECT_BINARY_DIR}/python/vpf/ DESTINATION ${VPF_PYTHON_INSTALL_DIR}/vpf
    FILES_MATCHING PATTERN "*.py" PATTERN "*.pyi" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)
  # the built-in scenarios beside the package (vpf/__init__.py adds them to VPF_SCENARIO_PATH)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/scenarios/ DESTINATION ${VPF_PYTHON_INSTALL_DIR}/vpf/scenarios)
endif()
