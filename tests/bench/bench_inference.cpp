// SPDX-License-Identifier: BSD-3-Clause
// The whole inference (detection gate, raw state, K1..K6, events, goals) on long sessions: 10 objects x
// 18,000 frames (ten minutes at 30 Hz), and its growth when the frames double and the objects double; the
// track reader against the whole `hifes observe --json` path (read + observe + JSON) on the same file; and
// crowded rooms of 100 and 500 objects over an hour and ten minutes, with their peak memory.
// Report ratios from one run; the machine is shared.
#include <benchmark/benchmark.h>
#include <hifes/infer.hpp>
#include <hifes/infer/observer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include "scenarios.hpp"

#include <sys/resource.h>

#include <chrono>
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

// Peak resident memory of the process so far (MiB).
double peak_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// What an InferenceState holds (MiB): positions and occluders, the estimates (a slot per frame,
// values where unrecognized), the object timelines, the stored pairs' timelines.
double state_mib(const hifes::InferenceState& s) {
  const double nf = static_cast<double>(s.frame_count()), no = static_cast<double>(s.object_count());
  double bytes = no * nf * (sizeof(Eigen::Vector3d) + sizeof(std::uint32_t));
  for (const auto& h : s.hidden_estimates)
    bytes += static_cast<double>(h.slot.size() * sizeof(std::uint32_t) +
                                 h.at.size() * (sizeof(Eigen::Vector3d) + sizeof(hifes::EstimateOrigin)));
  bytes += no * nf * 4.0;  // s_V and s_M with sources
  bytes +=
      static_cast<double>(s.states.stored_pair_count()) * nf * (2 + 2 + 9);  // S_D, S_C, S_H with sources
  return bytes / (1024.0 * 1024.0);
}

/// A crowded room (test::crowd_session()): 10 objects interacting, the others standing apart,
/// over a long session; observe() with the gate. Counters: the pairs stored (those that come
/// within d_near), the process's peak memory with the track and after observing it.
void BM_ObserveCrowd(benchmark::State& state) {
  const int objects = static_cast<int>(state.range(0));
  const double seconds = static_cast<double>(state.range(1));
  static std::map<std::pair<int, int>, hifes::TrackSequence<double>> cache;
  auto it = cache.find({objects, static_cast<int>(seconds)});
  if (it == cache.end())
    it = cache
             .emplace(std::make_pair(objects, static_cast<int>(seconds)),
                      test::crowd_session(10, objects - 10, seconds))
             .first;
  const auto& seq = it->second;
  const double with_track = peak_mib();
  std::size_t stored = 0, pairs = 0;
  for (auto _ : state) {
    const auto r = hifes::observe(seq);
    stored = r.state.states.stored_pair_count();
    pairs = r.state.states.pair_count();
    benchmark::DoNotOptimize(stored);
  }
  state.counters["frames"] = static_cast<double>(seq.frame_count());
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["stored_pairs"] = static_cast<double>(stored);
  state.counters["peak_MiB_before"] = with_track;  // the generator's peak, usually the larger
  state.counters["peak_MiB_after"] = peak_mib();
  state.counters["state_MiB"] = state_mib(hifes::observe(seq).state);
}

/// The online observer (hifes::Observer) on the crowded room of BM_ObserveCrowd: @p objects
/// objects (10 interacting) over @p seconds at 30 Hz, pushed frame by frame. Counters: the mean
/// cost of a frame over the whole stream and over its last tenth (what still grows with the
/// stream: docs/algorithm.md, "Online"), the dearest push, the process's peak memory after the
/// observer, and observe() of the whole track once, per frame, beside them.
void BM_ObserverPush(benchmark::State& state) {
  const int objects = static_cast<int>(state.range(0));
  const double seconds = static_cast<double>(state.range(1));
  const auto seq = test::crowd_session(10, objects - 10, seconds);
  const auto header = seq.header();
  using clock = std::chrono::steady_clock;
  double total = 0.0, last_tenth = 0.0, dearest = 0.0;
  std::size_t reported = 0;
  const std::size_t nf = seq.frame_count(), tenth_from = nf - nf / 10;
  for (auto _ : state) {
    hifes::Observer<double> obs(header);
    total = last_tenth = dearest = 0.0;
    for (std::size_t n = 0; n < nf; ++n) {
      const auto f = seq.frame(n);
      const std::vector<hifes::Observation<double>> frame(f.begin(), f.end());
      const auto t0 = clock::now();
      reported += obs.push(seq.time(n), frame).size();
      const double dt = std::chrono::duration<double>(clock::now() - t0).count();
      total += dt;
      if (n >= tenth_from) last_tenth += dt;
      dearest = std::max(dearest, dt);
    }
    reported += obs.finish().size();
    benchmark::DoNotOptimize(reported);
  }
  const double online_peak = peak_mib();  // the process's peak: the generator's, or the observer's
  const auto t0 = clock::now();
  benchmark::DoNotOptimize(hifes::observe(seq).events.size());
  const double batch = std::chrono::duration<double>(clock::now() - t0).count();
  state.counters["frames"] = static_cast<double>(nf);
  state.counters["us_per_frame"] = 1e6 * total / static_cast<double>(nf);
  state.counters["us_per_frame_last_tenth"] = 1e6 * last_tenth / static_cast<double>(nf - tenth_from);
  state.counters["dearest_push_ms"] = 1e3 * dearest;
  state.counters["batch_us_per_frame"] = 1e6 * batch / static_cast<double>(nf);
  state.counters["peak_MiB_online"] = online_peak;
  state.counters["peak_MiB_after_batch"] = peak_mib();
}

/// The online observer on the crowded room of BM_ObserverPush, its frames made as they are pushed
/// (the track is never held whole: what the process holds is the observer's), keeping its
/// history or releasing it (ObserverOptions::release_history; @p release = state.range(2)).
/// Counters: the cost of a frame, the frames held at the end, the process's peak memory before
/// the observer (the generator's) and after. Run each alone (--benchmark_filter): the peak is the
/// process's.
void BM_ObserverStream(benchmark::State& state) {
  const int objects = static_cast<int>(state.range(0)), still = objects - 10;
  const double seconds = static_cast<double>(state.range(1));
  const bool release = state.range(2) != 0;
  const auto demo = hifes::sim::generate(test::long_session(10, seconds), 7);
  std::vector<std::string> names = demo.track.object_names();
  for (int k = 0; k < still; ++k) names.push_back("still-" + std::to_string(k));
  hifes::TrackSequence<double> header(names);
  for (const auto& p : demo.track.places()) header.add_place(p.name, p.min, p.max);
  const std::size_t nf = demo.track.frame_count(), ni = demo.track.object_count();
  std::vector<hifes::Observation<double>> row(names.size());
  const double before = peak_mib();  // the generator's
  double total = 0.0;
  std::size_t held = 0, reported = 0;
  for (auto _ : state) {
    hifes::ObserverOptions options;
    options.release_history = release;
    hifes::Observer<double> obs(header, options);
    total = 0.0;
    for (std::size_t n = 0; n < nf; ++n) {
      const auto f = demo.track.frame(n);
      std::copy(f.begin(), f.end(), row.begin());
      for (int k = 0; k < still; ++k) {  // as test::crowd_session()
        const std::uint64_t i = (static_cast<std::uint64_t>(n) * 131 + static_cast<std::uint64_t>(k)) * 4;
        auto& o = row[ni + static_cast<std::size_t>(k)];
        if (test::hand_noise(i) > 0.96) {
          o = hifes::Observation<double>::unseen();
          continue;
        }
        const Eigen::Vector3d home(0.5 * (k % 20), 5.0 + 0.5 * (k / 20), 0.71);
        o = hifes::Observation<double>::seen(home + 0.001 * Eigen::Vector3d(test::hand_noise(i + 1),
                                                                            test::hand_noise(i + 2),
                                                                            test::hand_noise(i + 3)));
      }
      const auto t0 = std::chrono::steady_clock::now();
      reported += obs.push(f.time(), row).size();
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    reported += obs.finish().size();
    held = nf - obs.first_held_frame();
    benchmark::DoNotOptimize(reported);
  }
  state.counters["frames"] = static_cast<double>(nf);
  state.counters["frames_held"] = static_cast<double>(held);
  state.counters["us_per_frame"] = 1e6 * total / static_cast<double>(nf);
  state.counters["peak_MiB_generator"] = before;
  state.counters["peak_MiB"] = peak_mib();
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

// Issue 17's long sessions: 100 objects x 1 hour and 500 objects x 10 minutes at 30 Hz, once
// each (the first is about 10 s); its figure is < 20 s and < 1 GiB. Run them alone
// (--benchmark_filter=Crowd): the peak memory is the process's.
BENCHMARK(BM_ObserveCrowd)->Args({100, 3600})->Args({500, 600})->Iterations(1)->Unit(benchmark::kSecond);

// Issue 17's online figure: < 1 ms a frame at 100 objects. A minute of stream each, once; and
// ten minutes at 100 objects, for how the cost grows with the stream.
BENCHMARK(BM_ObserverPush)
    ->Args({10, 60})
    ->Args({100, 60})
    ->Args({500, 60})
    ->Args({100, 600})
    ->Args({100, 3600})
    ->Args({500, 600})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// Issue 17's endless stream: the hour at 100 objects kept whole against released (run each alone).
BENCHMARK(BM_ObserverStream)
    ->Args({100, 600, 0})
    ->Args({100, 600, 1})
    ->Args({100, 3600, 0})
    ->Args({100, 3600, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
