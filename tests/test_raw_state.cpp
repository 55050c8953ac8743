// SPDX-License-Identifier: BSD-3-Clause
#include <hifes/detail/random.hpp>
#include <hifes/detail/sweep.hpp>
#include "helpers.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

using hifes::CoMovement;
using hifes::Distance;
using hifes::HierarchyKind;
using hifes::Movement;
using test::at;
using test::gone;

TEST_CASE("velocity uses the timestamps of unevenly spaced frames", "[raw_state]") {
  // x = 0.2 t exactly, at irregular times: the least-squares slope is exact.
  test::Seq s({"a"});
  const double ts[] = {0.0, 0.03, 0.11, 0.12, 0.3, 0.31, 0.5, 0.9, 0.95};
  for (double t : ts) s.append_frame(t, {at(0.2 * t, 0, 0)});
  const auto v = hifes::estimate_velocities(s, {});
  for (std::size_t n = 0; n < s.frame_count(); ++n) {
    INFO("frame " << n);
    CHECK_THAT(v[0][n].x(), Catch::Matchers::WithinAbs(0.2, 1e-9));
  }
}

TEST_CASE("velocity is Unknown where unrecognized and one-sided at the ends of a run", "[raw_state]") {
  const auto s = test::frames({"a"}, 20, 10.0, [](int i, double t) {
    return std::vector<test::Obs>{i == 5 || i >= 15 ? gone() : at(0.3 * t, 0, 0)};
  });
  hifes::VelocityTable v;
  const auto st = hifes::compute_raw_states(s, {}, &v);
  CHECK_FALSE(v[0][5].allFinite());
  CHECK(st.object(0).movement[5] == Movement::Unknown);
  CHECK_THAT(v[0][14].x(), Catch::Matchers::WithinAbs(0.3, 1e-9));  // last frame before vanishing
  CHECK(st.object(0).movement[14] == Movement::Yes);
  CHECK(st.object(0).movement[0] == Movement::Yes);
  CHECK(st.object(0).movement[15] == Movement::Unknown);
}

TEST_CASE("a lone detection far from any other has no velocity", "[raw_state]") {
  test::Seq s({"a"});
  s.append_frame(0.0, {at(0, 0, 0)});
  s.append_frame(5.0, {at(1, 0, 0)});
  const auto st = hifes::compute_raw_states(s, {});
  CHECK(st.object(0).movement[0] == Movement::Unknown);
  CHECK(st.object(0).movement[1] == Movement::Unknown);
}

TEST_CASE("a noisy still object never moves and a 0.2 m/s hand always does, at 10 to 30 Hz", "[raw_state]") {
  for (double hz : {10.0, 15.0, 30.0}) {
    for (double sigma : {0.002, 0.003}) {
      hifes::detail::Rng rng(42);  // the same numbers on every standard library
      const auto noise = [&](hifes::detail::Rng& g) { return sigma * g.normal(); };
      const auto jitter = [](hifes::detail::Rng& g) { return g.uniform(-0.2, 0.2); };
      test::Seq s({"still", "hand"});
      double t = 0.0;
      for (int i = 0; i < static_cast<int>(30 * hz); ++i) {
        // every 9th frame the still object is missed, so it has many run ends (one-sided windows)
        const auto still = i % 9 == 4 ? gone() : at(0.5 + noise(rng), noise(rng), 0.7 + noise(rng));
        const auto hand = at(0.2 * t + noise(rng), noise(rng), 1.0 + noise(rng));
        s.append_frame(t, {still, hand});
        t += (1.0 + jitter(rng)) / hz;
      }
      const auto st = hifes::compute_raw_states(s, {});
      int still_yes = 0, hand_no = 0;
      for (std::size_t n = 0; n < s.frame_count(); ++n) {
        still_yes += st.object(0).movement[n] == Movement::Yes;
        hand_no += st.object(1).movement[n] == Movement::No;
      }
      INFO(hz << " Hz, sigma " << sigma);
      CHECK(still_yes == 0);
      CHECK(hand_no == 0);
    }
  }
}

TEST_CASE("distance, co-movement and hierarchy as observed", "[raw_state]") {
  // a rests; b comes from 0.5 m to 0.05 m and back; c rides with b; frame 10: b unseen.
  const auto s = test::frames({"a", "b", "c"}, 21, 10.0, [](int i, double) {
    const double x = i <= 10 ? 0.5 - 0.045 * i : 0.05 + 0.045 * (i - 10);
    return std::vector<test::Obs>{at(0, 0, 0), i == 10 ? gone() : at(x, 0, 0), at(x, 0.3, 0)};
  });
  const auto st = hifes::compute_raw_states(s, {});
  const auto& ab = st.pair(0, 1);
  CHECK(ab.distance[0] == Distance::Far);
  CHECK(ab.distance[9] == Distance::Near);  // 0.095 m
  CHECK(ab.distance[10] == Distance::Unknown);
  CHECK(ab.hierarchy[0].kind == HierarchyKind::Independent);
  CHECK(ab.hierarchy[10].kind == HierarchyKind::Unknown);
  CHECK(ab.co_movement[3] == CoMovement::No);  // exactly one moves
  CHECK(st.pair(1, 2).co_movement[3] == CoMovement::Yes);
  CHECK(st.pair(1, 2).co_movement[10] == CoMovement::Unknown);  // no velocity for b
  // Provenance: Observed where the track gives a value, Unknown where it does not.
  for (std::size_t n = 0; n < s.frame_count(); ++n) {
    const auto& h = st.pair(0, 1).hierarchy;
    CHECK(h.source(n) == (h.is_unknown(n) ? hifes::Source::Unknown : hifes::Source::Observed));
  }
  CHECK(ab.distance.source(10) == hifes::Source::Unknown);
  CHECK(ab.distance.source(9) == hifes::Source::Observed);
}

TEST_CASE("co-movement follows the paper's formula", "[raw_state]") {
  const hifes::Parameters p;
  const Eigen::Vector3d still(0.01, 0, 0), fast(0.3, 0, 0), fast2(0.32, 0.02, 0), other(0, 0.3, 0);
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
  CHECK(hifes::co_movement_of(still, still, p) == CoMovement::Unknown);
  CHECK(hifes::co_movement_of(fast, still, p) == CoMovement::No);
  CHECK(hifes::co_movement_of(still, fast, p) == CoMovement::No);
  CHECK(hifes::co_movement_of(fast, other, p) == CoMovement::No);
  CHECK(hifes::co_movement_of(fast, fast2, p) == CoMovement::Yes);
  CHECK(hifes::co_movement_of(fast, nan, p) == CoMovement::Unknown);
}

TEST_CASE("Mutual comes only from the tracker's visible fraction", "[raw_state]") {
  test::Seq s({"a", "b"});
  auto a = at(0, 0, 0), b = at(0.05, 0, 0);
  a.visible_fraction = 0.6;
  b.visible_fraction = 0.7;
  s.append_frame(0.0, {a, b});
  s.append_frame(0.1, {at(0, 0, 0), at(0.05, 0, 0)});
  const auto st = hifes::compute_raw_states(s, {});
  CHECK(st.pair(0, 1).hierarchy[0].kind == HierarchyKind::Mutual);
  CHECK(st.pair(0, 1).hierarchy[1].kind == HierarchyKind::Independent);
}

TEST_CASE("parameters are validated and known by name", "[raw_state][errors]") {
  hifes::Parameters p;
  p.set("d_near", 0.2);
  p.set("a", 0.1);
  CHECK(p.d_near == 0.2);
  CHECK(p.a_disp == 0.1);
  CHECK_THROWS_AS(p.set("d_nearr", 0.1), hifes::InvalidArgument);
  CHECK_THROWS_AS(p.set("v_thr", -1.0), hifes::InvalidArgument);
  CHECK_THROWS_AS(p.set("e_a", std::nan("")), hifes::InvalidArgument);
  CHECK_THROWS_AS(p.set("v_window", 1e9), hifes::InvalidArgument);
  test::Seq empty({"a"});
  CHECK_THROWS_AS(hifes::compute_raw_states(empty, {}), hifes::InvalidArgument);
}

TEST_CASE("the sweep along x finds every pair closer than its reach, each once", "[raw_state][storage]") {
  // Random points, some on one x, some exactly reach apart along x (not closer: not required).
  hifes::detail::Rng rng(11);
  for (int round = 0; round < 20; ++round) {
    const double reach = 0.05 + 0.1 * round;
    std::vector<Eigen::Vector3d> p;
    std::vector<std::uint8_t> used;
    for (int k = 0; k < 60; ++k) {
      p.emplace_back(rng.uniform(-1.0, 1.0), rng.uniform(-0.3, 0.3), rng.uniform(0.6, 0.9));
      if (k % 7 == 0) p.back().x() = p.front().x();
      if (k % 11 == 0) p.back().x() = p.front().x() + reach;
      used.push_back(k % 5 != 0);
    }
    std::set<std::pair<std::uint32_t, std::uint32_t>> found;
    std::vector<std::pair<double, std::uint32_t>> order;
    std::size_t calls = 0;
    hifes::detail::sweep_pairs(
        p.size(), [&](std::size_t k) { return used[k] != 0; }, [&](std::size_t k) { return p[k].x(); }, reach,
        order,
        [&](std::uint32_t a, std::uint32_t b) {
          ++calls;
          CHECK(a < b);
          if ((p[a] - p[b]).squaredNorm() < reach * reach) found.insert({a, b});
        });
    std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
    std::size_t candidates = 0;
    for (std::uint32_t a = 0; a < p.size(); ++a) {
      for (std::uint32_t b = a + 1; b < p.size(); ++b) {
        if (!used[a] || !used[b]) continue;
        candidates += std::abs(p[a].x() - p[b].x()) < reach;
        if ((p[a] - p[b]).squaredNorm() < reach * reach) brute.insert({a, b});
      }
    }
    INFO("reach " << reach);
    CHECK(found == brute);
    CHECK(calls == candidates);  // each pair within reach along x once, no other
  }
}
