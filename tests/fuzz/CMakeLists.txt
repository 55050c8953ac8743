# SPDX-License-Identifier: BSD-3-Clause
# Fuzz targets for the track reader, the PDDL reader, the command-line parsing, the
# frame-directory readers (images, camera, objects, frames), the generator's script reader, and
# the planner with the plan reader and the fk/ik line reader.
# - Always (with the tests): each target replays its seed corpus and regressions (ctest).
# - With clang and HIFES_BUILD_FUZZERS=ON: libFuzzer binaries hifes_fuzz_<name>
#   (-fsanitize=fuzzer,address,undefined); tests/fuzz/run.sh runs each for a bounded time.
set(_fuzz_targets track pddl cli frames script plan)
foreach(t IN LISTS _fuzz_targets)
  add_executable(hifes_fuzz_replay_${t} fuzz_${t}.cpp replay_main.cpp)
  target_link_libraries(hifes_fuzz_replay_${t} PRIVATE hifes::hifes hifes_test_options)
  if(t STREQUAL "cli")  # the program's commands: the objects the program is built from, if built
    if(TARGET hifes_cli_core)
      target_link_libraries(hifes_fuzz_replay_cli PRIVATE hifes_cli_core)
    else()
      target_sources(hifes_fuzz_replay_cli PRIVATE ${PROJECT_SOURCE_DIR}/examples/hifes_cli.cpp)
      target_include_directories(hifes_fuzz_replay_cli PRIVATE ${PROJECT_SOURCE_DIR}/examples)
    endif()
  endif()
  add_test(NAME fuzz_replay_${t}
           COMMAND hifes_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

option(HIFES_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
if(HIFES_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HIFES_BUILD_FUZZERS needs clang (libFuzzer); CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  foreach(t IN LISTS _fuzz_targets)
    add_executable(hifes_fuzz_${t} fuzz_${t}.cpp)
    if(t STREQUAL "cli")  # compiled with the fuzzer's instrumentation too
      target_sources(hifes_fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/examples/hifes_cli.cpp)
      target_include_directories(hifes_fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/examples)
    endif()
    target_link_libraries(hifes_fuzz_${t} PRIVATE hifes::hifes)
    target_compile_options(hifes_fuzz_${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_link_options(hifes_fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()
