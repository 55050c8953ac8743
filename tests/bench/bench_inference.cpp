// SPDX-License-Identifier: BSD-3-Clause
// The whole inference (detection gate, raw state, K1..K6, events, goals) on long sessions: 10 objects x 18,000
// frames (ten minutes at 30 Hz), and its growth when the frames double and the objects double.
// Report ratios from one run; the machine is shared.
#include <benchmark/benchmark.h>
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include "scenarios.hpp"

#include <map>

namespace {

const hifes::TrackSequence<double>& session(int objects, int frames) {
  static std::map<std::pair<int, int>, hifes::TrackSequence<double>> cache;
  const auto key = std::make_pair(objects, frames);
  auto it = cache.find(key);
  if (it == cache.end()) {
    auto script = test::long_session(objects, frames / 30.0 * 1.2 + 2.0);
    auto demo = hifes::sim::generate(script, 7);
    // keep exactly `frames` frames
    hifes::TrackSequence<double> seq(demo.track.object_names());
    for (const auto& p : demo.track.places()) seq.add_place(p.name, p.min, p.max);
    for (std::size_t n = 0; n < static_cast<std::size_t>(frames) && n < demo.track.frame_count(); ++n) {
      const auto f = demo.track.frame(n);
      seq.append_frame(f.time(), std::vector<hifes::Observation<double>>(f.begin(), f.end()));
    }
    it = cache.emplace(key, std::move(seq)).first;
  }
  return it->second;
}

void observe_bench(benchmark::State& state, bool gate) {
  const int objects = static_cast<int>(state.range(0));
  const int frames = static_cast<int>(state.range(1));
  const auto& seq = session(objects, frames);
  if (seq.frame_count() != static_cast<std::size_t>(frames)) {
    state.SkipWithError("session too short");
    return;
  }
  std::size_t goals = 0;
  int rounds = 0;
  hifes::ObserveOptions opt;
  opt.gate = gate;
  for (auto _ : state) {
    const auto r = hifes::observe(seq, opt);
    goals = r.task.goals.size();
    rounds = r.knowledge.rounds;
    benchmark::DoNotOptimize(goals);
  }
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["pairs"] = objects * (objects - 1) / 2.0;
  state.counters["rounds"] = rounds;
  state.counters["goals"] = static_cast<double>(goals);
  state.counters["ns_per_pair_frame"] = benchmark::Counter(
      static_cast<double>(frames) * objects * (objects - 1) / 2.0,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Observe(benchmark::State& state) { observe_bench(state, true); }
/// The paper's method alone: what the detection gate costs.
void BM_ObserveNoGate(benchmark::State& state) { observe_bench(state, false); }

}  // namespace

BENCHMARK(BM_ObserveNoGate)->Args({10, 18000})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Observe)
    ->Args({10, 18000})  // ten minutes at 30 Hz
    ->Args({10, 36000})  // frames doubled
    ->Args({20, 18000})  // objects doubled
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
