// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The streams the online tests run through an Observer: every generated scenario kind with
// frame-outs and drop-outs, and the shipped tracks with the observer options they run under.
#include "scenarios.hpp"

#include <hifes/infer/observer.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/track/io.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace test {

/// T1-T4 and the five N-object scenario kinds, with frame-outs and drop-outs, seeds 0 .. seeds-1.
inline std::vector<std::pair<std::string, Seq>> online_demonstrations(std::uint64_t seeds) {
  std::vector<std::pair<std::string, Seq>> out;
  hifes::sim::PaperTaskOptions po;  // frame-outs and drop-outs
  for (std::uint64_t seed = 0; seed < seeds; ++seed) {
    for (int t = 1; t <= 4; ++t) {
      out.emplace_back("T" + std::to_string(t) + " seed " + std::to_string(seed),
                       hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track);
    }
    const std::pair<const char*, hifes::sim::Script (*)(const hifes::sim::PaperTaskOptions&)> kinds[] = {
        {"stack of three", stack_of_three},
        {"two carriers", two_carriers},
        {"passing by", passing_by},
        {"into and out", into_and_out},
        {"T4 carried unseen", t4_carried_unseen}};
    for (const auto& [kind, make] : kinds)
      out.emplace_back(std::string(kind) + " seed " + std::to_string(seed),
                       hifes::sim::generate(make(po), seed).track);
  }
  return out;
}

/// A shipped track (examples/data) with the observer options the online tests stream it with.
struct ShippedStream {
  std::string name;
  Seq track;
  hifes::ObserverOptions options;
};

/// t1.csv .. t4.csv, each with the defaults, an evaluation after every frame, and the paper's method.
inline std::vector<ShippedStream> shipped_streams() {
  std::vector<ShippedStream> out;
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f);
    out.push_back({f, seq, {}});
    hifes::ObserverOptions every_frame;
    every_frame.period = 0.0;
    out.push_back({std::string(f) + ", every frame", seq, every_frame});
    hifes::ObserverOptions paper;
    paper.observe = hifes::ObserveOptions::paper();
    out.push_back({std::string(f) + ", the paper's method", seq, paper});
  }
  return out;
}

}  // namespace test
