// SPDX-License-Identifier: BSD-3-Clause
// The `hifes` command-line program (commands in hifes_cli.cpp).
#include "hifes_cli.hpp"

#include <iostream>

int main(int argc, char** argv) {
  // The program writes and reads only through the C++ streams: without the C stdio sync,
  // std::cin buffers what a pipe has delivered (observe - --follow reads it a block at a time,
  // not a character at a time: a fifth of the hour's run).
  std::ios::sync_with_stdio(false);
  return hifes_main(argc, argv);
}
