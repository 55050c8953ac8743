# SPDX-License-Identifier: BSD-3-Clause
# ctest compiled_mode_declares_bodies_only: NM, HEADER_ONLY and COMPILED (the two objects of
# tests/declarations_check.cpp). Header-only, the unit defines the functions it calls; in the
# compiled mode (detail/extern_template.hpp) it defines none of them, nor the detail classes
# their bodies use, and only refers to them (hifes::compiled defines them).
set(_called "hifes::plan::ground\\(" "hifes::sim::read_script\\(")
set(_bodies ${_called} "hifes::plan::detail::Grounder::" "hifes::sim::detail::ScriptReader::")
foreach(mode HEADER_ONLY COMPILED)
  execute_process(COMMAND ${NM} -C ${${mode}} OUTPUT_VARIABLE _syms RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${${mode}}")
  endif()
  set(_${mode} "${_syms}")
endforeach()
foreach(f IN LISTS _called)
  if(NOT _HEADER_ONLY MATCHES " [TW] ${f}")
    message(FATAL_ERROR "header-only: the unit does not define ${f}")
  endif()
  if(NOT _COMPILED MATCHES " U ${f}")
    message(FATAL_ERROR "compiled mode: the unit does not refer to ${f}")
  endif()
endforeach()
foreach(f IN LISTS _bodies)
  if(_COMPILED MATCHES " [TWt] ${f}")
    message(FATAL_ERROR "compiled mode: the unit defines ${f} (its body should be hifes::compiled's alone)")
  endif()
endforeach()
message(STATUS "compiled mode: the calls are declarations only; header-only: inline definitions")
