# SPDX-License-Identifier: BSD-3-Clause
# The compiled mode gives what header-only gives: runs the two builds of tests/mode_check.cpp on
# each track and compares their outputs byte for byte.
# Run as: cmake -DHEADER_ONLY=... -DCOMPILED=... -DTRACKS="a.csv;b.csv" -P mode_check.cmake
foreach(track IN LISTS TRACKS)
  foreach(mode HEADER_ONLY COMPILED)
    execute_process(COMMAND ${${mode}} ${track} RESULT_VARIABLE rc OUTPUT_VARIABLE out_${mode} ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${${mode}} ${track} failed (${rc}): ${err}")
    endif()
  endforeach()
  string(LENGTH "${out_COMPILED}" n)
  if(n LESS 1000)
    message(FATAL_ERROR "${track}: expected the observation and the motion as JSON, got ${n} bytes")
  endif()
  if(NOT out_HEADER_ONLY STREQUAL out_COMPILED)
    message(FATAL_ERROR "${track}: the compiled mode writes other output than header-only")
  endif()
  message(STATUS "${track}: the same ${n} bytes in both modes")
endforeach()
