// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <cstring>
#include <limits>
#include <optional>

template class hifes::TrackSequence<float>;
template class hifes::TrackSequence<double>;

TEMPLATE_TEST_CASE("TrackSequence appends frames and gives random access and iteration", "[track_sequence]",
                   float, double) {
  using S = TestType;
  using O = hifes::Observation<S>;
  hifes::TrackSequence<S> seq({"Dish-Green", "box"});
  CHECK(seq.object_names() == std::vector<std::string>{"dish-green", "box"});
  CHECK(seq.empty());
  seq.append_frame(S(0), {O::seen({S(1), S(2), S(3)}), O::unseen()});
  seq.append_frame(S(0.05), {O::seen({S(1), S(2), S(4)}), O::seen({S(0), S(0), S(1)})});
  REQUIRE(seq.frame_count() == 2);
  CHECK(seq.at(1, 0).position.z() == S(4));
  CHECK_FALSE(seq.at(0, 1).recognized);
  CHECK(seq.object_index("DISH-green") == 0);
  CHECK_FALSE(seq.find_object("cup"));
  CHECK_THROWS_AS(seq.object_index("cup"), hifes::InvalidArgument);
  std::size_t frames = 0, seen = 0;
  for (const auto frame : seq) {
    CHECK(frame.index() == frames);
    ++frames;
    for (const auto& o : frame) seen += o.recognized ? 1 : 0;
  }
  CHECK(frames == 2);
  CHECK(seen == 3);
  CHECK(seq.frame(1).time() == S(0.05));
  CHECK_THROWS_AS(seq.at(2, 0), hifes::InvalidArgument);
  CHECK_THROWS_AS(seq.at(0, 2), hifes::InvalidArgument);
}

TEMPLATE_TEST_CASE("CompactOptional behaves as std::optional in one scalar", "[track_sequence]", float,
                   double) {
  using S = TestType;
  using C = hifes::CompactOptional<S>;
  static_assert(sizeof(C) == sizeof(S), "one scalar");
  static_assert(sizeof(hifes::Observation<double>) == 40, "an observation of doubles is 40 bytes");
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const std::vector<std::optional<S>> values = {
      std::nullopt, S(0), S(-0.0), S(0.4), S(1), -inf, inf, nan, -nan, std::numeric_limits<S>::denorm_min()};
  for (const auto& a : values) {
    const C ca = a;
    CHECK(ca.has_value() == a.has_value());
    CHECK(static_cast<bool>(ca) == a.has_value());
    CHECK((ca == std::nullopt) == !a.has_value());
    CHECK((ca != std::nullopt) == a.has_value());
    const std::optional<S> back = ca;
    CHECK(back.has_value() == a.has_value());
    if (a) {
      CHECK(std::memcmp(&*back, &*a, sizeof(S)) == 0);  // the bits, a NaN's sign included
      const S v = ca.value_or(S(7));
      CHECK((v == *a || (std::isnan(v) && std::isnan(*a))));
    } else {
      CHECK(ca.value_or(S(7)) == S(7));
      CHECK_THROWS_AS((void)ca.value(), std::bad_optional_access);
    }
    CHECK((std::nullopt == ca) == !a.has_value());
    CHECK((std::nullopt != ca) == a.has_value());
    for (const auto& b : values) {
      CHECK((ca == C(b)) == (a == b));
      CHECK((ca != C(b)) == (a != b));
      CHECK((ca == b) == (a == b));  // beside a std::optional, either way round
      CHECK((b == ca) == (a == b));
      CHECK((ca != b) == (a != b));
      CHECK((b != ca) == (a != b));
      if (b) {  // beside a value, either way round
        CHECK((ca == *b) == (a == *b));
        CHECK((*b == ca) == (a == *b));
        CHECK((ca != *b) == (a != *b));
        CHECK((*b != ca) == (a != *b));
      }
    }
  }
  C c = S(0.25);
  CHECK(*c == S(0.25));
  CHECK(c.value() == S(0.25));
  c.reset();
  CHECK_FALSE(c.has_value());
  c = S(0.5);
  CHECK(c.has_value());
  c = std::nullopt;
  CHECK_FALSE(c);
}

TEST_CASE("TrackSequence validates its contents and stays unchanged on a bad frame",
          "[track_sequence][errors]") {
  using test::at;
  using test::gone;
  test::Seq seq({"a", "b"});
  seq.append_frame(0.0, {at(0, 0, 0), gone()});
  CHECK_THROWS_AS(seq.append_frame(0.0, {at(0, 0, 0), gone()}), hifes::InvalidArgument);   // not after
  CHECK_THROWS_AS(seq.append_frame(-1.0, {at(0, 0, 0), gone()}), hifes::InvalidArgument);  // backwards
  CHECK_THROWS_AS(seq.append_frame(std::nan(""), {at(0, 0, 0), gone()}), hifes::InvalidArgument);
  CHECK_THROWS_AS(seq.append_frame(1.0, {at(0, 0, 0)}), hifes::InvalidArgument);  // one missing
  CHECK_THROWS_AS(seq.append_frame(1.0, {at(0, std::nan(""), 0), gone()}), hifes::InvalidArgument);
  CHECK_THROWS_AS(seq.append_frame(1.0, {at(0, HUGE_VAL, 0), gone()}), hifes::InvalidArgument);
  auto half = at(0, 0, 0);
  half.visible_fraction = 1.5;
  CHECK_THROWS_AS(seq.append_frame(1.0, {half, gone()}), hifes::InvalidArgument);
  half.visible_fraction = std::nan("");  // a NaN is a value, not "none": refused with the object's name
  CHECK_THROWS_WITH(seq.append_frame(1.0, {gone(), half}),
                    Catch::Matchers::Contains("'b'") && Catch::Matchers::Contains("visible fraction"));
  CHECK(seq.frame_count() == 1);
  try {
    seq.append_frame(0.0, {at(0, 0, 0), gone()});
  } catch (const hifes::InvalidArgument& e) {
    CHECK_THAT(e.what(),
               Catch::Matchers::Contains("append_frame") && Catch::Matchers::Contains("expected time after"));
  }
  // An unrecognized observation carries no position.
  auto ghost = at(5, 5, 5);
  ghost.recognized = false;
  seq.append_frame(1.0, {ghost, gone()});
  CHECK(seq.at(1, 0).position == Eigen::Vector3d::Zero());
}

TEST_CASE("TrackSequence rejects bad names, repeated names, bad places and params",
          "[track_sequence][errors]") {
  CHECK_THROWS_AS(test::Seq({"a", "A"}), hifes::InvalidArgument);
  CHECK_THROWS_AS(test::Seq({"9lives"}), hifes::InvalidArgument);
  CHECK_THROWS_AS(test::Seq({"has space"}), hifes::InvalidArgument);
  CHECK_THROWS_AS(test::Seq({"what?"}), hifes::InvalidArgument);
  test::Seq seq({"a"});
  CHECK_THROWS_AS(seq.add_place("shelf", {1, 0, 0}, {0, 1, 1}), hifes::InvalidArgument);
  seq.add_place("shelf", {0, 0, 0}, {1, 1, 1});
  CHECK_THROWS_AS(seq.add_place("Shelf", {0, 0, 0}, {1, 1, 1}), hifes::InvalidArgument);
  CHECK_THROWS_AS(seq.set_param("d_near", std::nan("")), hifes::InvalidArgument);
  CHECK(seq.place_containing({0.5, 0.5, 0.5})->name == "shelf");
  CHECK(seq.place_containing({1.5, 0.5, 0.5}) == nullptr);
  test::Seq none;
  CHECK_THROWS_AS(none.append_frame(0.0, {}), hifes::InvalidArgument);
}

TEST_CASE("TrackSequence refuses more objects than its limit", "[track_sequence][limits]") {
  std::vector<std::string> names;
  for (std::size_t i = 0; i <= hifes::SequenceLimits::max_objects; ++i)
    names.push_back("o" + std::to_string(i));
  CHECK_THROWS_AS(test::Seq(names), hifes::InvalidArgument);
}

TEST_CASE("header(): the same objects, places, parameters and frame name, and no frames", "[track]") {
  hifes::TrackSequence<double> seq({"cup", "box"});
  seq.add_place("shelf", {0.3, 0.85, 0.95}, {0.95, 1.55, 1.3});
  seq.set_param("d_near", 0.1);
  seq.set_frame_name("world");
  seq.append_frame(0.0, {hifes::Observation<double>::seen({0, 0, 0}), hifes::Observation<double>::unseen()});
  const auto h = seq.header();
  CHECK(h.frame_count() == 0);
  CHECK(h.object_names() == seq.object_names());
  CHECK(h.places() == seq.places());
  CHECK(h.params() == seq.params());
  CHECK(h.frame_name() == "world");
}

// The frames are stored in chunks (row()): across their boundaries every access gives what was
// appended, a full chunk never moves as the sequence grows (no whole copy), and masking,
// equality and the visible fraction see every chunk.
TEST_CASE("TrackSequence stores frames in chunks: every access across their boundaries is the frame appended",
          "[track_sequence]") {
  using O = hifes::Observation<double>;
  for (const std::size_t objects : {std::size_t{1}, std::size_t{3}, std::size_t{100}, std::size_t{700}}) {
    INFO(objects << " objects");
    std::vector<std::string> names;
    for (std::size_t k = 0; k < objects; ++k) names.push_back("o" + std::to_string(k));
    hifes::TrackSequence<double> seq(names);
    // A frame's observation of k: seen at a position that names (frame, object), except every
    // seventh, which is unseen.
    const auto expected = [](std::size_t n, std::size_t k) {
      if ((n + k) % 7 == 0) return O::unseen();
      return O::seen({static_cast<double>(n), static_cast<double>(k), 0.5});
    };
    // Enough frames for three chunks and a part (chunks hold at most 8 MiB, one frame at least).
    const std::size_t frame_bytes = objects * sizeof(O);
    std::size_t per_chunk = 1;
    while (per_chunk < 65536 && 2 * per_chunk * frame_bytes <= (std::size_t{1} << 23)) per_chunk *= 2;
    const std::size_t nf = 3 * per_chunk + per_chunk / 2 + 1;
    const O* first_row = nullptr;
    std::vector<O> f(objects);
    for (std::size_t n = 0; n < nf; ++n) {
      for (std::size_t k = 0; k < objects; ++k) f[k] = expected(n, k);
      seq.append_frame(0.1 * static_cast<double>(n), f);
      if (n + 1 == per_chunk) first_row = seq.row(0);  // the first chunk is full: it stays put
    }
    REQUIRE(first_row != nullptr);
    CHECK(seq.row(0) == first_row);
    for (std::size_t n = 0; n < nf; ++n) {
      const O* row = seq.row(n);
      const auto view = seq.frame(n);
      REQUIRE(view.end() - view.begin() == static_cast<std::ptrdiff_t>(objects));
      for (std::size_t k = 0; k < objects; ++k) {
        REQUIRE(row[k] == expected(n, k));
        REQUIRE(seq.at(n, k) == expected(n, k));
        REQUIRE(view.begin()[k] == expected(n, k));
      }
    }
    // Equal to a copy and to a sequence reserved ahead; not once one observation of the last
    // chunk differs; the mask reaches every chunk.
    hifes::TrackSequence<double> reserved(names);
    reserved.reserve_frames(nf);
    for (std::size_t n = 0; n < nf; ++n) {
      const auto v = seq.frame(n);
      reserved.append_frame(v.time(), std::vector<O>(v.begin(), v.end()));
    }
    CHECK((reserved == seq));
    auto copy = seq;
    CHECK((copy == seq));
    const std::size_t boundary = per_chunk;  // the first frame of the second chunk
    std::size_t last = nf - 1;               // a frame of the last chunk where object 0 is seen
    while (!expected(last, 0).recognized) --last;
    REQUIRE(last >= 3 * per_chunk);
    copy.mask(last, 0);
    CHECK_FALSE((copy == seq));
    copy.mask_frame(boundary);
    for (std::size_t k = 0; k < objects; ++k) CHECK_FALSE(copy.at(boundary, k).recognized);
    CHECK(copy.at(boundary - 1, 1 % objects) == expected(boundary - 1, 1 % objects));
    // A visible fraction in the last chunk only.
    CHECK_FALSE(seq.has_visible_fraction());
    for (std::size_t k = 0; k < objects; ++k) f[k] = O::seen({0, 0, 0});
    f[0].visible_fraction = 0.5;
    seq.append_frame(0.1 * static_cast<double>(nf), f);
    CHECK(seq.has_visible_fraction());
  }
}
