// SPDX-License-Identifier: BSD-3-Clause
// Goals and usages from events (infer/goals.hpp): learn_task() on hand-written tracks at several
// rates, with the events observe() found and with some of them taken away or moved.
#include "hand_tracks.hpp"
#include "helpers.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace {

using Facts = std::vector<std::string>;

// The goal and usage facts of @p task over the objects of @p r.
std::pair<Facts, Facts> facts_of(const hifes::ObserveResult& r, const hifes::LearnedTask& task) {
  hifes::ObserveResult x;
  x.objects = r.objects;
  x.task = task;
  return {x.goal_strings(), x.usage_strings()};
}

test::HandScene into_box(double hz) {
  test::HandScene sc;
  sc.hz = hz;
  sc.bring = test::Bring::Into;
  sc.lower = "box", sc.lower_height = 0.10;
  sc.upper = "toy", sc.upper_height = 0.04;
  sc.visible_fraction = true;
  return sc;
}

std::vector<hifes::Event> without(std::vector<hifes::Event> events, hifes::EventType type) {
  events.erase(
      std::remove_if(events.begin(), events.end(), [&](const hifes::Event& e) { return e.type == type; }),
      events.end());
  return events;
}

}  // namespace

TEST_CASE("learn_task on observe()'s own state and events gives observe()'s task, at 10 to 30 Hz",
          "[goals]") {
  for (double hz : {10.0, 15.0, 30.0}) {
    test::HandScene stack;
    stack.hz = hz;
    for (const auto& sc : {stack, into_box(hz)}) {
      INFO(sc.lower << " at " << hz << " Hz");
      const auto seq = test::hand_track(sc);
      const auto r = hifes::observe(seq);
      const auto t = hifes::learn_task(r.state, r.events, seq.places());
      CHECK(facts_of(r, t).first == r.goal_strings());
      CHECK(facts_of(r, t).second == r.usage_strings());
      CHECK(t.relations.size() == r.task.relations.size());
    }
  }
}

TEST_CASE("a LOAD gives (on k j) and as-mat, carried together as-tray, and without it both are at the shelf",
          "[goals]") {
  for (double hz : {10.0, 30.0}) {
    INFO(hz << " Hz");
    test::HandScene sc;
    sc.hz = hz;
    const auto seq = test::hand_track(sc);
    const auto r = hifes::observe(seq);
    REQUIRE(r.goal_strings() == Facts{"(at dish-green shelf)", "(on dish-orange dish-green)"});
    CHECK(r.usage_strings() == Facts{"(as-mat dish-green)", "(as-tray dish-green)"});
    REQUIRE(r.task.relations.size() == 1);
    CHECK(r.task.relations[0].carried_frame.has_value());  // the tray usage came from the carry
    const auto [goals, usages] =
        facts_of(r, hifes::learn_task(r.state, without(r.events, hifes::EventType::Load), seq.places()));
    CHECK(goals == Facts{"(at dish-green shelf)", "(at dish-orange shelf)"});
    CHECK(usages.empty());
  }
}

TEST_CASE(
    "a BOX gives (in k j) and as-storage, carried together as-container, and without it both are at the "
    "shelf",
    "[goals]") {
  for (double hz : {10.0, 30.0}) {
    INFO(hz << " Hz");
    const auto seq = test::hand_track(into_box(hz));
    const auto r = hifes::observe(seq);
    REQUIRE(r.goal_strings() == Facts{"(at box shelf)", "(in toy box)"});
    CHECK(r.usage_strings() == Facts{"(as-container box)", "(as-storage box)"});
    const auto [goals, usages] =
        facts_of(r, hifes::learn_task(r.state, without(r.events, hifes::EventType::Box), seq.places()));
    CHECK(goals == Facts{"(at box shelf)", "(at toy shelf)"});
    CHECK(usages.empty());
  }
}
