# SPDX-License-Identifier: BSD-3-Clause
# Strict warnings and sanitizers for hifes's own tests and examples, never for hifes::hifes.
option(HIFES_SANITIZE "Build tests and examples with address and undefined-behaviour sanitizers" OFF)
option(HIFES_WERROR "Treat warnings in tests and examples as errors" ON)
add_library(hifes_test_options INTERFACE)
target_compile_options(hifes_test_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion>)
if(HIFES_WERROR)
  target_compile_options(hifes_test_options INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Werror>)
endif()
if(HIFES_SANITIZE)
  target_compile_options(hifes_test_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(hifes_test_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
