// SPDX-License-Identifier: BSD-3-Clause
// 02: observe a demonstration file and write the PDDL domain and problem for a planner.
// The problem's comments say where each fact came from: the first frame, or what was learned.
#include <hifes/infer/observe.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/track/io.hpp>

#include <iostream>

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "examples/data/t2.csv";
  const auto seq = hifes::read_track_file(file);
  const auto learned = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto problem = hifes::tidy_problem(learned, seq, hifes::first_frame_state(learned, seq));
  const std::string text = hifes::pddl::to_pddl(problem);
  std::cout << text;
  // What we write, we read back: the domain and problem are valid typed STRIPS.
  const auto back = hifes::pddl::parse_problem(text, hifes::tidy_domain(), "problem.pddl");
  return back.goal.size() == learned.task.goals.size() ? 0 : 1;
}
