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
  CHECK(s.pairs().size() == 15);
  CHECK(s.pair(5, 2).pair == hifes::ObjectPair::of(2, 5));
}
