# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16...3.28)

# The version lives in include/hifes/version.hpp, so the code and the package never disagree.
file(READ "${CMAKE_CURRENT_LIST_DIR}/include/hifes/version.hpp" _hifes_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define HIFES_VERSION_${_part} ([0-9]+)" _ "${_hifes_version_hpp}")
  set(_hifes_${_part} "${CMAKE_MATCH_1}")
endforeach()
project(hifes VERSION ${_hifes_MAJOR}.${_hifes_MINOR}.${_hifes_PATCH} LANGUAGES CXX
        DESCRIPTION "Learning from demonstration when the watched objects disappear (Hi-Fes)")

if(NOT DEFINED PROJECT_IS_TOP_LEVEL)  # CMake < 3.21
  string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" PROJECT_IS_TOP_LEVEL)
endif()
option(HIFES_BUILD_TESTS "Build the hifes tests" ${PROJECT_IS_TOP_LEVEL})
option(HIFES_BUILD_EXAMPLES "Build the hifes examples and the hifes command-line program" ${PROJECT_IS_TOP_LEVEL})
option(HIFES_INSTALL "Generate the hifes install rules" ${PROJECT_IS_TOP_LEVEL})
option(HIFES_BUILD_BENCHMARKS "Build the Google Benchmark programs under tests/bench" OFF)
option(HIFES_BUILD_DOCS "Build the Doxygen API reference with the default target" OFF)

include(GNUInstallDirs)
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
endif()

add_library(hifes INTERFACE)
add_library(hifes::hifes ALIAS hifes)
target_compile_features(hifes INTERFACE cxx_std_17)
target_include_directories(hifes INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hifes INTERFACE Eigen3::Eigen)

if(HIFES_INSTALL)
  include(CMakePackageConfigHelpers)
  set(HIFES_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/hifes)
  install(TARGETS hifes EXPORT hifesTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT hifesTargets NAMESPACE hifes:: DESTINATION ${HIFES_CMAKE_DIR})
  configure_package_config_file(cmake/hifesConfig.cmake.in ${PROJECT_BINARY_DIR}/hifesConfig.cmake
                                INSTALL_DESTINATION ${HIFES_CMAKE_DIR})
  # 0.x: a minor version may break the API, so only the same minor version is compatible.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/hifesConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/hifesConfig.cmake ${PROJECT_BINARY_DIR}/hifesConfigVersion.cmake
          DESTINATION ${HIFES_CMAKE_DIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hifes)
  # pkg-config, next to the CMake package; relocatable (prefix from the .pc file's own place).
  configure_file(cmake/hifes.pc.in ${PROJECT_BINARY_DIR}/hifes.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/hifes.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
endif()

if(HIFES_BUILD_TESTS OR HIFES_BUILD_EXAMPLES)
  include(cmake/hifes_dev_options.cmake)
endif()
if(HIFES_BUILD_TESTS)
  include(CTest)
endif()
if(HIFES_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(HIFES_BUILD_DOCS OR (HIFES_BUILD_TESTS AND PROJECT_IS_TOP_LEVEL))
  add_subdirectory(docs)  # the hifes_docs target; the tests check it builds without warnings
endif()
if(HIFES_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(tests)
endif()

if(HIFES_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
