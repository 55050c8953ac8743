# SPDX-License-Identifier: BSD-3-Clause
# The program's commands, compiled once for the program and for the fuzz replay (tests/fuzz).
# It links the compiled mode where the build has it (the numbered examples below are header-only
# unless HIFES_EXAMPLES_COMPILED, as a user's program starts).
add_library(hifes_cli_core OBJECT hifes_cli.cpp cli/args.cpp cli/observe.cpp cli/plan.cpp cli/sim.cpp cli/arm.cpp)
target_link_libraries(hifes_cli_core PUBLIC hifes::hifes $<TARGET_NAME_IF_EXISTS:hifes_compiled>)
target_include_directories(hifes_cli_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(hifes-cli hifes_main.cpp)
set_target_properties(hifes-cli PROPERTIES OUTPUT_NAME hifes)
target_link_libraries(hifes-cli PRIVATE hifes_cli_core)
if(TARGET hifes_test_options)
  target_link_libraries(hifes_cli_core PRIVATE hifes_test_options)
  target_link_libraries(hifes-cli PRIVATE hifes_test_options)
endif()
if(HIFES_INSTALL)
  install(TARGETS hifes-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Numbered, self-contained examples; CI builds and runs each. Header-only, as a user's program
# starts; with HIFES_EXAMPLES_COMPILED they link the compiled mode instead (both builds of the
# test command, tests/run.sh, where the README's example and the consumer projects are compiled
# header-only; example 03 takes 45-51 s to compile header-only, 7-10 s in the compiled mode).
option(HIFES_EXAMPLES_COMPILED "Link the numbered examples to the compiled mode (hifes::compiled)" OFF)
file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS _examples)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE hifes::hifes)
  if(HIFES_EXAMPLES_COMPILED AND TARGET hifes_compiled)
    target_link_libraries(example_${name} PRIVATE hifes_compiled)
  endif()
  if(TARGET hifes_test_options)
    target_link_libraries(example_${name} PRIVATE hifes_test_options)
  endif()
  if(BUILD_TESTING)
    add_test(NAME example_${name} COMMAND example_${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endforeach()
