// SPDX-License-Identifier: BSD-3-Clause
// Motion for a plan (plan_motion(): arm binding, base search, IK for every waypoint): the whole call
// for the first 20 steps of a generated demonstration's plan (six dishes carried from the table to
// the shelf, one and two hands), with the IK calls per object-handling step; and the scene
// estimate (motion_scene()) beside it.
#include <benchmark/benchmark.h>
#include <hifes/motion/motion.hpp>
#include <hifes/plan/tidy_problem.hpp>
#include <hifes/sim/demonstration.hpp>

#include <string>

#include "scenarios.hpp"

namespace {

struct Fixture {
  hifes::ObserveResult r;
  hifes::plan::Task task;
  std::vector<hifes::plan::ActionId> plan;
  hifes::MotionScene scene;
};

Fixture make(hifes::Hands hands) {
  hifes::sim::Script s = hifes::sim::paper_scene({});
  s.tracker.frame_outs.clear();
  const char* names[6] = {"dish-a", "dish-b", "dish-c", "dish-d", "dish-e", "dish-f"};
  for (int i = 0; i < 6; ++i) {
    s.objects.push_back(test::dish(names[i], 0.40 + 0.2 * (i % 2), -0.40 + 0.16 * i));
    s.actions.push_back(
        test::move(names[i], {0.45 + 0.15 * (i % 3), 0.95 + 0.25 * (i / 3), 1.01}, 1.0 + 4.5 * i));
  }
  s.duration = 29.0;
  const auto d = hifes::sim::generate(s, 7);
  Fixture f;
  f.r = hifes::observe(d.track);
  hifes::ReproduceOptions ro;
  ro.hands = hands;
  f.task = hifes::plan::ground(hifes::tidy_domain(),
                               hifes::tidy_problem(f.r, d.track, hifes::first_frame_state(f.r, d.track), ro));
  const auto res = hifes::plan::astar(f.task);
  f.plan = res.plan;
  if (f.plan.size() > 20) f.plan.resize(20);
  f.scene = hifes::motion_scene(f.r, d.track);
  return f;
}

void BM_PlanMotion20(benchmark::State& state) {
  const auto f = make(state.range(0) ? hifes::Hands::TwoObjects : hifes::Hands::OneObject);
  if (state.range(0) == 0 && f.plan.size() < 20) {  // two hands carry two at a time: a shorter plan
    state.SkipWithError("the plan has fewer than 20 steps");
    return;
  }
  hifes::MotionPlan m;
  for (auto _ : state) {
    m = hifes::plan_motion(f.task, f.plan, f.scene);
    benchmark::DoNotOptimize(m);
  }
  if (!m.ok()) state.SkipWithError("an unreachable step");
  int ik = 0;
  for (const auto& s : m.steps) ik += s.ik_calls;
  state.SetLabel(state.range(0) ? "two hands" : "one hand");
  state.counters["plan_steps"] = static_cast<double>(f.plan.size());
  state.counters["handling_steps"] = static_cast<double>(m.steps.size());
  state.counters["ik_per_step"] = static_cast<double>(ik) / static_cast<double>(m.steps.size());
}
BENCHMARK(BM_PlanMotion20)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_MotionScene(benchmark::State& state) {
  const auto d = hifes::sim::generate(test::stack_of_three({}), 7);
  const auto r = hifes::observe(d.track);
  for (auto _ : state) benchmark::DoNotOptimize(hifes::motion_scene(r, d.track));
}
BENCHMARK(BM_MotionScene)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
