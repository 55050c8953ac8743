// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` command-line program (hifes_main.cpp): the usage text, the dispatch to the commands and
// the exit codes: 0 success, 1 a negative answer, 2 bad input or usage, 3 a limit reached (message on
// stderr); README.md. The commands are a thin layer over the library's calls, one file per stage in
// cli/: observe.cpp (observe, states), plan.cpp (reproduce, plan, validate), sim.cpp (simulate, render,
// track), arm.cpp (fk, ik); separate files also compile in parallel.
#include "hifes_cli.hpp"

#include "cli/commands.hpp"

#include <hifes/errors.hpp>
#include <hifes/version.hpp>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <new>
#include <string>
#include <utility>

namespace {

constexpr const char* usage_text =
    "usage: hifes observe FILE.csv [--json | --explain] [--svg OUT.svg] [--d-near M] [--v-thr MPS]\n"
    "                              [--e-a MPS] [--a M]\n"
    "                              [--v-window S] [--gap-max S] [--without K1,...,K6] [--no-gate]\n"
    "                              [--paper] [--without EXTENSION,...]   (docs/algorithm.md)\n"
    "                              [--strict]   any sanity warning (units, object order) is exit 2\n"
    "                              [--why \"(on cup tray)\"]   why an expected goal or usage was not "
    "learned\n"
    "                              [--follow]   read FILE (or '-') as it arrives; each event as a JSON\n"
    "                              line once it is certain, then the result; the history no later frame\n"
    "                              reads is released (docs/algorithm.md, Online)\n"
    "       hifes states FILE.csv    print every frame's state variables after K1..K6\n"
    "       hifes reproduce FILE.csv [--out DIR] [--two-hands] [--motion [--json]] [--strict] [observe "
    "flags]\n"
    "                              [--time-limit S] [--memory-limit MIB]\n"
    "                              observe, write the PDDL problem, plan with the fewest actions;\n"
    "                              --motion: arm, base pose and joints per step (--strict: unreachable is "
    "exit 1)\n"
    "       hifes plan DOMAIN.pddl PROBLEM.pddl [--no-symmetry] [--time-limit S] [--memory-limit MIB]\n"
    "                              plan any STRIPS problem (budget: 60 s, 1024 MiB)\n"
    "       hifes validate DOMAIN.pddl PROBLEM.pddl PLAN          check a plan by simulating it\n"
    "       hifes fk --arm right|left [--tip hand|grasp]     8 joints per line in, pose per line out\n"
    "       hifes ik --arm right|left [--tip hand|grasp] [--position-only]\n"
    "                              'px py pz qw qx qy qz' (or 'px py pz') per line in,\n"
    "                              'ok|fail q1..q8 position_error rotation_error' per line out\n"
    "       hifes simulate t1|t2|t3|t4|SCRIPT [--seed N] [--out FILE] [--truth]\n"
    "                              [--no-frame-out] [--dropout P] [--rate HZ] [--noise M]\n"
    "       hifes render t1|t2|t3|t4|SCRIPT DIR [--seed N] [--size WxH] [--no-hands] [--no-noise]\n"
    "                              [--no-frame-out]   RGB-D frames from Aero's head camera\n"
    "       hifes track DIR [--out FILE.csv] [--svg OUT.svg [--frame N]]\n"
    "                              colour-and-size tracker over a frame directory -> track file\n"
    "       hifes --version | --help\n"
    "FILE may be '-' for standard input. Flags override the file's '# param' lines.\n"
    "Exit status: 0 success; 1 a negative answer (plan/reproduce: no plan exists; validate: the plan is\n"
    "invalid; reproduce --motion --strict: a step cannot be reached); 2 bad input or usage (or output\n"
    "that cannot be written); 3 a documented limit reached (a size, a line length, the grounding, the\n"
    "search budget, memory); never another status. See README.md and docs/reliability.md.\n";

// Faults of hifes itself (not of the input) reported so far: the fuzz target's oracle.
int internal_errors = 0;

}  // namespace

int run_command(int argc, char** argv) {
  using namespace hifes_cli;
  Args args(argc, argv);
  try {
    if (args.empty()) throw UsageError("expected a command");
    const std::string cmd = args.next("a command");
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << usage_text;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "hifes " << hifes::version_string << '\n';
      return 0;
    }
    const std::pair<const char*, int (*)(Args&)> commands[] = {{"observe", cmd_observe},
                                                               {"states", cmd_states},
                                                               {"simulate", cmd_simulate},
                                                               {"reproduce", cmd_reproduce},
                                                               {"plan", cmd_plan},
                                                               {"validate", cmd_validate},
                                                               {"fk", cmd_fk},
                                                               {"ik", cmd_ik},
                                                               {"render", cmd_render},
                                                               {"track", cmd_track}};
    for (const auto& [name, run] : commands)
      if (cmd == name) return run(args);
    throw UsageError("unknown command '" + cmd + "'");
  } catch (const UsageError& e) {
    std::cerr << "hifes: " << e.what() << '\n' << usage_text;
    return 2;
  } catch (const hifes::LimitError& e) {
    std::cerr << e.what() << '\n';
    return 3;
  } catch (const hifes::InvalidArgument& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "hifes: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    // A fault of hifes itself, not of the input: still exit 2, never 1 (a negative answer).
    std::cerr << "hifes: internal error: " << e.what() << '\n';
    ++internal_errors;
    return 2;
  }
}

// Every command, then a check that standard output took all it was given (> /dev/full is exit 2).
int hifes_main(int argc, char** argv) {
#ifdef SIGPIPE
  // A reader that goes away (hifes states t.csv | head) is exit 2 with "cannot write standard
  // output", not death by a signal.
  (void)std::signal(SIGPIPE, SIG_IGN);
#endif
  const int code = run_command(argc, argv);
  errno = 0;
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "hifes: cannot write standard output"
              << (errno ? std::string(": ") + std::strerror(errno) : std::string()) << '\n';
    return 2;
  }
  return code;
}

int hifes_internal_errors() { return internal_errors; }
