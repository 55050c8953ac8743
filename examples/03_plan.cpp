// SPDX-License-Identifier: BSD-3-Clause
// 03: the whole pipeline as one call, as `hifes reproduce` runs it: observe the demonstration,
// write its learned task as a PDDL problem, plan with the fewest actions (checked by simulating
// the plan). With T4's learning (the box is a container) the robot puts the penguin in and
// carries once.
#include <hifes/reproduce.hpp>
#include <hifes/track/io.hpp>

#include <iostream>

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "examples/data/t4.csv";
  const auto r = hifes::reproduce(hifes::read_track_file(file));
  if (!r.planned()) {
    std::cerr << to_string(r.status) << ": " << r.why << '\n';
    return 1;
  }
  for (const auto& step : r.steps()) std::cout << step << '\n';
  std::cout << r.plan().size() << " actions, " << r.search.expanded << " states expanded\n";
  return r.plan().size() == 5 ? 0 : 1;
}
