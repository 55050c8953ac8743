// SPDX-License-Identifier: BSD-3-Clause
// hifes reproduce, hifes plan and hifes validate.
#include "commands.hpp"

#include <hifes/plan/planner.hpp>
#include <hifes/reproduce.hpp>

#include <iostream>

namespace hifes_cli {
namespace {

// --time-limit S and --memory-limit MIB of plan and reproduce, into @p opt.
void add_budget_flags(Flags& flags, Args& args, hifes::plan::PlannerOptions& opt) {
  const auto budget = [&args](const std::string& flag) {
    const double v = args.number(flag);
    if (!(v > 0.0) || v > 1e9)
      throw UsageError("expected a positive number up to 1e9 after " + flag + ", got " +
                       hifes::format_number(v));
    return v;
  };
  flags.emplace_back("--time-limit", [&opt, budget] { opt.time_limit_s = budget("--time-limit"); });
  flags.emplace_back("--memory-limit", [&opt, budget] {
    opt.memory_limit_bytes = static_cast<std::size_t>(budget("--memory-limit") * 1024.0 * 1024.0);
  });
}

// A negative answer of the planner: exit 1 when no plan exists, 3 when the budget ran out.
int no_plan(bool limit, const std::string& why) {
  std::cerr << "hifes: " << why << (limit ? "; --time-limit S and --memory-limit MIB raise the budget" : "")
            << '\n';
  return limit ? 3 : 1;
}

}  // namespace

int cmd_reproduce(Args& args) {
  std::optional<std::string> out_dir;
  hifes::PipelineOptions opt;
  bool two_hands = false;
  Flags flags = {{"--out", [&] { out_dir = args.next("a directory after --out"); }},
                 {"--two-hands", [&] { two_hands = true; }},
                 {"--motion", [&] { opt.motion = true; }}};
  add_budget_flags(flags, args, opt.planner);
  const auto f = parse_observe_flags(args, "reproduce", flags);
  if (f.json && !opt.motion)
    throw UsageError("--json with reproduce needs --motion (the plan with its motion as one JSON object)");
  if (out_dir) hifes::make_directories(*out_dir);  // before anything is printed
  const auto seq = read_input(*f.file);
  opt.observe = observe_options(f, seq);
  opt.problem.hands = two_hands ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
  const auto r = hifes::reproduce(seq, opt);
  // The files first, whatever the answer (nothing is printed before what can fail): with no plan,
  // the domain and the problem, to read or to give another planner.
  if (out_dir) hifes::write_reproduction(*out_dir, r);
  using S = hifes::PipelineStatus;
  if (r.status == S::Unplannable) return no_plan(false, "no plan: " + r.why);
  if (r.status == S::Unsolvable) return no_plan(false, "no plan exists: " + r.why);
  if (r.status == S::LimitReached) return no_plan(true, r.why);
  if (f.json)
    hifes::write_motion_json(std::cout, r.task, r.plan(), *r.motion);
  else if (r.motion)
    hifes::write_motion_text(std::cout, r.task, r.plan(), *r.motion);
  else
    for (const auto& s : r.steps()) std::cout << s << '\n';
  if (r.motion && !r.motion->ok()) {
    std::cerr << "hifes: " << r.motion->unreachable() << " step(s) of the plan cannot be reached by the arm"
              << (f.strict ? "" : " (reported above; --strict makes this exit 1)") << '\n';
    if (f.strict) return 1;
  }
  return 0;
}

int cmd_plan(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file");
  hifes::plan::PlannerOptions opt;
  Flags flags;
  add_budget_flags(flags, args, opt);
  flags.emplace_back("--no-symmetry", [&] { opt.symmetry = false; });
  parse_flags(args, "plan", flags);
  const auto task = hifes::plan::read_task(dfile, pfile);
  const auto r = hifes::plan::astar(task, opt);
  if (r.status == hifes::plan::PlanStatus::Unsolvable)
    return no_plan(false, "no plan exists: " + hifes::plan::unsolvable_reason(task, r));
  if (r.status == hifes::plan::PlanStatus::LimitReached) return no_plan(true, hifes::plan::limit_reason(r));
  const auto v = hifes::plan::validate(task, r.plan);
  if (!v.valid) throw std::logic_error("the plan found does not validate: " + v.message);
  for (auto a : r.plan) std::cout << hifes::paper_form(task.actions[a]) << '\n';
  std::cerr << "; " << r.plan.size() << " actions, " << r.expanded << " states expanded\n";
  return 0;
}

int cmd_validate(Args& args) {
  const std::string dfile = args.next("a DOMAIN file"), pfile = args.next("a PROBLEM file"),
                    plan = args.next("a PLAN file");
  if (!args.empty()) throw UsageError("validate takes DOMAIN PROBLEM PLAN");
  const auto task = hifes::plan::read_task(dfile, pfile);
  const auto v = hifes::plan::validate(task, hifes::plan::read_plan_file(task, plan));
  std::cout << (v.valid ? "valid" : "invalid: " + v.message) << '\n';
  return v.valid ? 0 : 1;
}

}  // namespace hifes_cli
