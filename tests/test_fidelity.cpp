// SPDX-License-Identifier: BSD-3-Clause
// Fidelity to the paper (docs/algorithm.md, "Departures from the paper"): the paper's method
// alone (ObserveOptions::paper(), --paper), one test per switch that fails if the switch stops
// working, Eq. 3 with partial occlusion and judged_frame, nesting dishes that are stacked and
// not covered, and a learned task that is always plannable.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/plan/tidy_problem.hpp>
#include <hifes/sim/paper_tasks.hpp>

#include <algorithm>
#include <functional>

using Facts = std::vector<std::string>;
using test::Bring;
using test::HandScene;

namespace {

using test::Outcome;
using test::outcome;

hifes::ObserveOptions without(const char* ext) {
  hifes::ObserveOptions o;
  REQUIRE(o.ext.set(ext, false));
  return o;
}

HandScene cover_scene() {
  HandScene sc;
  sc.bring = Bring::Over;
  sc.lower = "ball", sc.upper = "cup", sc.lower_height = 0.04, sc.upper_height = 0.08, sc.rise = 0.0;
  return sc;
}

HandScene into_scene() {
  HandScene sc;
  sc.bring = Bring::Into;
  sc.lower = "box", sc.upper = "toy", sc.lower_height = 0.12, sc.upper_height = 0.10,
  sc.visible_fraction = true;
  return sc;
}

const Outcome stacked{{"(at dish-green shelf)", "(on dish-orange dish-green)"},
                      {"(as-mat dish-green)", "(as-tray dish-green)"}};

}  // namespace

TEST_CASE("paper mode: the paper's method alone gives the paper's T1-T4 results", "[fidelity][paper]") {
  const auto paper = hifes::ObserveOptions::paper();
  CHECK(paper.is_paper());
  CHECK_FALSE(hifes::ObserveOptions{}.is_paper());
  CHECK_FALSE(paper.gate);
  CHECK_FALSE(paper.rules.k6);
  CHECK(paper.ext == hifes::Extensions::none());
  // The paper's setting: frame-outs as in its Fig. 5, a tracker that sees what is not hidden.
  hifes::sim::PaperTaskOptions opt;
  opt.dropout = 0.0;
  for (int task = 1; task <= 4; ++task) {
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const auto d = hifes::sim::generate(hifes::sim::paper_task(task, opt), seed);
      INFO("T" << task << " seed " << seed);
      CHECK(outcome(d.track, paper) == Outcome{d.truth.goals, d.truth.usages});
    }
  }
  const std::string dir = std::string(HIFES_SOURCE_DIR) + "/examples/data/";
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    INFO(f);
    const auto seq = hifes::read_track_file(dir + f);
    const auto p = outcome(seq, paper), d = outcome(seq);
    CHECK(p.goals == d.goals);
    // The shipped T2 has the orange dish missed for a frame beside the green one at 2.45 s: the
    // paper's K1 reads that as a hiding (a put-into, as-storage); k1_missed and k1_swap do not.
    if (std::string(f) == "t2.csv") {
      auto expect = d.usages;
      expect.push_back("(as-storage dish-green)");
      std::sort(expect.begin(), expect.end());
      CHECK(p.usages == expect);
    } else {
      CHECK(p.usages == d.usages);
    }
  }
}

TEST_CASE("paper mode gets these N-object demonstrations wrong, for the reasons docs/algorithm.md gives",
          "[fidelity][paper]") {
  const auto paper = hifes::ObserveOptions::paper();
  // A cover reads as a put-on (no cover reading in the paper): (on cup ball), as-mat of the ball.
  CHECK(outcome(test::hand_track(cover_scene()), paper).goals == Facts{"(at ball shelf)", "(on cup ball)"});
  // A put-into that leaves the toy partly visible: no hiding, so no BOX (Sec. V-C's limit).
  CHECK(outcome(test::hand_track(into_scene()), paper).goals == Facts{"(at box shelf)", "(at toy shelf)"});
  // The N-object scenarios without drop-outs: the paper's method gets these right too.
  hifes::sim::PaperTaskOptions clean;
  clean.dropout = 0.0;
  for (auto make : {test::stack_of_three, test::two_carriers, test::passing_by, test::into_and_out}) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const auto d = hifes::sim::generate(make(clean), seed);
      CHECK(outcome(d.track, paper) == Outcome{d.truth.goals, d.truth.usages});
    }
  }
}

TEST_CASE("every departure has a switch that works: turning it off changes the outcome where it matters",
          "[fidelity][switches]") {
  // covers: a cup turned over a ball is (in ball cup); without the reading, (on cup ball).
  const auto cover = test::hand_track(cover_scene());
  CHECK(outcome(cover).goals == Facts{"(at cup shelf)", "(in ball cup)"});
  CHECK(outcome(cover, without("covers")).goals == Facts{"(at ball shelf)", "(on cup ball)"});
  // partial_occlusion: a toy put partly into a box is (in toy box) only with the visible fractions read.
  const auto into = test::hand_track(into_scene());
  CHECK(outcome(into).goals == Facts{"(at box shelf)", "(in toy box)"});
  CHECK(outcome(into, without("partial-occlusion")).goals == Facts{"(at box shelf)", "(at toy shelf)"});
  // judged_frame: the toy missed as it comes to rest in the box; Eq. 3 read at the next known frame.
  for (double hz : {15.0, 30.0}) {
    auto sc = into_scene();
    sc.hz = hz, sc.miss_at_stop = true;
    const auto missed = test::hand_track(sc);
    INFO(hz << " Hz");
    CHECK(outcome(missed).goals == Facts{"(at box shelf)", "(in toy box)"});
    CHECK(outcome(missed, without("judged-frame")).goals == Facts{"(at box shelf)", "(at toy shelf)"});
  }
  // co_movement_as_printed: the formula as printed says two objects moving alike do not co-move.
  const hifes::Parameters p;
  const Eigen::Vector3d v(0.3, 0, 0), w(0.31, 0, 0);
  CHECK(hifes::co_movement_of(v, w, p) == hifes::CoMovement::Yes);
  CHECK(hifes::co_movement_of(v, w, p, true) == hifes::CoMovement::No);
  // moves_away: a relation of two objects that stay visible while carried ends on an S_C flicker
  // without it (at least one of 20 generated cups on a visible tray), never with it.
  int ended_without = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto s = test::stack_of_three();
    s.objects = {{"cup-blue", hifes::sim::Shape::Cup, 0.05, 0.09, {0.55, -0.25, 0.745}},
                 {"tray-big", hifes::sim::Shape::Dish, 0.12, 0.02, {0.55, 0.20, 0.71}}};
    s.actions = {test::put_on("cup-blue", "tray-big", 1.0, 2.5),
                 test::move("tray-big", {0.60, 1.15, 1.01}, 5.0, 4.0)};
    s.duration = 11.0;
    s.tracker.frame_outs.clear();
    s.tracker.visible_fraction = true;
    const auto d = hifes::sim::generate(s, seed);
    CHECK(outcome(d.track).goals == d.truth.goals);
    ended_without += outcome(d.track, without("moves-away")).goals != d.truth.goals;
  }
  CHECK(ended_without > 0);
  // late_hiding: a careful hand (7 s to bring the dish over): its speed falls below v_thr a
  // moment before it covers the lower one, so at the stop both are still seen.
  for (double hz : {10.0, 15.0}) {
    INFO(hz << " Hz, a careful hand");
    test::HandScene careful;
    careful.hz = hz, careful.come = 7.0, careful.carry = false, careful.duration = 11.0;
    const auto seq = test::hand_track(careful);
    CHECK(outcome(seq).goals == Facts{"(at dish-green table)", "(on dish-orange dish-green)"});
    CHECK(outcome(seq, without("late-hiding")).goals ==
          Facts{"(at dish-green table)", "(at dish-orange table)"});
  }
  // k1_above: a plate on a tray vanishes under the bowl coming down on it; the tray under it is
  // nearer, but cannot hide it from above. hidden_load: then carried, the hidden plate moves with
  // the bowl and the bowl with the tray: the tray carried it (as-tray).
  for (double hz : {10.0, 30.0}) {
    INFO(hz << " Hz");
    test::StackScene st;
    st.hz = hz, st.bottom_seen = true, st.carry = true;
    const auto tray = test::stack_track({"tray", "plate", "bowl"}, st);
    const Facts usages{"(as-mat plate)", "(as-mat tray)", "(as-tray plate)", "(as-tray tray)"};
    CHECK(outcome(tray).goals == Facts{"(at tray shelf)", "(on bowl plate)", "(on plate tray)"});
    CHECK(outcome(tray).usages == usages);
    CHECK(outcome(tray, without("k1-above")).goals ==
          Facts{"(at tray shelf)", "(on bowl tray)", "(on plate tray)"});
    CHECK(outcome(tray, without("hidden-load")).usages == Facts(usages.begin(), usages.end() - 1));
  }
}

TEST_CASE("switches of K1 and K4's extensions: each changes what its rule fills",
          "[fidelity][switches][knowledge]") {
  using test::at;
  using test::gone;
  const auto fill = [](const test::Seq& seq, const char* ext,
                       std::function<bool(const hifes::InferenceState&)> probe,
                       const char* also_off = nullptr) {
    hifes::Extensions x;
    if (also_off != nullptr)
      REQUIRE(x.set(also_off, false));  // isolate the switch from one that would cover for it
    auto on = hifes::make_inference_state(seq, {}, x);
    hifes::run_knowledge(on);
    REQUIRE(x.set(ext, false));
    auto off = hifes::make_inference_state(seq, {}, x);
    hifes::run_knowledge(off);
    return std::make_pair(probe(on), probe(off));
  };
  // k1_bridge: a comes down onto b; a is missed for 2 frames (both unseen), then a is seen and b not.
  const auto bridge = test::frames({"a", "b"}, 30, 15.0, [](int i, double) {
    const bool gap = i == 10 || i == 11;
    return std::vector<test::Obs>{gap ? gone() : at(0.02, 0, 0.73), i >= 10 ? gone() : at(0, 0, 0.71)};
  });
  const auto b = fill(
      bridge, "k1_bridge",
      [](const hifes::InferenceState& s) { return s.states.pair(0, 1).hierarchy[15].is_one_way(0); },
      "k1_held");
  CHECK(b.first);
  CHECK_FALSE(b.second);
  // k1_held: b (still) is missed from frame 6 on, while a is still Far; a then comes over it.
  const auto held = test::frames({"a", "b"}, 30, 15.0, [](int i, double) {
    return std::vector<test::Obs>{at(i < 10 ? 0.3 - 0.03 * i : 0.0, 0, 0.73),
                                  i >= 6 ? gone() : at(0, 0, 0.71)};
  });
  const auto h = fill(held, "k1_held", [](const hifes::InferenceState& s) {
    return s.states.pair(0, 1).hierarchy[15].is_one_way(0);
  });
  CHECK(h.first);
  CHECK_FALSE(h.second);
  // k1_missed: b missed for 2 frames beside a is no hiding.
  const auto missed = test::frames({"a", "b"}, 30, 15.0, [](int i, double) {
    return std::vector<test::Obs>{at(0.05, 0, 0.71), i == 10 || i == 11 ? gone() : at(0, 0, 0.71)};
  });
  const auto m = fill(missed, "k1_missed", [](const hifes::InferenceState& s) {
    return s.states.pair(0, 1).hierarchy[10].is_one_way();
  });
  CHECK_FALSE(m.first);
  CHECK(m.second);
  // k1_swap: b (the box) missed for one frame while a (the penguin) goes into it.
  const auto swap = test::frames({"a", "b"}, 30, 15.0, [](int i, double) {
    return std::vector<test::Obs>{i >= 11 ? gone() : at(0.03, 0, 0.76), i == 10 ? gone() : at(0, 0, 0.76)};
  });
  const auto w = fill(
      swap, "k1_swap",
      [](const hifes::InferenceState& s) { return s.states.pair(0, 1).hierarchy[10].is_one_way(0); },
      "k1_missed");
  CHECK_FALSE(w.first);
  CHECK(w.second);
  // k4_through: missed for 2 frames in mid-motion, 4 cm apart (< a_disp): Yes with it, No without.
  const auto through = test::frames({"a"}, 30, 15.0, [](int i, double t) {
    return std::vector<test::Obs>{i == 10 || i == 11 ? gone() : at(0.3 * t, 0, 0.71)};
  });
  const auto k4 = fill(through, "k4_through", [](const hifes::InferenceState& s) {
    return s.states.object(0).movement[10] == hifes::Movement::Yes;
  });
  CHECK(k4.first);
  CHECK_FALSE(k4.second);
}

TEST_CASE("transient relations: one ended within gap_max shows no usage, unless switched off",
          "[fidelity][switches]") {
  // a comes onto b and rests 0.6 s, then leaves: b hidden 0.75 s; the relation lasts < gap_max.
  const auto seq = test::frames({"a", "b"}, 60, 15.0, [](int, double t) {
    const double x = t < 1.0 ? 0.3 * (1.0 - t) : t < 1.6 ? 0.0 : std::min(0.3, 0.3 * (t - 1.6));
    return std::vector<test::Obs>{test::at(x, 0, 0.73),
                                  t >= 0.9 && t < 1.65 ? test::gone() : test::at(0, 0, 0.71)};
  });
  hifes::ObserveOptions o;
  const auto with = hifes::observe(seq, o);
  bool transient = false;
  for (const auto& r : with.task.relations) transient |= r.transient;
  CHECK(transient);
  CHECK(with.usage_strings().empty());
  o.ext.transient = false;
  CHECK_FALSE(hifes::observe(seq, o).usage_strings().empty());
}

TEST_CASE("Eq. 3 with partial occlusion: a toy put partly into a box, 10 to 60 Hz", "[fidelity][eq3]") {
  for (double hz : {10.0, 15.0, 30.0, 60.0}) {
    for (bool missed : {false, true}) {
      auto sc = into_scene();
      sc.hz = hz, sc.miss_at_stop = missed;
      const auto r = hifes::observe(test::hand_track(sc));
      INFO(hz << " Hz, missed at the stop: " << missed);
      CHECK(r.goal_strings() == Facts{"(at box shelf)", "(in toy box)"});
      CHECK(r.usage_strings() == Facts{"(as-container box)", "(as-storage box)"});
      bool box = false;
      for (const auto& e : r.events)
        box |= e.type == hifes::EventType::Box && e.object == 1 && e.other == std::optional<std::size_t>(0);
      CHECK(box);
    }
  }
  // The carried box set down with the toy partly in it is not a new put-into (nor the toy a put-on).
  auto sc = into_scene();
  const auto r = hifes::observe(test::hand_track(sc));
  int events = 0;
  for (const auto& e : r.events)
    events += e.type == hifes::EventType::Box || e.type == hifes::EventType::Load;
  CHECK(events == 1);
}

TEST_CASE("nesting dishes 2-10 mm apart are stacked, not covered, and plannable", "[fidelity][nesting]") {
  // Hand-written: 10 to 60 Hz, dishes 2 and 3 cm tall.
  for (double hz : {10.0, 15.0, 30.0, 60.0}) {
    for (double height : {0.02, 0.03}) {
      for (double rise : {0.002, 0.004, 0.006, 0.008, 0.010}) {
        HandScene sc;
        sc.hz = hz, sc.lower_height = sc.upper_height = height, sc.rise = rise;
        INFO(hz << " Hz, " << height << " m dishes, resting " << rise << " m higher");
        CHECK(outcome(test::hand_track(sc)) == stacked);
      }
    }
  }
  // Generated, 20 seeds, with drop-outs: (on upper lower), as-mat of the lower, and a valid plan.
  const auto domain = hifes::tidy_domain();
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto s = hifes::sim::paper_task(2);
    const double rise = 0.002 + 0.0004 * static_cast<double>(seed);  // 2 to 9.6 mm
    for (auto& a : s.actions) {
      if (a.kind == hifes::sim::ActionKind::PutOn) a.sink = 0.02 - rise;
    }
    const auto d = hifes::sim::generate(s, seed);
    INFO("seed " << seed << ", rise " << rise);
    REQUIRE(d.truth.goals == stacked.goals);
    const auto r = hifes::observe(d.track, {hifes::parameters_for(d.track), {}});
    CHECK(Outcome{r.goal_strings(), r.usage_strings()} == stacked);
    const auto problem = hifes::tidy_problem(r, d.track, hifes::first_frame_state(r, d.track));
    const auto task = hifes::plan::ground(domain, problem);
    CHECK_FALSE(hifes::why_unplannable(task, r).has_value());
    const auto plan = hifes::plan::astar(task);
    REQUIRE(plan.status == hifes::plan::PlanStatus::Solved);
    CHECK(hifes::plan::validate(task, plan.plan).valid);
    CHECK(plan.plan.size() == 5);  // the paper's R2
  }
}

TEST_CASE("a learned goal no action can reach is reported with the usage it needs", "[fidelity][plannable]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t2.csv");
  auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto domain = hifes::tidy_domain();
  CHECK_FALSE(
      hifes::why_unplannable(
          hifes::plan::ground(domain, hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq))), r)
          .has_value());
  r.task.usages.clear();  // as if the demonstration had shown no as-mat
  const auto why = hifes::why_unplannable(
      hifes::plan::ground(domain, hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq))), r);
  REQUIRE(why.has_value());
  CHECK(why->find("(on dish-orange dish-green)") != std::string::npos);
  CHECK(why->find("needs (as-mat dish-green)") != std::string::npos);
}
