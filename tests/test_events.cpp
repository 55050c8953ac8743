// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

using hifes::CoMovement;
using hifes::Distance;
using hifes::Hierarchy;
using hifes::Movement;
using hifes::Source;

namespace {
hifes::Timeline<Movement> movement(const std::string& code) {  // Y, N, ? per frame
  hifes::Timeline<Movement> m(code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    if (code[i] == 'Y') m.observe(i, Movement::Yes);
    if (code[i] == 'N') m.observe(i, Movement::No);
  }
  return m;
}
}  // namespace

TEST_CASE("Eq. 1: starts are No -> Yes and stops Yes -> No between consecutive frames", "[events][eq1]") {
  const auto m = movement("NNYYYNN?YN?NYY");
  CHECK(hifes::start_frames(m) == std::vector<std::size_t>{2, 12});
  CHECK(hifes::stop_frames(m) == std::vector<std::size_t>{5, 9});
  CHECK(hifes::start_frames(movement("")).empty());
  CHECK(hifes::stop_frames(movement("Y")).empty());
}

TEST_CASE("Eq. 2 and Eq. 3 as set definitions", "[events][eq2][eq3]") {
  hifes::PairStates p{hifes::ObjectPair::of(0, 1), hifes::Timeline<Distance>(3),
                      hifes::Timeline<CoMovement>(3), hifes::Timeline<Hierarchy>(3)};
  p.distance.observe(2, Distance::Near);
  p.hierarchy.observe(2, Hierarchy::one_way(0));
  // S_C(T_{n-1}) Unknown: != Yes
  CHECK(hifes::is_load(p, 0, 2));  // 0 stops in front: 0 put ON 1
  CHECK_FALSE(hifes::is_box(p, 0, 2));
  CHECK(hifes::is_box(p, 1, 2));  // 1 stops behind 0: 1 put INTO 0
  CHECK_FALSE(hifes::is_load(p, 1, 2));
  p.co_movement.observe(1, CoMovement::No);
  CHECK(hifes::is_load(p, 0, 2));
  p.co_movement.observe(1, CoMovement::Yes);  // carried together: not a new load
  CHECK_FALSE(hifes::is_load(p, 0, 2));
  CHECK_FALSE(hifes::is_box(p, 1, 2));
  p.co_movement.observe(1, CoMovement::Unknown);
  p.distance.observe(2, Distance::Far);
  CHECK_FALSE(hifes::is_load(p, 0, 2));
  p.distance.observe(2, Distance::Near);
  p.hierarchy.observe(2, Hierarchy::independent());
  CHECK_FALSE(hifes::is_load(p, 0, 2));
  CHECK_FALSE(hifes::is_load(p, 0, 0));  // no previous frame
}

TEST_CASE("extract_events: a dish put on another and a toy put into a box", "[events]") {
  using test::at;
  using test::gone;
  // 10 Hz: a rests at x=0; b comes from x=0.5 to rest on a (hiding it) by frame 20.
  const auto seq = test::frames({"a", "b"}, 40, 10.0, [](int i, double) {
    const double x = i < 5 ? 0.5 : i < 20 ? 0.5 - (i - 5) * (0.5 / 15) : 0.0;
    return std::vector<test::Obs>{i >= 18 ? gone() : at(0, 0, 0.70), at(x, 0, 0.72)};
  });
  auto s = hifes::make_inference_state(seq, {});
  hifes::run_knowledge(s);
  const auto ev = hifes::extract_events(s);
  std::vector<hifes::Event> loads;
  for (const auto& e : ev) {
    if (e.type == hifes::EventType::Load) loads.push_back(e);
  }
  REQUIRE(loads.size() == 1);
  CHECK(loads[0].object == 1);
  CHECK(*loads[0].other == 0);
  CHECK(loads[0].frame >= 20);
  CHECK(std::is_sorted(ev.begin(), ev.end(),
                       [](const hifes::Event& x, const hifes::Event& y) { return x.frame < y.frame; }));
}
