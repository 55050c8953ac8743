// SPDX-License-Identifier: BSD-3-Clause
// Past the paper's limits (Sec. V-C): the detection gate, partial occlusion, K6 (objects hidden
// at the start), containers moved over objects. Each is checked against the generator's truth
// over many seeds, and against the paper's method where the paper's method was already right.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/plan/tidy_problem.hpp>
#include <hifes/sim/script_io.hpp>

#include <sstream>

namespace {

using hifes::sim::Visibility;

using test::scene;
using test::script;

/// A cup put on a large tray that stays partly visible, then the tray carried to the shelf.
const std::string cup_on_tray = std::string(scene) +
                                "duration 11\nvisible-fraction 1\n"
                                "object cup-blue cup 0.05 0.09 0.55 -0.25 0.745\n"
                                "object tray-big dish 0.12 0.02 0.55 0.20 0.71\n"
                                "put-on 1.0 2.5 cup-blue tray-big\n"
                                "move 5.0 4.0 tray-big 0.60 1.15 1.01\n";
/// A cup inside a box from the start, taken out to the shelf.
const std::string cup_in_box_at_start = std::string(scene) +
                                        "duration 9\n"
                                        "object cup-blue cup 0.04 0.08 0.55 -0.15 0.745\n"
                                        "object orange-box box 0.09 0.12 0.55 -0.15 0.76\n"
                                        "move 3.0 3.0 cup-blue 0.60 1.15 0.99\n";
/// A cone turned over a toy on the table, then moved to the shelf with the toy under it.
const std::string cone_over_toy = std::string(scene) +
                                  "duration 11\n"
                                  "object red-penguin toy 0.04 0.06 0.45 0.25 0.73\n"
                                  "object cone-green cup 0.07 0.12 0.60 -0.20 0.76\n"
                                  "cover 1.0 2.5 cone-green red-penguin\n"
                                  "move 5.0 4.0 cone-green 0.60 1.15 1.06\n";

}  // namespace

TEST_CASE("partial occlusion: a cup on a visible tray then carried over 20 seeds", "[partial][extensions]") {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto d = hifes::sim::generate(script(cup_on_tray), seed);
    REQUIRE(d.truth.goals == std::vector<std::string>{"(at tray-big shelf)", "(on cup-blue tray-big)"});
    REQUIRE(d.truth.usages == std::vector<std::string>{"(as-mat tray-big)", "(as-tray tray-big)"});
    REQUIRE(d.track.has_visible_fraction());
    const auto r = hifes::observe(d.track);
    INFO("seed " << seed << ": " << test::join(r.goal_strings()) << " " << test::join(r.usage_strings()));
    CHECK(test::matches_truth(r, d));
  }
  // Without the visible fraction (the paper's input) the tray is never hidden: no LOAD from
  // occlusion; visible support (the resting heights) still finds it, and without it, nothing.
  auto plain = hifes::sim::generate(script(cup_on_tray), 1);
  hifes::TrackSequence<double> stripped(plain.track.object_names());
  for (const auto& p : plain.track.places()) stripped.add_place(p.name, p.min, p.max);
  for (std::size_t n = 0; n < plain.track.frame_count(); ++n) {
    std::vector<hifes::Observation<double>> f;
    for (std::size_t k = 0; k < 2; ++k) {
      f.push_back(plain.track.at(n, k));
      f.back().visible_fraction.reset();
    }
    stripped.append_frame(plain.track.time(n), f);
  }
  CHECK(hifes::observe(stripped).goal_strings() ==
        std::vector<std::string>{"(at tray-big shelf)", "(on cup-blue tray-big)"});
  hifes::ObserveOptions no_support;
  no_support.ext.visible_support = false;
  const auto r = hifes::observe(stripped, no_support);
  CHECK(r.goal_strings() == std::vector<std::string>{"(at cup-blue shelf)", "(at tray-big shelf)"});
}

TEST_CASE("partial occlusion in the raw state: one partly hidden is One-way and both is Mutual",
          "[partial]") {
  const auto seq = test::parse(
      "# hifes-track 1\ntime,object,recognized,x,y,z,visible_fraction\n"
      "0,a,1,0,0,0.7,1\n0,b,1,0.05,0,0.7,0.6\n"
      "0.1,a,1,0,0,0.7,0.5\n0.1,b,1,0.05,0,0.7,0.6\n"
      "0.2,a,1,0,0,0.7,1\n0.2,b,1,0.5,0,0.7,0.6\n");
  const auto st = hifes::compute_raw_states(seq, hifes::Parameters{});
  const auto& h = st.pair(0, 1).hierarchy;
  CHECK(h[0].is_one_way(0));
  CHECK(h.source(0) == hifes::Source::Observed);
  CHECK(h[1] == hifes::Hierarchy::mutual());
  CHECK(h[2] == hifes::Hierarchy::independent());  // Far: no occlusion between them
}

TEST_CASE("K6: a cup inside a box from the start and taken out to the shelf over 20 seeds",
          "[k6][extensions]") {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto d = hifes::sim::generate(script(cup_in_box_at_start), seed);
    REQUIRE(d.truth.visibility[0][0] == Visibility::InsideBox);
    const auto r = hifes::observe(d.track);
    INFO("seed " << seed << ": " << test::join(r.goal_strings()) << " " << test::join(r.usage_strings()));
    CHECK(test::matches_truth(r, d));
    // K6 says the box hid the cup from the first frame, and puts it where the box is.
    CHECK(r.state.states.pair(0, 1).hierarchy[0].is_one_way(1));
    CHECK(r.state.states.pair(0, 1).hierarchy.source(0) == hifes::Source::K6);
    CHECK(r.knowledge.filled[5] > 0);
    CHECK((r.state.estimate(0, 0) - d.truth.position[0][0]).norm() < 0.08);  // within a_disp: at the box
    // The robot's initial state has the cup in the box, so its plan takes it out.
    const auto start = hifes::first_frame_state(r, d.track);
    CHECK(start.in.at("cup-blue") == "orange-box");
  }
}

TEST_CASE("K6 has its own switch and fills nothing when an object is seen from the start", "[k6]") {
  const auto d = hifes::sim::generate(script(cup_in_box_at_start), 3);
  hifes::ObserveOptions off;
  off.rules.k6 = false;
  const auto r = hifes::observe(d.track, off);
  CHECK(r.knowledge.filled[5] == 0);
  CHECK(r.state.states.pair(0, 1).hierarchy[0] == hifes::Hierarchy::unknown());
  CHECK(hifes::first_frame_state(r, d.track).in.empty());
  // A first sighting within gap_max of the start is a missed detection, not a hiding.
  auto s = hifes::make_inference_state(
      test::frames(
          {"a", "b"}, 30, 10.0,
          [](int i, double) {
            return std::vector<test::Obs>{i < 3 ? test::gone() : test::at(0, 0, 0.7), test::at(0.05, 0, 0.7)};
          }),
      hifes::Parameters{});
  CHECK_FALSE(hifes::apply_k6(s));
  // Seen late (2 s) beside b: K6 fills [0, 20) and nothing after.
  auto t = hifes::make_inference_state(test::frames({"a", "b"}, 30, 10.0,
                                                    [](int i, double) {
                                                      return std::vector<test::Obs>{
                                                          i < 20 ? test::gone() : test::at(0, 0, 0.7),
                                                          test::at(0.05, 0, 0.7)};
                                                    }),
                                       hifes::Parameters{});
  CHECK(hifes::apply_k6(t));
  CHECK(t.states.pair(0, 1).hierarchy[19].is_one_way(1));
  CHECK(t.states.pair(0, 1).hierarchy[20] == hifes::Hierarchy::independent());
  CHECK_FALSE(hifes::apply_k6(t));  // monotone: a second pass changes nothing
}

TEST_CASE("a container moved over a toy and then carried gives in, as-storage and as-container over 20 seeds",
          "[cover][extensions]") {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto d = hifes::sim::generate(script(cone_over_toy), seed);
    REQUIRE(d.truth.goals ==
            std::vector<std::string>{"(at cone-green shelf)", "(in red-penguin cone-green)"});
    REQUIRE(d.truth.usages ==
            std::vector<std::string>{"(as-container cone-green)", "(as-storage cone-green)"});
    const auto r = hifes::observe(d.track);
    INFO("seed " << seed << ": " << test::join(r.goal_strings()) << " " << test::join(r.usage_strings()));
    CHECK(test::matches_truth(r, d));
    bool covered = false;
    for (const auto& rel : r.task.relations) covered |= rel.covered && rel.object == 0 && rel.carrier == 1;
    CHECK(covered);
  }
  // The same cone put ON the toy (resting on its top) stays (on cone toy): the height decides.
  const auto on =
      hifes::sim::generate(script(std::string(scene) + "duration 11\n"
                                                       "object red-penguin toy 0.04 0.06 0.45 0.25 0.73\n"
                                                       "object dish-green dish 0.07 0.02 0.60 -0.20 0.71\n"
                                                       "put-on 1.0 2.5 dish-green red-penguin\n"),
                           2);
  const auto r = hifes::observe(on.track);
  CHECK(r.goal_strings() == on.truth.goals);
}
