// SPDX-License-Identifier: BSD-3-Clause
// The detection gate (infer/gate.hpp): false detections of a hidden object refused, and nothing
// changed where there are none; each rule alone; its parameters.
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/infer/gate.hpp>

#include <vector>

namespace {

using hifes::sim::Visibility;

/// @p seq with false detections of @p object added at @p count random frames where the truth
/// has it hidden inside something, each at a uniform random place over the table at least
/// 0.15 m from where the object really is.
hifes::TrackSequence<double> with_false_detections(const hifes::sim::Demonstration& d,
                                                   hifes::ObjectIndex object, int count, std::uint64_t seed,
                                                   std::vector<std::size_t>* frames = nullptr) {
  hifes::detail::Rng rng(seed * 7919 + 13);
  std::vector<std::size_t> hidden;
  for (std::size_t n = 0; n < d.track.frame_count(); ++n) {
    if (d.truth.visibility[object][n] == Visibility::InsideBox) hidden.push_back(n);
  }
  REQUIRE(hidden.size() > static_cast<std::size_t>(count) * 20);
  // One frame drawn from each of count equal slices of the hidden frames, single-frame
  // detections at least gate_isolation (1 s) apart: false positives, not a track.
  std::vector<std::size_t> pick;
  for (int i = 0; i < count; ++i) {
    const std::size_t lo = hidden.size() * static_cast<std::size_t>(i) / static_cast<std::size_t>(count);
    const std::size_t hi = hidden.size() * static_cast<std::size_t>(i + 1) / static_cast<std::size_t>(count);
    for (int attempt = 0; attempt < 100; ++attempt) {
      const std::size_t n =
          hidden[lo + static_cast<std::size_t>(rng.uniform() * static_cast<double>(hi - lo))];
      if (pick.empty() || d.track.time(n) - d.track.time(pick.back()) > 1.2) {
        pick.push_back(n);
        break;
      }
    }
  }
  REQUIRE(pick.size() == static_cast<std::size_t>(count));
  hifes::TrackSequence<double> out(d.track.object_names());
  for (const auto& p : d.track.places()) out.add_place(p.name, p.min, p.max);
  std::vector<hifes::Observation<double>> frame(d.track.object_count());
  for (std::size_t n = 0; n < d.track.frame_count(); ++n) {
    for (std::size_t k = 0; k < frame.size(); ++k) frame[k] = d.track.at(n, k);
    if (std::find(pick.begin(), pick.end(), n) != pick.end()) {
      // somewhere over the table, but not where the object really is (that would be no lie)
      Eigen::Vector3d p;
      do {
        p = Eigen::Vector3d(0.25 + 0.7 * rng.uniform(), -0.55 + 1.1 * rng.uniform(),
                            0.70 + 0.1 * rng.uniform());
      } while ((p - d.truth.position[object][n]).norm() < 0.15);
      frame[object] = hifes::Observation<double>::seen(p);
    }
    out.append_frame(d.track.time(n), frame);
  }
  if (frames) *frames = pick;
  return out;
}

}  // namespace

TEST_CASE("gate: T4 with single-frame false detections of the hidden penguin over 50 seeds",
          "[gate][extensions]") {
  int right = 0, right_without_gate = 0, dropped_true = 0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto d = hifes::sim::generate(hifes::sim::paper_task(4), seed);
    std::vector<std::size_t> injected;
    const auto noisy = with_false_detections(d, 0, 3, seed, &injected);
    const auto r = hifes::observe(noisy);
    INFO("seed " << seed << ": " << test::join(r.goal_strings()) << " " << test::join(r.usage_strings()));
    CHECK(test::matches_truth(r, d));
    right += test::matches_truth(r, d);
    // Every injected detection is in the report, with its frame; nothing is lost silently.
    for (std::size_t n : injected) {
      INFO("injected at frame " << n << " (" << noisy.time(n) << " s) " << noisy.at(n, 0).position.transpose()
                                << "; dropped " << r.gate.dropped.size());
      bool found = false;
      for (const auto& x : r.gate.dropped) found |= x.object == 0 && x.frame == n;
      CHECK(found);
    }
    for (const auto& x : r.gate.dropped)
      dropped_true += std::find(injected.begin(), injected.end(), x.frame) == injected.end();
    hifes::ObserveOptions off;
    off.gate = false;
    right_without_gate += test::matches_truth(hifes::observe(noisy, off), d);
  }
  CHECK(right == 50);
  CHECK(right_without_gate < 40);  // the paper's method alone is misled: the gate is what helps
  CHECK(dropped_true == 0);        // no true detection of the penguin was dropped
}

TEST_CASE("gate: without false detections the results are exactly those without the gate",
          "[gate][extensions]") {
  using Make = std::function<hifes::sim::Script(const hifes::sim::PaperTaskOptions&)>;
  const std::vector<Make> cases = {[](const auto& o) { return hifes::sim::paper_task(1, o); },
                                   [](const auto& o) { return hifes::sim::paper_task(2, o); },
                                   [](const auto& o) { return hifes::sim::paper_task(3, o); },
                                   [](const auto& o) { return hifes::sim::paper_task(4, o); },
                                   test::stack_of_three,
                                   test::two_carriers,
                                   test::passing_by,
                                   test::into_and_out};
  hifes::ObserveOptions off;
  off.gate = false;
  std::size_t dropped = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (double dropout : {0.0, 0.04}) {
      hifes::sim::PaperTaskOptions o;
      o.dropout = dropout;
      for (std::uint64_t seed = 0; seed < 25; ++seed) {
        const auto d = hifes::sim::generate(cases[c](o), seed);
        const auto with = hifes::observe(d.track), without = hifes::observe(d.track, off);
        INFO("case " << c << ", dropout " << dropout << ", seed " << seed);
        CHECK(with.goal_strings() == without.goal_strings());
        CHECK(with.usage_strings() == without.usage_strings());
        CHECK(with.events.size() == without.events.size());
        dropped += with.gate.dropped.size();
      }
    }
  }
  CHECK(dropped == 0);  // on these tracks the gate has nothing to drop
}

TEST_CASE("gate rules one by one: a speed spike, a coincident blob, an isolated blip", "[gate]") {
  // a rests at the origin, b at 0.5 m; both seen at 10 Hz for 6 s.
  const auto make = [](auto&& edit) {
    return test::frames({"a", "b"}, 60, 10.0, [&](int i, double) {
      std::vector<test::Obs> f{test::at(0, 0, 0.7), test::at(0.5, 0, 0.7)};
      edit(i, f);
      return f;
    });
  };
  hifes::Parameters p;
  hifes::GateReport rep;
  // Speed: a jumps 0.4 m for one frame (0.1 s): 4 m/s > gate_speed.
  (void)hifes::gate_detections(make([](int i, auto& f) {
                                 if (i == 20) f[0] = test::at(0.4, 0.2, 0.7);
                               }),
                               p, &rep);
  REQUIRE(rep.dropped.size() == 1);
  CHECK(rep.dropped[0].rule == hifes::GateRule::Speed);
  CHECK(rep.dropped[0].frame == 20);
  CHECK(rep.dropped[0].position.isApprox(Eigen::Vector3d(0.4, 0.2, 0.7)));
  // A real fast carry (a moves 0.1 m per frame, 1 m/s, for 2 s) is kept.
  rep = {};
  (void)hifes::gate_detections(
      make([](int i, auto& f) { f[0] = test::at(0.1 * std::clamp(i - 20, 0, 20), 0, 0.7); }), p, &rep);
  CHECK(rep.dropped.empty());
  // Coincide: a reported at b's centre (the tracker took b's blob), a's last position 0.5 m away.
  rep = {};
  (void)hifes::gate_detections(make([](int i, auto& f) {
                                 if (i >= 30 && i < 33) f[0] = test::at(0.5, 0.003, 0.7);
                               }),
                               p, &rep);
  REQUIRE(!rep.dropped.empty());
  CHECK(rep.dropped[0].rule == hifes::GateRule::Coincide);
  CHECK(rep.dropped[0].object == 0);
  // Blip: a unseen from 1 s on, except one frame at 3 s far from where it was last seen.
  rep = {};
  const auto blip = make([](int i, auto& f) {
    f[0] = i < 10 ? test::at(0, 0, 0.7) : i == 30 ? test::at(0.3, 0.3, 0.7) : test::gone();
  });
  const auto gated = hifes::gate_detections(blip, p, &rep);
  REQUIRE(rep.dropped.size() == 1);
  CHECK(rep.dropped[0].rule == hifes::GateRule::Blip);
  CHECK_FALSE(gated.at(30, 0).recognized);
  CHECK(gated.at(9, 0).recognized);  // everything else is untouched
  // The same glimpse where it was last seen (through a box's opening) is kept.
  rep = {};
  (void)hifes::gate_detections(
      make([](int i, auto& f) { f[0] = i < 10 || i == 30 ? test::at(0, 0, 0.7) : test::gone(); }), p, &rep);
  CHECK(rep.dropped.empty());
}

TEST_CASE("gate parameters are checked and can be set", "[gate]") {
  hifes::Parameters p;
  CHECK_THROWS_WITH(p.set("gate_speed", 0.0), Catch::Matchers::Contains("gate_speed must be in (0, 1000]"));
  CHECK_THROWS_WITH(p.set("gate_blip", -1.0), Catch::Matchers::Contains("gate_blip"));
  p.set("gate_speed", 1.5);
  CHECK(p.gate_speed == 1.5);
}
