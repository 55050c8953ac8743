// SPDX-License-Identifier: BSD-3-Clause
// The whole inference (detection gate, raw state, K1..K6, events, goals) on long sessions: 10 objects x
// 18,000 frames (ten minutes at 30 Hz), and its growth when the frames double and the objects double; and the
// track reader against the whole `hifes observe --json` path (read + observe + JSON) on the same file.
// Report ratios from one run; the machine is shared.
#include <benchmark/benchmark.h>
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include "scenarios.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <streambuf>
#include <string>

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
  state.counters["ns_per_pair_frame"] =
      benchmark::Counter(static_cast<double>(frames) * objects * (objects - 1) / 2.0,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The session written as a track file once (in the temporary directory), for the reader.
std::string session_file(int objects, int frames) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("hifes-bench-" + std::to_string(objects) + "x" + std::to_string(frames) + ".csv");
  static std::map<std::string, bool> written;
  if (!written[path.string()]) {
    hifes::write_track_file(path.string(), session(objects, frames));
    written[path.string()] = true;
  }
  return path.string();
}

// An ostream that counts and drops what it is given (the JSON's cost without a terminal's).
struct NullBuffer : std::streambuf {
  std::size_t bytes = 0;
  std::streamsize xsputn(const char*, std::streamsize n) override {
    return bytes += static_cast<std::size_t>(n), n;
  }
  int overflow(int c) override { return ++bytes, c; }
};

/// Reading and parsing the track file alone (the input's own limit).
void BM_ReadTrackFile(benchmark::State& state) {
  const auto path = session_file(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::size_t frames = 0;
  for (auto _ : state) {
    const auto seq = hifes::read_track_file(path);
    frames = seq.frame_count();
    benchmark::DoNotOptimize(frames);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
  state.counters["frames"] = static_cast<double>(frames);
}

/// What `hifes observe FILE --json` does: read, observe (the gate on), write the JSON.
void BM_ObserveJsonFromFile(benchmark::State& state) {
  const auto path = session_file(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  NullBuffer sink;
  std::ostream out(&sink);
  for (auto _ : state) {
    const auto r = hifes::observe(hifes::read_track_file(path));
    hifes::write_json(out, r);
  }
  state.counters["json_bytes_per_run"] =
      static_cast<double>(sink.bytes) / static_cast<double>(state.iterations());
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

// The ratio ObserveJsonFromFile / ReadTrackFile is issue 17's figure (<= 3).
BENCHMARK(BM_ReadTrackFile)->Args({10, 18000})->Args({100, 1800})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ObserveJsonFromFile)->Args({10, 18000})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
