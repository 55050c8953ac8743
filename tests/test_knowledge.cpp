// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <hifes/sim/script_io.hpp>

#include <algorithm>
#include <sstream>

using hifes::CoMovement;
using hifes::Distance;
using hifes::Hierarchy;
using hifes::Movement;
using hifes::Source;
using test::at;
using test::gone;

namespace {

hifes::InferenceState state_of(const test::Seq& s) {
  return hifes::make_inference_state(s, hifes::Parameters{});
}

/// Two objects at 10 Hz: a rests at x = 0; b rests at 0.05 (Near). b is unseen in frames
/// [from, to) and a is unseen in frames [a_from, a_to).
test::Seq near_pair(int frames, int from, int to, int a_from = -1, int a_to = -1) {
  return test::frames({"a", "b"}, frames, 10.0, [&](int i, double) {
    return std::vector<test::Obs>{i >= a_from && i < a_to ? gone() : at(0, 0, 0.7),
                                  i >= from && i < to ? gone() : at(0.05, 0, 0.7)};
  });
}

}  // namespace

TEST_CASE("K1: b vanishing right after being Near a gives One-way(a) until b appears again",
          "[knowledge][k1]") {
  auto s = state_of(near_pair(30, 10, 20));
  CHECK(hifes::apply_k1(s));
  const auto& h = s.states.pair(0, 1).hierarchy;
  CHECK(h[9] == Hierarchy::independent());
  for (std::size_t n = 10; n < 20; ++n) {
    CHECK(h[n].is_one_way(0));
    CHECK(h.source(n) == Source::K1);
    CHECK(s.occluder[1][n] == 0);
  }
  CHECK(h[20] == Hierarchy::independent());
  CHECK_FALSE(hifes::apply_k1(s));  // a second pass changes nothing
}

TEST_CASE("K1: a vanishing shorter than gap_max that ends with b seen again is a missed detection",
          "[knowledge][k1]") {
  // b is missed for 3 frames (0.3 s < gap_max 0.5 s) beside a: no hiding, so nothing for Eq. 3 to read.
  auto s = state_of(near_pair(30, 10, 13));
  hifes::run_knowledge(s);
  for (std::size_t n = 10; n < 13; ++n) {
    CHECK(s.states.pair(0, 1).hierarchy[n] == Hierarchy::unknown());
    CHECK(s.occluder[1][n] == hifes::no_object);
  }
  // 6 frames (0.6 s > gap_max): the paper's K1 reading, One-way(a) over the whole run.
  auto t = state_of(near_pair(30, 10, 16));
  hifes::run_knowledge(t);
  for (std::size_t n = 10; n < 16; ++n) CHECK(t.states.pair(0, 1).hierarchy[n].is_one_way(0));
}

TEST_CASE("six objects: a dish missed for a frame as it stops beside another is not put into it",
          "[knowledge][events]") {
  // Found by the 6-object timeline: at seed 3, dish-green (carrying the smaller dish-orange, both
  // in view) is missed as it stops on the shelf; K1 read that as dish-orange hiding it, and Eq. 3
  // then gave (in dish-green dish-orange).
  std::istringstream script(R"(# hifes-script 1
duration 16
rate 15
view 0.1 -0.8 0.5 1.2 1.8 1.8
place table 0.25 -0.55 0.65 0.95 0.55 0.95
place shelf 0.30 0.85 0.95 0.95 1.55 1.30
object red-penguin toy 0.04 0.10 0.55 0.20 0.75
object orange-box box 0.09 0.12 0.55 -0.15 0.76
object dish-green dish 0.10 0.02 0.40 0.35 0.71
object dish-orange dish 0.08 0.02 0.70 0.35 0.71
object cup-blue cup 0.04 0.09 0.80 -0.40 0.745
object dish-far dish 0.08 0.02 0.35 -0.45 0.71
put-into 1.0 2.5 red-penguin orange-box
put-on 4.0 2.0 dish-orange dish-green
move 7.0 3.0 orange-box 0.60 1.15 1.06
move 11.0 3.0 dish-green 0.45 1.10 1.01
)");
  const auto d = hifes::sim::generate(hifes::sim::read_script(script), 3);
  const auto r = hifes::observe(d.track);
  const auto goals = r.goal_strings();
  CHECK(std::find(goals.begin(), goals.end(), "(in dish-green dish-orange)") == goals.end());
  CHECK(std::find(goals.begin(), goals.end(), "(in red-penguin orange-box)") != goals.end());
  CHECK(std::find(goals.begin(), goals.end(), "(at dish-green shelf)") != goals.end());
}

TEST_CASE("K1: nothing when the pair was Far before the vanishing", "[knowledge][k1]") {
  const auto seq = test::frames({"a", "b"}, 30, 10.0, [](int i, double) {
    return std::vector<test::Obs>{at(0, 0, 0.7), i >= 10 && i < 20 ? gone() : at(0.5, 0, 0.7)};
  });
  auto s = state_of(seq);
  CHECK_FALSE(hifes::apply_k1(s));
  CHECK(s.states.pair(0, 1).hierarchy[12] == Hierarchy::unknown());
}

TEST_CASE("K1 with N objects: the nearest Near object is the one occluder", "[knowledge][k1]") {
  // c vanishes; a (0.10 m away) and b (0.04 m away) were both Near: b hides it, a does not.
  const auto seq = test::frames({"a", "b", "c"}, 20, 10.0, [](int i, double) {
    return std::vector<test::Obs>{at(0.10, 0, 0.7), at(0, 0.04, 0.7), i >= 10 ? gone() : at(0, 0, 0.7)};
  });
  auto s = state_of(seq);
  hifes::run_knowledge(s);
  CHECK(s.states.pair(1, 2).hierarchy[12].is_one_way(1));
  CHECK(s.states.pair(0, 2).hierarchy[12] == Hierarchy::unknown());
  for (std::size_t n = 10; n < 20; ++n) CHECK(s.occluder[2][n] == 1);
}

TEST_CASE("K2: both unseen after One-way keeps One-way (the front's detection failed)", "[knowledge][k2]") {
  auto s = state_of(near_pair(30, 10, 30, 15, 20));
  hifes::apply_k1(s);
  const auto& h = s.states.pair(0, 1).hierarchy;
  CHECK(h[15] == Hierarchy::unknown());  // K1 alone stops where a vanishes too
  CHECK(hifes::apply_k2(s));
  for (std::size_t n = 15; n < 20; ++n) {
    CHECK(h[n].is_one_way(0));
    CHECK(h.source(n) == Source::K2);
  }
}

TEST_CASE("K3: One-way after Near keeps the pair Near", "[knowledge][k3]") {
  auto s = state_of(near_pair(30, 10, 30));
  hifes::apply_k1(s);
  CHECK(s.states.pair(0, 1).distance[12] == Distance::Unknown);
  CHECK(hifes::apply_k3(s));
  for (std::size_t n = 10; n < 30; ++n) {
    CHECK(s.states.pair(0, 1).distance[n] == Distance::Near);
    CHECK(s.states.pair(0, 1).distance.source(n) == Source::K3);
  }
}

TEST_CASE("K1 -> K2 -> K1: the hiding continues across frames where both are missed, without K3",
          "[knowledge][k1][k3]") {
  // b hidden from 10 on; a missed at 15..16 (K2); a seen again at 17: K1 continues ("until the
  // occluded target appears again"), whether or not K3 kept the pair Near.
  hifes::KnowledgeSwitches without_k3;
  without_k3.k3 = false;
  auto off = state_of(near_pair(30, 10, 30, 15, 17));
  hifes::run_knowledge(off, without_k3);
  CHECK(off.states.pair(0, 1).hierarchy[16].is_one_way(0));
  CHECK(off.states.pair(0, 1).hierarchy.source(16) == Source::K2);
  CHECK(off.states.pair(0, 1).hierarchy[20].is_one_way(0));
  CHECK(off.states.pair(0, 1).hierarchy.source(20) == Source::K1);
  CHECK(off.states.pair(0, 1).distance[20] == Distance::Unknown);  // only K3 writes it
  CHECK(off.states.pair(0, 1).distance.source(20) == Source::Unknown);
  auto on = state_of(near_pair(30, 10, 30, 15, 17));
  hifes::run_knowledge(on);
  CHECK(on.states.pair(0, 1).hierarchy[20].is_one_way(0));
  CHECK(on.states.pair(0, 1).hierarchy.source(20) == Source::K1);
  CHECK(on.states.pair(0, 1).distance.source(20) == Source::K3);
}

TEST_CASE("K4: a gap with no occluder is movement by the displacement across it", "[knowledge][k4]") {
  // a rests at 0 then is missed for 2 s; it comes back either at 0.01 (stayed) or at 1.0 (moved).
  for (const double back : {0.01, 1.0}) {
    const auto seq = test::frames({"a"}, 60, 10.0, [&](int i, double) {
      return std::vector<test::Obs>{i < 20 ? at(0, 0, 0.7) : i < 40 ? gone() : at(back, 0, 0.7)};
    });
    auto s = state_of(seq);
    hifes::estimate_positions(s);
    CHECK(hifes::apply_k4(s));
    const auto& m = s.states.object(0).movement;
    for (std::size_t n = 20; n < 40; ++n) {
      CHECK(m[n] == (back > 0.5 ? Movement::Yes : Movement::No));
      CHECK(m.source(n) == Source::K4);
    }
  }
}

TEST_CASE("K4: never across a gap in which something hides the object, nor an open end", "[knowledge][k4]") {
  auto s = state_of(near_pair(40, 10, 20));
  hifes::apply_k1(s);  // a hides b over the gap
  hifes::estimate_positions(s);
  CHECK_FALSE(hifes::apply_k4(s));
  CHECK(s.states.object(1).movement[15] == Movement::Unknown);
  auto open = state_of(test::frames(
      {"a"}, 20, 10.0, [](int i, double) { return std::vector<test::Obs>{i < 10 ? at(0, 0, 0) : gone()}; }));
  hifes::estimate_positions(open);
  CHECK_FALSE(hifes::apply_k4(open));
}

TEST_CASE("K5: a hidden object moves with its occluder once the occluder has settled", "[knowledge][k5]") {
  // b is hidden under a from frame 10; a rests until 20, then carries it 1 m by frame 40.
  const auto seq = test::frames({"a", "b"}, 50, 10.0, [](int i, double) {
    const double x = i < 20 ? 0.0 : i < 40 ? (i - 20) * 0.05 : 1.0;
    return std::vector<test::Obs>{at(x, 0, 0.72), i >= 10 ? gone() : at(0.0, 0.0, 0.7)};
  });
  auto s = state_of(seq);
  hifes::apply_k1(s);
  hifes::apply_k3(s);
  hifes::estimate_positions(s);
  CHECK(hifes::apply_k5(s));
  const auto& mb = s.states.object(1).movement;
  const auto& ma = s.states.object(0).movement;
  const auto& c = s.states.pair(0, 1).co_movement;
  for (std::size_t n = 10; n < 50; ++n) {
    INFO("frame " << n);
    CHECK(mb[n] == ma[n]);
    CHECK(mb.source(n) == Source::K5);
    CHECK(c[n] == (ma[n] == Movement::Yes ? CoMovement::Yes : CoMovement::Unknown));
  }
}

TEST_CASE("K5: an occluder that never moves away leaves the hidden object still", "[knowledge][k5]") {
  auto s = state_of(near_pair(40, 10, 40));
  hifes::apply_k1(s);
  hifes::estimate_positions(s);
  CHECK(hifes::apply_k5(s));
  for (std::size_t n = 10; n < 40; ++n) CHECK(s.states.object(1).movement[n] == Movement::No);
}

TEST_CASE("K5: nothing is filled while the occluder is still coming to rest", "[knowledge][k5]") {
  // a comes down onto b and hides it at frame 10 while still moving; it rests from frame 14.
  const auto seq = test::frames({"a", "b"}, 30, 10.0, [](int i, double) {
    const double z = i < 14 ? 0.72 + 0.02 * (14 - i) : 0.72;
    return std::vector<test::Obs>{at(0, 0, z), i >= 10 ? gone() : at(0, 0, 0.70)};
  });
  auto s = state_of(seq);
  hifes::run_knowledge(s);
  const auto& ma = s.states.object(0).movement;
  std::size_t settle = 10;
  while (ma[settle] != Movement::No) ++settle;
  CHECK(settle > 10);
  for (std::size_t n = 10; n < settle; ++n) CHECK(s.states.object(1).movement[n] == Movement::Unknown);
  CHECK(s.states.object(1).movement[settle] == Movement::No);
}

TEST_CASE("passes never overwrite an observed value", "[knowledge]") {
  const auto seq = test::frames({"a", "b", "c"}, 80, 15.0, [](int i, double t) {
    return std::vector<test::Obs>{at(0.02 * t, 0, 0.7),
                                  i % 7 == 3 || (i > 30 && i < 50) ? gone() : at(0.05, 0, 0.7),
                                  i % 5 == 1 ? gone() : at(0.3 * t, 0.04, 0.7)};
  });
  auto s = state_of(seq);
  const auto before = s.states;
  hifes::run_knowledge(s);
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      if (!before.object(k).movement.is_unknown(n)) {
        CHECK(s.states.object(k).movement[n] == before.object(k).movement[n]);
        CHECK(s.states.object(k).movement.source(n) == Source::Observed);
      }
    }
  }
  for (std::size_t p = 0; p < before.pair_count(); ++p) {
    for (std::size_t n = 0; n < seq.frame_count(); ++n) {
      const auto b = before.pair_at(p);
      const auto a = s.states.pair_at(p);
      if (!b.distance.is_unknown(n)) CHECK(a.distance[n] == b.distance[n]);
      if (!b.co_movement.is_unknown(n)) CHECK(a.co_movement[n] == b.co_movement[n]);
      if (!b.hierarchy.is_unknown(n)) CHECK(a.hierarchy[n] == b.hierarchy[n]);
    }
  }
}

TEST_CASE("fixpoint rounds: 1 with nothing to fill, 2 for a hiding, 3 for a frame-out over a stack",
          "[knowledge][fixpoint]") {
  auto all_seen = state_of(test::frames({"a", "b"}, 20, 10.0, [](int, double t) {
    return std::vector<test::Obs>{at(t, 0, 0), at(0, t, 0)};
  }));
  CHECK(hifes::run_knowledge(all_seen).rounds == 1);

  auto hidden = state_of(near_pair(40, 10, 40));
  const auto r = hifes::run_knowledge(hidden);
  CHECK(r.rounds == 2);      // round 1 fills, round 2 finds nothing
  CHECK(r.filled[0] == 30);  // K1
  CHECK(r.filled[2] == 30);  // K3
  CHECK(r.filled[4] == 30);  // K5

  // c hides b, b hides a (a stack), then everything is carried through a frame-out. Round 1: K4
  // fills c; K5 visits pair a~b before b~c, so it fills b from c but a not yet. Round 2: K5 fills
  // a from b. Round 3 changes nothing.
  const auto stack = test::frames({"a", "b", "c"}, 80, 10.0, [](int i, double) {
    const double x = i < 30 ? 0.0 : i < 60 ? (i - 30) * 0.03 : 0.9;
    const bool out = i >= 40 && i < 50;
    return std::vector<test::Obs>{i >= 10 ? gone() : at(x, 0, 0.70), i >= 20 || out ? gone() : at(x, 0, 0.72),
                                  out ? gone() : at(x, 0, 0.74)};
  });
  auto st = state_of(stack);
  const auto rs = hifes::run_knowledge(st);
  CHECK(rs.rounds == 3);
  CHECK(st.states.object(0).movement[45] == Movement::Yes);
  CHECK(st.states.object(0).movement.source(45) == Source::K5);
  CHECK(st.states.object(2).movement.source(45) == Source::K4);
  const auto again = hifes::run_knowledge(st);
  CHECK(again.rounds == 1);  // a fixpoint is a fixpoint
}
