// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` command-line program (commands in hifes_cli.cpp).
#include "hifes_cli.hpp"

int main(int argc, char** argv) { return hifes_main(argc, argv); }
