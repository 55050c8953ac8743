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
# Released frames (an Observer with release_history) are never read again: with this, a read of
# one aborts instead of reading freed memory (detail::FrameVector). On for the tests and examples.
option(HIFES_CHECK_FRAMES "Abort on a read of a released frame in tests and examples" ON)
if(HIFES_CHECK_FRAMES)
  target_compile_definitions(hifes_test_options INTERFACE HIFES_CHECK_FRAMES)
endif()
