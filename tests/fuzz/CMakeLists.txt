# SPDX-License-Identifier: BSD-3-Clause
# Fuzz targets for the track reader, the PDDL reader, the command-line parsing, the
# frame-directory readers (images, camera, objects, frames), the generator's script reader, and
# the planner with the plan reader and the fk/ik line reader.
# - Always (with the tests): each target replays its seed corpus and regressions (ctest).
# - With clang and HIFES_BUILD_FUZZERS=ON: libFuzzer binaries hifes_fuzz_<name> as well, from
#   the same objects compiled with the fuzzer's coverage (-fsanitize=fuzzer-no-link; with
#   HIFES_SANITIZE the address and undefined-behaviour sanitizers too, as tests/run.sh builds
#   them); tests/fuzz/run.sh runs each for a bounded time.
option(HIFES_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
if(HIFES_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HIFES_BUILD_FUZZERS needs clang (libFuzzer); CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}")
endif()
add_library(hifes_fuzz_options INTERFACE)
if(HIFES_BUILD_FUZZERS)
  target_compile_options(hifes_fuzz_options INTERFACE -fsanitize=fuzzer-no-link)
  if(NOT HIFES_SANITIZE)
    target_compile_options(hifes_fuzz_options INTERFACE -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=all)
    target_link_options(hifes_fuzz_options INTERFACE -fsanitize=address,undefined)
  endif()
  if(TARGET hifes_cli_core)  # the program's commands are fuzzed through its own objects
    target_link_libraries(hifes_cli_core PUBLIC hifes_fuzz_options)
  endif()
  if(TARGET hifes_compiled)  # and the compiled mode they link, with the fuzzer's coverage
    target_link_libraries(hifes_compiled PRIVATE hifes_fuzz_options)
  endif()
endif()

set(_fuzz_targets track pddl cli frames script plan)
foreach(t IN LISTS _fuzz_targets)
  add_library(hifes_fuzz_obj_${t} OBJECT fuzz_${t}.cpp)
  target_link_libraries(hifes_fuzz_obj_${t} PUBLIC hifes::hifes $<TARGET_NAME_IF_EXISTS:hifes_compiled>
                                                   hifes_test_options hifes_fuzz_options)
  set(_objs hifes_fuzz_obj_${t})
  if(t STREQUAL "cli")  # the program's commands: the objects the program is built from, if built
    if(TARGET hifes_cli_core)
      target_link_libraries(hifes_fuzz_obj_cli PUBLIC hifes_cli_core)
      list(APPEND _objs hifes_cli_core)  # object files reach only direct dependents
    else()
      file(GLOB _cli_sources ${PROJECT_SOURCE_DIR}/examples/cli/*.cpp)
      target_sources(hifes_fuzz_obj_cli PRIVATE ${PROJECT_SOURCE_DIR}/examples/hifes_cli.cpp ${_cli_sources})
      target_include_directories(hifes_fuzz_obj_cli PUBLIC ${PROJECT_SOURCE_DIR}/examples)
    endif()
  endif()
  add_executable(hifes_fuzz_replay_${t} replay_main.cpp)
  target_link_libraries(hifes_fuzz_replay_${t} PRIVATE ${_objs})
  add_test(NAME fuzz_replay_${t}
           COMMAND hifes_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(HIFES_BUILD_FUZZERS)
    add_executable(hifes_fuzz_${t})
    target_link_libraries(hifes_fuzz_${t} PRIVATE ${_objs})
    target_link_options(hifes_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
