// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` program as a function: its main() (hifes_main.cpp) and the fuzz target
// (tests/fuzz/fuzz_cli.cpp) call it.
#pragma once

/// Runs the command line @p argv (argv[0] is the program) and returns its exit status: 0
/// success, 1 a negative answer, 2 bad input or usage, 3 a limit reached (README.md).
int hifes_main(int argc, char** argv);

/// Faults of hifes itself (not of the input) reported so far: the fuzz target's oracle.
int hifes_internal_errors();
