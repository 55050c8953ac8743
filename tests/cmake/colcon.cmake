# SPDX-License-Identifier: BSD-3-Clause
# What colcon's cmake build type does with hifes: configure from a clean tree with an install
# prefix, build, install; then a consumer builds against the prefix, and pkg-config finds hifes.
# Run as: cmake -DSRC=... -DWORK=... -DGEN=... -DCXX=... -P colcon.cmake
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/install)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(LAST_OUT "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} -S ${SRC} -B ${WORK}/build/hifes -G ${GEN} -DCMAKE_CXX_COMPILER=${CXX}
    -DCMAKE_INSTALL_PREFIX=${prefix} -DHIFES_BUILD_TESTS=OFF -DHIFES_BUILD_EXAMPLES=OFF -DHIFES_INSTALL=ON)
run(${CMAKE_COMMAND} --build ${WORK}/build/hifes)
run(${CMAKE_COMMAND} --build ${WORK}/build/hifes --target install)
foreach(f include/hifes/hifes.hpp share/cmake/hifes/hifesConfig.cmake share/cmake/hifes/hifesConfigVersion.cmake share/pkgconfig/hifes.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SRC}/tests/cmake/find_package -B ${WORK}/build/consumer -G ${GEN} -DCMAKE_CXX_COMPILER=${CXX}
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK}/build/consumer)
run(${WORK}/build/consumer/consumer ${SRC}/examples/data/t4.csv)
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${prefix}/share/pkgconfig)
run(${PKG_CONFIG} --cflags hifes)
if(NOT LAST_OUT MATCHES "-I${prefix}/share/pkgconfig/../../include" AND NOT LAST_OUT MATCHES "-I${prefix}/include")
  message(FATAL_ERROR "pkg-config --cflags hifes gave '${LAST_OUT}'")
endif()
# A plain Makefile-style build with the pkg-config flags.
string(STRIP "${LAST_OUT}" cflags)
separate_arguments(cflags UNIX_COMMAND "${cflags}")
run(${CXX} ${cflags} ${SRC}/tests/cmake/consumer.cpp -o ${WORK}/pkgconfig_consumer)
run(${WORK}/pkgconfig_consumer ${SRC}/examples/data/t4.csv)
message(STATUS "colcon-style install, find_package and pkg-config: ok")
