// SPDX-License-Identifier: BSD-3-Clause
// Planning time and expanded states for the four tidying families (carrying independently,
// stacking on learned trays, putting into a learned container, tray-dish pairs) at 2 to 64
// objects, one and two hands, objects declared in numeric and in string order; then the same
// problems with the tidy bound switched off (the landmark heuristic alone), to 16 objects.
// Each search is bounded by 10 s; a size that runs out reports an error instead of a time.
#include <benchmark/benchmark.h>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_domain.hpp>

#include <string>

#include "planning_problems.hpp"

namespace {

void BM_Plan(benchmark::State& state) {
  const auto family = static_cast<test::Family>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const auto hands = state.range(2) ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
  const bool string_order = state.range(3) != 0;
  const bool tidy_bound = state.range(4) != 0;
  const auto domain = hifes::tidy_domain();
  const auto task = hifes::plan::ground(domain, test::tidy_family(family, n, hands, string_order));
  hifes::plan::PlannerOptions opt;
  opt.time_limit_s = 10.0;
  opt.tidy_bound = tidy_bound;
  hifes::plan::PlanResult r;
  for (auto _ : state) {
    r = hifes::plan::astar(task, opt);
    if (r.status != hifes::plan::PlanStatus::Solved) {
      state.SkipWithError("not solved within 10 s");
      return;
    }
  }
  if (static_cast<int>(r.plan.size()) != test::optimal_length(family, n, hands))
    state.SkipWithError("plan not optimal");
  state.SetLabel(std::string(test::family_name(family)) + (state.range(2) ? ", two hands" : "") +
                 (string_order ? ", string order" : "") + (tidy_bound ? "" : ", landmarks only"));
  state.counters["objects"] = n;
  state.counters["plan"] = static_cast<double>(r.plan.size());
  state.counters["expanded"] = static_cast<double>(r.expanded);
  state.counters["actions"] = static_cast<double>(task.actions.size());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int tidy = 1; tidy >= 0; --tidy)
    for (int hands = 0; hands < 2; ++hands)
      for (int order = 0; order < 2; ++order)
        for (int f = 0; f < 4; ++f)
          for (int n : {2, 4, 8, 16, 32, 64})
            if (tidy || n <= 16) b->Args({f, n, hands, order, tidy});
}

}  // namespace

BENCHMARK(BM_Plan)->Apply(sizes)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
