// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The streams the online tests run through an Observer: every generated scenario kind with
// frame-outs and drop-outs, and the shipped tracks with the observer options they run under.
#include "scenarios.hpp"

#include <hifes/infer/observer.hpp>
#include <hifes/sim/paper_tasks.hpp>
#include <hifes/track/io.hpp>

#include <algorithm>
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

/// A cup at rest lifted out of view at 5 s, seen again at 65 s 0.4 m away (@p back 0), where it
/// was (1), or never (2); a plate slides 0.3 m at 20 s and again at 40 s, a dish stands apart;
/// 15 Hz, 75 s, 1 mm of noise. @p blink: the tracker misses the cup for a frame 0.2 s before it
/// goes (its last sighting then a run short enough for a blip, but not isolated before).
/// @p gone: the cup's first frame unseen; @p mid: the frame at 50 s.
inline Seq away_for_a_minute(int back, bool blink = false, std::size_t* gone = nullptr,
                             std::size_t* mid = nullptr) {
  using O = hifes::Observation<double>;
  Seq seq({"cup", "plate", "dish"});
  for (int i = 0; i <= 75 * 15; ++i) {
    const double t = i / 15.0;
    const std::uint64_t u = 3 * static_cast<std::uint64_t>(i);
    const Eigen::Vector3d noise(0.001 * hand_noise(u), 0.001 * hand_noise(u + 1), 0.0);
    const double slide = 0.3 * std::clamp(t - 20.0, 0.0, 1.0) + 0.3 * std::clamp(t - 40.0, 0.0, 1.0);
    const bool seen = (t < 5.0 && !(blink && i == 72)) || (t >= 65.0 && back < 2);
    const Eigen::Vector3d cup =
        (t >= 65.0 && back == 0 ? Eigen::Vector3d(0.4, 0.0, 0.75) : Eigen::Vector3d(0.0, 0.0, 0.75)) + noise;
    if (gone != nullptr && t < 5.0) *gone = seq.frame_count() + 1;
    if (mid != nullptr && t < 50.0) *mid = seq.frame_count();
    seq.append_frame(
        t, {seen ? O::seen(cup) : O::unseen(), O::seen(Eigen::Vector3d(1.0 + slide, 0.0, 0.75) + noise),
            O::seen(Eigen::Vector3d(2.0, 1.0, 0.75) + noise)});
  }
  return seq;
}

/// At 10 Hz, objects not in name order: a mug missed for a frame at 7.7 s, seen 0.2 s more and
/// then out of view until 50 s (back 0.5 m away); a bowl lifted onto a plate at 20 s, the plate
/// hidden under it from 21 s; an apple apart; 2 mm of noise, 120 s.
inline Seq bowl_on_plate_mug_away() {
  using O = hifes::Observation<double>;
  Seq seq({"zz-mug", "bowl", "apple", "plate"});
  for (int i = 0; i <= 1200; ++i) {
    const double t = i / 10.0;
    const auto noise = [&](std::uint64_t j) {
      const std::uint64_t u = 8 * static_cast<std::uint64_t>(i) + 2 * j;
      return Eigen::Vector3d(0.002 * hand_noise(u), 0.002 * hand_noise(u + 1), 0.0);
    };
    const double s = std::clamp(t - 20.0, 0.0, 1.0);
    const double lift = s > 0.0 && s < 1.0 ? 0.08 * (1.0 - std::abs(2.0 * s - 1.0)) : 0.0;
    const bool mug_seen = (t < 8.0 && i != 77) || t >= 50.0;
    seq.append_frame(
        t, {mug_seen ? O::seen(Eigen::Vector3d(t < 50.0 ? 0.2 : 0.7, 0.1, 0.75) + noise(0)) : O::unseen(),
            O::seen(Eigen::Vector3d(1.2 + 0.4 * s, 0.5, 0.75 + 0.04 * s + lift) + noise(1)),
            O::seen(Eigen::Vector3d(2.0, 1.2, 0.74) + noise(2)),
            t < 21.0 ? O::seen(Eigen::Vector3d(1.6, 0.5, 0.74) + noise(3)) : O::unseen()});
  }
  seq.add_place("table", Eigen::Vector3d(-1.0, -1.0, 0.6), Eigen::Vector3d(3.0, 2.0, 0.9));
  return seq;
}

}  // namespace test
