// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: a tidying problem and a plan, separated by a line "----". The problem is read
// against the tidying domain, grounded within small limits, planned within a small budget, and
// the plan is read and validated against it; the line reader of `hifes fk`/`ik` reads the whole
// input too. Only hifes::InvalidArgument may be thrown.
#include <hifes/input.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_domain.hpp>

#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream lines(text);
  std::string line;
  for (int i = 0; i < 1000 && hifes::read_line(lines, line, 64) != hifes::LineStatus::End; ++i) {
  }
  const auto cut = text.find("\n----\n");
  const std::string problem = text.substr(0, cut),
                    plan = cut == std::string::npos ? "" : text.substr(cut + 6);
  try {
    static const auto tidy = hifes::tidy_domain();
    hifes::plan::GroundingLimits limits;
    limits.max_bindings = 100'000, limits.max_actions = 5'000, limits.max_atoms = 50'000,
    limits.max_facts = 5'000;
    const auto task =
        hifes::plan::ground(tidy, hifes::pddl::parse_problem(problem, tidy, "fuzz-problem"), limits);
    hifes::plan::PlannerOptions opt;
    opt.max_expansions = 500;
    opt.time_limit_s = 1.0;
    const auto r = hifes::plan::astar(task, opt);
    if (r.status == hifes::plan::PlanStatus::Solved && !hifes::plan::validate(task, r.plan).valid)
      __builtin_trap();
    (void)hifes::plan::validate(task, hifes::plan::parse_plan(task, plan, "fuzz-plan"));
  } catch (const hifes::InvalidArgument&) {
  }
  return 0;
}
