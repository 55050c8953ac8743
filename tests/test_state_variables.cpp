// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

template class hifes::Timeline<hifes::Movement>;
template class hifes::Timeline<hifes::Hierarchy>;

TEST_CASE("Timeline fills only Unknown values and records the rule", "[state_variables]") {
  hifes::Timeline<hifes::Movement> m(3);
  m.observe(0, hifes::Movement::Yes);
  CHECK_FALSE(m.fill(0, hifes::Movement::No, hifes::Source::K4));  // observed: kept
  CHECK(m[0] == hifes::Movement::Yes);
  CHECK(m.source(0) == hifes::Source::Observed);
  CHECK(m.is_unknown(1));
  CHECK(m.fill(1, hifes::Movement::No, hifes::Source::K4));
  CHECK(m.source(1) == hifes::Source::K4);
  CHECK(m.is_filled(1));
  CHECK_FALSE(m.fill(1, hifes::Movement::Yes, hifes::Source::K5));      // filled once: kept
  CHECK_FALSE(m.fill(2, hifes::Movement::Unknown, hifes::Source::K5));  // filling Unknown is a no-op
  CHECK(m.is_unknown(2));
  CHECK_THROWS_AS(m.at(3), hifes::InvalidArgument);
}

TEST_CASE("Hierarchy One-way names the object in front", "[state_variables]") {
  const auto h = hifes::Hierarchy::one_way(3);
  CHECK(h.is_one_way());
  CHECK(h.is_one_way(3));
  CHECK_FALSE(h.is_one_way(2));
  CHECK(h != hifes::Hierarchy::one_way(2));
  CHECK(hifes::Hierarchy::independent() == hifes::Hierarchy::independent());
  CHECK(hifes::Hierarchy{} == hifes::Hierarchy::unknown());
  hifes::Timeline<hifes::Hierarchy> t(1);
  CHECK(t.is_unknown(0));
  CHECK(t.fill(0, h, hifes::Source::K1));
  CHECK(t[0].front == 3);
}

TEST_CASE("Recognizability is never Unknown", "[state_variables]") {
  hifes::Timeline<hifes::Recognizability> r(1);
  r.observe(0, hifes::Recognizability::Unrec);
  CHECK_FALSE(r.is_unknown(0));
}

TEST_CASE("ObjectPair is unordered and pair_index is dense", "[state_variables]") {
  CHECK(hifes::ObjectPair::of(4, 1) == hifes::ObjectPair::of(1, 4));
  CHECK(hifes::ObjectPair::of(4, 1).other(4) == 1);
  CHECK_THROWS_AS(hifes::ObjectPair::of(2, 2), hifes::InvalidArgument);
  const std::size_t n = 6;
  std::vector<int> seen(n * (n - 1) / 2, 0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) ++seen.at(hifes::pair_index(hifes::ObjectPair::of(a, b), n));
  for (int c : seen) CHECK(c == 1);
  hifes::StateSet s(n, std::vector<double>(4, 0.0));
  CHECK(s.pair_count() == 15);
  CHECK(s.pair(5, 2).pair == hifes::ObjectPair::of(2, 5));
}

TEST_CASE("a pair not stored reads as derived from its objects, and writing stores it",
          "[state_variables][storage]") {
  using hifes::CoMovement;
  using hifes::Distance;
  using hifes::Movement;
  using hifes::Recognizability;
  using hifes::Source;
  const std::size_t n = 4;
  hifes::StateSet s(n, {0.0, 0.1, 0.2});
  CHECK(s.stored_pair_count() == 0);
  // objects 0 and 2 seen at frames 0 and 1; 2 unseen at frame 2
  for (std::size_t f = 0; f < 3; ++f) {
    s.object(0).recognizability.observe(f, Recognizability::Rec);
    s.object(2).recognizability.observe(f, f < 2 ? Recognizability::Rec : Recognizability::Unrec);
  }
  const auto v = [](double x) { return Eigen::Vector3d(x, 0, 0); };
  std::vector<std::vector<Eigen::Vector3d>> vel(n, std::vector<Eigen::Vector3d>(3, v(0.0)));
  vel[0] = {v(0.3), v(0.3), v(0.3)};
  vel[2] = {v(0.31), v(0.0), v(0.3)};
  for (std::size_t f = 0; f < 3; ++f) {
    s.object(0).movement.observe(f, Movement::Yes);
    s.object(2).movement.observe(f, f == 1 ? Movement::No : Movement::Yes);
  }
  s.set_velocities(vel, 0.10, false);
  const auto p = s.pair(2, 0);
  CHECK_FALSE(p.stored());
  CHECK(p.pair == hifes::ObjectPair::of(0, 2));
  CHECK(p.distance.size() == 3);
  CHECK(p.distance[0] == Distance::Far);
  CHECK(p.distance.source(0) == Source::Observed);
  CHECK(p.distance[2] == Distance::Unknown);
  CHECK(p.distance.source(2) == Source::Unknown);
  CHECK(p.hierarchy[1] == hifes::Hierarchy::independent());
  CHECK(p.hierarchy[2] == hifes::Hierarchy::unknown());
  CHECK(p.co_movement[0] == CoMovement::Yes);  // both move alike
  CHECK(p.co_movement[1] == CoMovement::No);   // one moves
  CHECK_FALSE(p.co_movement.is_filled(0));
  CHECK_THROWS_AS(p.distance.at(3), hifes::InvalidArgument);
  // A rule's fill on the derived value's K-filled movement does not change S_C: only observed s_M counts.
  s.object(1).movement.fill(0, Movement::Yes, Source::K4);
  CHECK(s.pair(0, 1).co_movement[0] == CoMovement::Unknown);
  // Writing stores the pair with its derived values, then the write; pairs stay in pair order.
  s.stored_pair(2, 3).distance.fill(2, Distance::Near, Source::K3);
  auto& ps = s.stored_pair(0, 2);
  CHECK(ps.distance[0] == Distance::Far);
  CHECK(ps.co_movement[0] == CoMovement::Yes);
  ps.hierarchy.fill(2, hifes::Hierarchy::one_way(0), Source::K1);
  REQUIRE(s.stored_pair_count() == 2);
  CHECK(s.stored_at(0).pair == hifes::ObjectPair::of(0, 2));
  CHECK(s.stored_at(1).pair == hifes::ObjectPair::of(2, 3));
  CHECK(s.is_stored(2, 0));
  CHECK(s.pair(0, 2).hierarchy[2].is_one_way(0));
  CHECK(s.pair(0, 2).hierarchy.source(2) == Source::K1);
  // A copy is a deep copy; equality compares values, stored or derived alike.
  hifes::StateSet t = s;
  CHECK(t == s);
  (void)t.stored_pair(0, 1);  // stored now, with the same values
  CHECK(t == s);
  t.stored_pair(0, 3).distance.fill(2, Distance::Near, Source::K6);
  CHECK(t != s);
  CHECK(s.pair(0, 3).distance[2] == Distance::Unknown);
  // Every pair index maps back to its pair.
  for (std::size_t i = 0; i < s.pair_count(); ++i) CHECK(hifes::pair_index(s.pair_at(i).pair, n) == i);
  CHECK_THROWS_AS(s.pair(1, 1), hifes::InvalidArgument);
  CHECK_THROWS_AS(s.pair(1, 4), std::out_of_range);
  CHECK_THROWS_AS(s.set_velocities({}, 0.1, false), hifes::InvalidArgument);
}

TEST_CASE("pair_at maps every index of many objects back to its pair", "[state_variables][storage]") {
  for (std::size_t n : {2U, 3U, 7U, 100U, 1448U}) {
    hifes::StateSet s(n, {0.0});
    for (std::size_t i = 0; i < s.pair_count(); i += (n > 100 ? 997 : 1)) {
      const auto p = s.pair_at(i).pair;
      CHECK(p.first < p.second);
      CHECK(p.second < n);
      CHECK(hifes::pair_index(p, n) == i);
    }
    const auto last = s.pair_at(s.pair_count() - 1).pair;
    CHECK(last == hifes::ObjectPair::of(n - 2, n - 1));
  }
}
