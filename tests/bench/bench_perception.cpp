// SPDX-License-Identifier: BSD-3-Clause
// The RGB-D tracker and the renderer at 320x240 and 640x480, one core: frames of the rendered
// T4 (a penguin put into a box, the person's hands in view). The tracker's frames per second
// are the "fps" counter; a 30 Hz camera gives 33 ms per frame.
#include <benchmark/benchmark.h>
#include <hifes/perception/demo_render.hpp>
#include <hifes/sim/paper_tasks.hpp>

namespace {

struct Scene {
  hifes::sim::Script script = hifes::sim::paper_task(4);
  hifes::sim::Demonstration demo = hifes::sim::generate(script, 1);
};

hifes::perception::RenderOptions options(int w) {
  hifes::perception::RenderOptions ro;
  ro.intrinsics = hifes::perception::Intrinsics::from_fov(w, w * 3 / 4, 1.4);
  return ro;
}

void BM_Track(benchmark::State& state) {
  static const Scene scene;
  hifes::perception::DemoRenderer renderer(scene.script, scene.demo,
                                           options(static_cast<int>(state.range(0))));
  std::vector<hifes::perception::RgbdFrame> frames;
  for (std::size_t f = 0; f < renderer.frames(); f += 8) frames.push_back(renderer.render(f).frame);
  hifes::perception::Tracker tracker(renderer.models());
  std::size_t i = 0, seen = 0;
  for (auto _ : state) {
    const auto d = tracker.detect(frames[i++ % frames.size()]);
    seen += d[0].recognized + d[1].recognized;
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["recognized_per_frame"] =
      static_cast<double>(seen) / static_cast<double>(state.iterations());
}

void BM_Render(benchmark::State& state) {
  static const Scene scene;
  hifes::perception::DemoRenderer renderer(scene.script, scene.demo,
                                           options(static_cast<int>(state.range(0))));
  std::size_t f = 0;
  for (auto _ : state) {
    auto r = renderer.render(f++ % renderer.frames());
    benchmark::DoNotOptimize(r.frame.color.data.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_Track)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Render)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
