// SPDX-License-Identifier: BSD-3-Clause
// Compiled twice as an object (tests/CMakeLists.txt): header-only and with HIFES_EXTERN_TEMPLATES.
// The ctest compiled_mode_declares_bodies_only reads their symbols: header-only, the unit defines
// the functions it calls (inline, weak); in the compiled mode it only refers to them.
#include <hifes/plan/grounding.hpp>
#include <hifes/sim/script_io.hpp>

#include <sstream>

int main(int argc, char**) {
  if (argc > 99) {  // never run: only what the unit compiles matters
    std::istringstream in("");
    (void)hifes::sim::read_script(in, "x");
    (void)hifes::plan::ground(hifes::pddl::Domain{}, hifes::pddl::Problem{});
  }
  return 0;
}
