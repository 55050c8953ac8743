// SPDX-License-Identifier: BSD-3-Clause
// A program outside the hifes tree: reads a track file and prints its size. It includes the two
// headers it uses, as a user would, not the umbrella: five consumer builds per test command, each
// of <hifes/hifes.hpp> about 15 s. That every header is installed, colcon.cmake checks.
#include <hifes/track/io.hpp>
#include <hifes/version.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto seq = hifes::read_track_file(argv[1]);
  std::cout << "hifes " << hifes::version_string << ": " << seq.object_count() << " objects, "
            << seq.frame_count() << " frames\n";
  return seq.frame_count() > 0 ? 0 : 1;
}
