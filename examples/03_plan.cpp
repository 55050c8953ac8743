// SPDX-License-Identifier: BSD-3-Clause
// 03: plan the reproduction with the fewest actions and check the plan by simulating it.
// With T4's learning (the box is a container) the robot puts the penguin in and carries once.
#include <hifes/hifes.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_problem.hpp>

#include <iostream>

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "examples/data/t4.csv";
  const auto seq = hifes::read_track_file(file);
  const auto learned = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto task = hifes::plan::ground(hifes::tidy_domain(), hifes::tidy_problem(learned, seq, hifes::first_frame_state(learned, seq)));
  const auto result = hifes::plan::astar(task);
  if (result.status != hifes::plan::PlanStatus::Solved) return 1;
  for (auto a : result.plan) std::cout << hifes::paper_form(task.actions[a]) << '\n';
  const auto check = hifes::plan::validate(task, result.plan);
  std::cout << result.plan.size() << " actions, " << result.expanded << " states expanded, " << check.message << '\n';
  return check.valid && result.plan.size() == 5 ? 0 : 1;
}
