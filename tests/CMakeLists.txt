# SPDX-License-Identifier: BSD-3-Clause
find_package(Catch2 REQUIRED)
list(APPEND CMAKE_MODULE_PATH "${Catch2_DIR}")  # Catch2 2.x keeps Catch.cmake beside its config
if(EXISTS "${Catch2_DIR}/../../../share/Catch2")
  list(APPEND CMAKE_MODULE_PATH "${Catch2_DIR}/../../../share/Catch2")
endif()
include(Catch)

# Every public header compiles on its own: one translation unit per header (umbrellas aside).
# Off in the sanitizer build of the test command (tests/run.sh): what it checks does not depend
# on the sanitizers, and clang sees every header with warnings as errors there through the
# README's example, which includes <hifes/hifes.hpp>.
find_package(urdfdom QUIET)  # the optional URDF loader: its header and its test
option(HIFES_HEADER_CHECK "Compile every public header alone (self-containment)" ON)
if(HIFES_HEADER_CHECK)
  file(GLOB_RECURSE _hdrs RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/include/hifes/*.hpp)
  set(_tus)
  foreach(h IN LISTS _hdrs)
    if(h STREQUAL "hifes/motion/urdf.hpp" AND NOT urdfdom_FOUND)
      continue()  # optional header: needs urdfdom
    endif()
    # An umbrella (nothing but #include lines, comments and #pragma once) is self-contained when
    # the headers it includes are, and each of those has its own unit here: it is not compiled
    # alone (hifes/hifes.hpp alone took 28 s of the g++ build). The README's example includes it.
    file(STRINGS ${PROJECT_SOURCE_DIR}/include/${h} _lines)
    list(FILTER _lines EXCLUDE REGEX "^[ \t]*(//.*|#pragma once|#include <hifes/[a-z_/]+\\.hpp>)?[ \t]*$")
    if(NOT _lines)
      continue()
    endif()
    string(MAKE_C_IDENTIFIER "${h}" id)
    file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp CONTENT "#include <${h}>\n")
    list(APPEND _tus ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  endforeach()
  add_library(hifes_header_check OBJECT ${_tus})
  target_link_libraries(hifes_header_check PRIVATE hifes::hifes hifes_test_options)
  if(urdfdom_FOUND)
    target_include_directories(hifes_header_check SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  endif()
endif()

# The README's usage example is compiled and run, so the README cannot drift from the API.
file(READ ${PROJECT_SOURCE_DIR}/README.md _readme)
string(REGEX MATCH "<!-- example:begin -->[^`]*```cpp\n(.*)```[^`]*<!-- example:end -->" _ "${_readme}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md has no ```cpp block between <!-- example:begin --> and <!-- example:end -->")
endif()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp CONTENT "${CMAKE_MATCH_1}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md)
add_executable(hifes_readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
target_link_libraries(hifes_readme_example PRIVATE hifes::hifes hifes_test_options)
# Header-only, as the README shows it; the sanitizer build of the test command links the compiled
# mode instead (29 core-seconds less compiling there): the g++ build compiles it header-only, and clang sees
# every header's bodies with warnings as errors in hifes::compiled's unit.
option(HIFES_README_EXAMPLE_COMPILED "Link the README's example to hifes::compiled (tests/run.sh's sanitizer build)" OFF)
if(HIFES_README_EXAMPLE_COMPILED)
  target_link_libraries(hifes_readme_example PRIVATE hifes_compiled)
endif()
add_test(NAME readme_example COMMAND hifes_readme_example)
set_tests_properties(readme_example PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

file(GLOB _test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT TARGET hifes-cli)  # the command-line tests need the program (HIFES_BUILD_EXAMPLES)
  list(FILTER _test_sources EXCLUDE REGEX "test_cli\\.cpp$")
endif()
# The test files whose cases spend their run time in hifes::compiled's code or in the program
# (test_cli), not in templates of their own, are a second program, hifes_tests_light, so that
# HIFES_TESTS_LIGHT_OPTIONS can compile them with less optimisation: the sanitizer build of the
# test command compiles them at -O0, in less than half the time, and they run as fast (measured
# file by file under the sanitizers; the other files ran 2 to 40 times longer at -O0). A program
# of its own, because one link keeps one copy of each inline function: mixed in one program,
# the -O0 copies would serve the optimised code too (the gate cache's tests ran 10 times longer).
set(_light_test_names cli demonstration events extensions goals kinematics knowledge pddl raw_state
                      state_variables timeline_svg track_io)
set(_light_test_sources)
foreach(n IN LISTS _light_test_names)
  if("${CMAKE_CURRENT_SOURCE_DIR}/test_${n}.cpp" IN_LIST _test_sources)  # test_cli needs the program
    list(APPEND _light_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_${n}.cpp)
  endif()
endforeach()
list(REMOVE_ITEM _test_sources ${_light_test_sources})
add_executable(hifes_tests ${_test_sources})
add_executable(hifes_tests_light ${_light_test_sources})
set(HIFES_TESTS_LIGHT_OPTIONS "" CACHE STRING "compile options added to hifes_tests_light's files (tests/run.sh: -O0 under the sanitizers)")
if(HIFES_TESTS_LIGHT_OPTIONS)
  separate_arguments(_light_opts UNIX_COMMAND "${HIFES_TESTS_LIGHT_OPTIONS}")
  target_compile_options(hifes_tests_light PRIVATE ${_light_opts})
endif()
# The test files are compiled in batches (a unity build): what they share, the library's
# templates and inline functions, is compiled once per batch instead of once per file. Names
# private to a test file must differ from those of the other files (a file's anonymous
# namespace is shared by its batch). HIFES_TEST_BATCH=1 compiles them one by one.
# HIFES_TEST_BATCH is the most files in a batch; a program's files are spread evenly over its batches.
set(HIFES_TEST_BATCH 8 CACHE STRING "most test files per translation unit of the test programs (1: no unity build)")
# The tests link the compiled mode where it is built: observe(), reproduce() and solve_ik() for
# double are compiled once for the batches. The consumer projects are compiled header-only, and
# so are the README's example and the examples unless HIFES_README_EXAMPLE_COMPILED and
# HIFES_EXAMPLES_COMPILED.
foreach(tgt hifes_tests hifes_tests_light)
  if(HIFES_TEST_BATCH GREATER 1)
    get_target_property(_files ${tgt} SOURCES)
    list(LENGTH _files _n)
    math(EXPR _batches "(${_n} + ${HIFES_TEST_BATCH} - 1) / ${HIFES_TEST_BATCH}")
    math(EXPR _size "(${_n} + ${_batches} - 1) / ${_batches}")
    set_target_properties(${tgt} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${_size})
  endif()
  target_link_libraries(${tgt} PRIVATE hifes::hifes $<TARGET_NAME_IF_EXISTS:hifes_compiled> hifes_test_options
                                       Catch2::Catch2WithMain)
  target_compile_definitions(${tgt} PRIVATE
    HIFES_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HIFES_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  if(TARGET hifes-cli)
    target_compile_definitions(${tgt} PRIVATE HIFES_CLI="$<TARGET_FILE:hifes-cli>")
    add_dependencies(${tgt} hifes-cli)
  endif()
  # --warn NoTests: a test whose name ctest mangles (a ";" splits it) fails instead of running nothing.
  catch_discover_tests(${tgt} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} EXTRA_ARGS --warn NoTests)
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
if(TARGET hifes-cli)
  # Every command on hostile inputs: the documented exit status, a located message, no signal
  # (tests/hostile/run.sh; with --measure, by hand, also time and memory: docs/reliability.md).
  add_test(NAME hostile_inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run.sh $<TARGET_FILE:hifes-cli>)
endif()

# The compiled mode gives what header-only gives, on the shipped tracks. Off in the sanitizer
# build of the test command (tests/run.sh): the g++ build compares the two modes, and the
# header-only program alone takes a minute to compile under clang with the sanitizers.
option(HIFES_MODE_CHECK "Compare the compiled mode's output with header-only's (compiled_mode_same_output_as_header_only)" ON)
if(TARGET hifes_compiled AND HIFES_MODE_CHECK)
  foreach(mode header_only compiled)
    add_executable(hifes_mode_${mode} mode_check.cpp)
    target_link_libraries(hifes_mode_${mode} PRIVATE hifes::hifes hifes_test_options)
  endforeach()
  target_link_libraries(hifes_mode_compiled PRIVATE hifes_compiled)
  file(GLOB _shipped_tracks ${PROJECT_SOURCE_DIR}/examples/data/t*.csv)
  # The compiled mode's units compile no body of a long non-template function
  # (detail/extern_template.hpp): one unit as two objects, -O0 so header-only emits what it calls.
  foreach(mode header_only compiled)
    add_library(hifes_decl_${mode} OBJECT declarations_check.cpp)
    target_link_libraries(hifes_decl_${mode} PRIVATE hifes::hifes hifes_test_options)
    target_compile_options(hifes_decl_${mode} PRIVATE -O0)
  endforeach()
  target_compile_definitions(hifes_decl_compiled PRIVATE HIFES_EXTERN_TEMPLATES)
  add_test(NAME compiled_mode_declares_bodies_only
           COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DHEADER_ONLY=$<TARGET_OBJECTS:hifes_decl_header_only>"
                   "-DCOMPILED=$<TARGET_OBJECTS:hifes_decl_compiled>"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/declarations_check.cmake)
  add_test(NAME compiled_mode_same_output_as_header_only
           COMMAND ${CMAKE_COMMAND} -DHEADER_ONLY=$<TARGET_FILE:hifes_mode_header_only>
                   -DCOMPILED=$<TARGET_FILE:hifes_mode_compiled> "-DTRACKS=${_shipped_tracks}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/mode_check.cmake)
endif()

# The three ways to consume hifes, each a small project built by ctest.
set(_stage ${CMAKE_CURRENT_BINARY_DIR}/stage)
add_test(NAME package_install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_stage})
set_tests_properties(package_install PROPERTIES FIXTURES_SETUP hifes_stage)
set(_common_opts -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release)
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/cmake/find_package
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package --build-generator ${CMAKE_GENERATOR}
          --build-options ${_common_opts} -DCMAKE_PREFIX_PATH=${_stage}
          --test-command consumer ${PROJECT_SOURCE_DIR}/examples/data/t4.csv)
set_tests_properties(consumer_find_package PROPERTIES FIXTURES_REQUIRED hifes_stage)
add_test(NAME consumer_find_package_refuses_other_minor
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/cmake/find_package
          -B ${CMAKE_CURRENT_BINARY_DIR}/consumer_wrong_version -DCMAKE_PREFIX_PATH=${_stage}
          -DHIFES_WANTED_VERSION=${PROJECT_VERSION_MAJOR}.99)
set_tests_properties(consumer_find_package_refuses_other_minor PROPERTIES
  FIXTURES_REQUIRED hifes_stage WILL_FAIL TRUE)
add_test(NAME consumer_colcon_style_install_and_pkg_config
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/colcon -DGEN=${CMAKE_GENERATOR}
          -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/colcon.cmake)
foreach(mode add_subdirectory fetch_content)
  add_test(NAME consumer_${mode}
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/cmake/${mode}
            ${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode} --build-generator ${CMAKE_GENERATOR}
            --build-options ${_common_opts} -DHIFES_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            --test-command consumer ${PROJECT_SOURCE_DIR}/examples/data/t4.csv)
endforeach()

# Optional: FK against KDL, where Debian's liborocos-kdl-dev is installed.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(hifes_kdl_tests kdl/test_kdl_fk.cpp)
  target_include_directories(hifes_kdl_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(hifes_kdl_tests PRIVATE hifes::hifes hifes_test_options Catch2::Catch2WithMain ${orocos_kdl_LIBRARIES})
  catch_discover_tests(hifes_kdl_tests EXTRA_ARGS --warn NoTests)
else()
  message(STATUS "hifes: orocos_kdl not found, the FK test against KDL is skipped")
endif()

# Optional: the URDF loader, where Debian's liburdfdom-dev is installed.
set(HIFES_AERO_URDF "${PROJECT_SOURCE_DIR}/../shared/data/aero/aero.urdf" CACHE FILEPATH "aero.urdf for the URDF test")
if(urdfdom_FOUND AND EXISTS "${HIFES_AERO_URDF}")
  add_executable(hifes_urdf_tests urdf/test_urdf.cpp)
  target_include_directories(hifes_urdf_tests SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(hifes_urdf_tests PRIVATE hifes::hifes hifes_test_options Catch2::Catch2WithMain ${urdfdom_LIBRARIES})
  target_compile_definitions(hifes_urdf_tests PRIVATE HIFES_AERO_URDF="${HIFES_AERO_URDF}")
  catch_discover_tests(hifes_urdf_tests EXTRA_ARGS --warn NoTests)
else()
  message(STATUS "hifes: urdfdom or aero.urdf not found, the URDF test is skipped")
endif()

# The API reference builds with no Doxygen warning (docs/Doxyfile.in sets WARN_AS_ERROR).
if(HIFES_DOXYFILE)
  add_test(NAME doxygen_api_reference_without_warnings COMMAND ${HIFES_DOXYGEN} ${HIFES_DOXYFILE}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/docs)
else()
  message(STATUS "hifes: doxygen not found, the API reference check is skipped")
endif()

# Fuzz targets: their seed corpus and regressions replay in every build; libFuzzer on request.
add_subdirectory(fuzz)
