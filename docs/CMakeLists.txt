# SPDX-License-Identifier: BSD-3-Clause
# The API reference (Doxygen, optional): cmake --build BUILD --target hifes_docs writes
# BUILD/docs/api/html/index.html. Any Doxygen warning fails it (WARN_AS_ERROR).
find_program(HIFES_DOXYGEN doxygen)
if(NOT HIFES_DOXYGEN)
  if(HIFES_BUILD_DOCS)
    message(FATAL_ERROR "HIFES_BUILD_DOCS is ON but doxygen was not found (Debian: apt-get install doxygen)")
  endif()
  return()
endif()
set(HIFES_DOCS_OUT ${CMAKE_CURRENT_BINARY_DIR}/api)
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
set(_all "")
if(HIFES_BUILD_DOCS)
  set(_all ALL)
endif()
add_custom_target(hifes_docs ${_all}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HIFES_DOCS_OUT}
  COMMAND ${HIFES_DOXYGEN} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Doxygen: API reference in ${HIFES_DOCS_OUT}/html"
  VERBATIM)
set(HIFES_DOXYFILE ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile PARENT_SCOPE)
