// SPDX-License-Identifier: BSD-3-Clause
// How often the learned goals and usages equal the ground truth, over seeds, drop-out rates and
// frame rates: the table in docs/algorithm.md. Deterministic (fixed seeds).
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include "scenarios.hpp"

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  // hifes_robustness [SEEDS] [--no-gate] [--without-k6]: the ablations show what each extension does.
  const int seeds = argc > 1 ? std::stoi(argv[1]) : 200;
  hifes::ObserveOptions opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-gate")
      opt.gate = false;
    else if (a == "--without-k6")
      opt.rules.k6 = false;
    else {
      std::fprintf(stderr, "unknown flag %s\n", argv[i]);
      return 2;
    }
  }
  using Make = std::function<hifes::sim::Script(const hifes::sim::PaperTaskOptions&)>;
  const std::vector<std::pair<std::string, Make>> cases = {
      {"T1", [](const auto& o) { return hifes::sim::paper_task(1, o); }},
      {"T2", [](const auto& o) { return hifes::sim::paper_task(2, o); }},
      {"T3", [](const auto& o) { return hifes::sim::paper_task(3, o); }},
      {"T4", [](const auto& o) { return hifes::sim::paper_task(4, o); }},
      {"stack of three", test::stack_of_three},
      {"two carriers", test::two_carriers},
      {"passing by", test::passing_by},
      {"into and out", test::into_and_out},
  };
  std::printf(
      "| demonstration | 15 Hz, no drop-outs | 15 Hz, 1 %% | 15 Hz, 2 %% | 15 Hz, 4 %% | 10 Hz, 2 %% | 30 "
      "Hz, 2 %% |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const std::pair<double, double> settings[] = {{15, 0.0},  {15, 0.01}, {15, 0.02},
                                                {15, 0.04}, {10, 0.02}, {30, 0.02}};
  for (const auto& [name, make] : cases) {
    std::printf("| %s |", name.c_str());
    for (const auto& [hz, dropout] : settings) {
      hifes::sim::PaperTaskOptions o;
      o.rate_hz = hz;
      o.dropout = dropout;
      int ok = 0;
      for (int seed = 0; seed < seeds; ++seed) {
        const auto d = hifes::sim::generate(make(o), static_cast<std::uint64_t>(seed));
        const auto r = hifes::observe(d.track, opt);
        ok += r.goal_strings() == d.truth.goals && r.usage_strings() == d.truth.usages;
      }
      std::printf(" %d/%d |", ok, seeds);
    }
    std::printf("\n");
  }
  return 0;
}
