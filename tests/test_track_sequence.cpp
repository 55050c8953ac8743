// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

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
