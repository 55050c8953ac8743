// SPDX-License-Identifier: BSD-3-Clause
// Planning time and expanded states for tidying problems of 2 to 32 objects, one and two hands: carrying
// independently, stacking on learned trays, putting into a learned container. Each search is
// bounded by 10 s; a bounded-out size reports an error instead of a time.
#include <benchmark/benchmark.h>
#include <hifes/planner.hpp>
#include <hifes/reproduce.hpp>

#include <string>

#include "planning_problems.hpp"

namespace {

void BM_Plan(benchmark::State& state) {
  const auto family = static_cast<test::Family>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const auto hands = state.range(2) ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
  const auto domain = hifes::tidy_domain();
  const auto task = hifes::plan::ground(domain, test::tidy_family(family, n, hands));
  hifes::plan::PlannerOptions opt;
  opt.time_limit_s = 10.0;
  hifes::plan::PlanResult r;
  for (auto _ : state) {
    r = hifes::plan::astar(task, opt);
    if (r.status != hifes::plan::PlanStatus::Solved) {
      state.SkipWithError("not solved within 10 s");
      return;
    }
  }
  if (hands == hifes::Hands::OneObject && static_cast<int>(r.plan.size()) != test::optimal_length(family, n))
    state.SkipWithError("plan not optimal");
  state.SetLabel(std::string(test::family_name(family)) + (state.range(2) ? ", two hands" : ""));
  state.counters["objects"] = n;
  state.counters["plan"] = static_cast<double>(r.plan.size());
  state.counters["expanded"] = static_cast<double>(r.expanded);
  state.counters["actions"] = static_cast<double>(task.actions.size());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int hands = 0; hands < 2; ++hands)
    for (int f = 0; f < 3; ++f)
      for (int n : {2, 4, 8, 16, 32}) b->Args({f, n, hands});
}

}  // namespace

BENCHMARK(BM_Plan)->Apply(sizes)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
