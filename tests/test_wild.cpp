// SPDX-License-Identifier: BSD-3-Clause
// Demonstrations hifes did not generate (issue: inference that holds on them): a cup put on a
// tray that stays visible, covers put on and lifted off, an object hidden in a box from the
// start, units and order mistakes (warnings, strict), the track's own parameters, "why not".
// Hand-written tracks (tests/hand_tracks.hpp) at 10-60 Hz with other sizes, and the generator.
#include "hand_tracks.hpp"
#include "helpers.hpp"
#include "scenarios.hpp"

using Facts = std::vector<std::string>;
using test::Bring;
using test::HandScene;

namespace {

using test::Outcome;
using test::outcome;
using test::scene;
using test::script;

HandScene cup_on_tray_scene() {
  HandScene sc;
  sc.lower = "tray", sc.upper = "cup", sc.lower_height = 0.02, sc.upper_height = 0.09, sc.rise = 0.02,
  sc.lower_hidden = false;
  return sc;
}

/// Every seed right with and without drop-outs (the drop-out runs: at least `min_ok` of 20).
void check_generated(const std::string& text, int min_ok = 18) {
  for (double dropout : {0.0, 0.02}) {
    int ok = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      auto s = script(text);
      s.tracker.dropout = dropout;
      const auto d = hifes::sim::generate(s, seed);
      const auto r = hifes::observe(d.track);
      const bool right = r.goal_strings() == d.truth.goals && r.usage_strings() == d.truth.usages;
      if (dropout == 0.0) {
        INFO("seed " << seed << ": " << test::join(r.goal_strings()) << " | " << test::join(r.usage_strings())
                     << " vs " << test::join(d.truth.goals) << " | " << test::join(d.truth.usages));
        CHECK(right);
      }
      ok += right;
      CHECK(r.warnings.empty());
    }
    INFO("dropout " << dropout << ": " << text.substr(text.find("object")));
    CHECK(ok >= (dropout == 0.0 ? 20 : min_ok));
  }
}

}  // namespace

TEST_CASE("visible support: a cup put on a tray that stays visible, then carried, 10-60 Hz",
          "[wild][support]") {
  const Outcome carried{{"(at tray shelf)", "(on cup tray)"}, {"(as-mat tray)", "(as-tray tray)"}};
  const Outcome left{{"(at tray table)", "(on cup tray)"}, {"(as-mat tray)"}};
  for (double hz : {10.0, 15.0, 30.0, 60.0}) {
    for (double tray : {0.015, 0.02, 0.04}) {
      for (double upper : {0.06, 0.09, 0.15}) {
        auto sc = cup_on_tray_scene();
        sc.hz = hz, sc.lower_height = tray, sc.rise = tray, sc.upper_height = upper;
        sc.come = upper < 0.08 ? 1.2 : upper > 0.1 ? 3.0 : 2.0;  // slower and faster hands
        INFO(hz << " Hz, tray " << tray << " m, cup " << upper << " m, " << sc.come << " s to bring it");
        CHECK(outcome(test::hand_track(sc)) == carried);
        sc.carry = false;
        CHECK(outcome(test::hand_track(sc)) == left);
      }
    }
  }
  // The paper's method sees no hiding, so no LOAD; the switch alone turns it off too.
  auto sc = cup_on_tray_scene();
  CHECK(outcome(test::hand_track(sc), hifes::ObserveOptions::paper()).goals ==
        Facts{"(at cup shelf)", "(at tray shelf)"});
  hifes::ObserveOptions off;
  off.ext.visible_support = false;
  CHECK(outcome(test::hand_track(sc), off).goals == Facts{"(at cup shelf)", "(at tray shelf)"});
  // Brought down from a shelf 0.3 m higher: the height cannot tell (it did not rise), the carry
  // that follows does: it rode on the tray. Left there, nothing confirms it (a stated limit).
  for (double hz : {15.0, 30.0}) {
    auto high = cup_on_tray_scene();
    high.hz = hz, high.upper_from = 0.30;
    INFO(hz << " Hz, from above");
    CHECK(outcome(test::hand_track(high)) == carried);
    high.carry = false;
    CHECK(outcome(test::hand_track(high)).goals == Facts{"(at cup table)", "(at tray table)"});
  }
  // Put beside the tray (resting at its old height), it is not on it.
  sc.rise = 0.0;
  sc.carry = false;
  CHECK(outcome(test::hand_track(sc)).goals == Facts{"(at cup table)", "(at tray table)"});
}

TEST_CASE("visible support, generated: a cup and a bowl on trays that stay visible, 20 seeds",
          "[wild][support]") {
  check_generated(std::string(scene) +
                  "duration 11\n"
                  "object cup-blue cup 0.05 0.09 0.55 -0.25 0.745\n"
                  "object tray-big dish 0.12 0.02 0.55 0.20 0.71\n"
                  "put-on 1.0 2.5 cup-blue tray-big\n"
                  "move 5.0 4.0 tray-big 0.60 1.15 1.01\n");
  check_generated(std::string(scene) +
                  "duration 14\n"
                  "object bowl-red cup 0.06 0.05 0.45 -0.30 0.725\n"
                  "object cup-blue cup 0.04 0.08 0.70 -0.30 0.74\n"
                  "object tray-big dish 0.14 0.02 0.55 0.20 0.71\n"
                  "put-on 1.0 2.5 bowl-red tray-big\n"
                  "move 4.5 2.5 cup-blue 0.75 -0.05 0.74\n"
                  "move 8.0 4.0 tray-big 0.60 1.15 1.01\n");
}

TEST_CASE("a dish put on another and lifted off again: the lower one was a mat, both end on the table",
          "[wild]") {
  // The upper dish comes from above (or slides over at its own level), rests on the lower one,
  // which it hides, and is lifted off to the side: a person says the lower dish served as a mat
  // and nothing is on anything at the end. Not a cover: the upper dish rose by the lower's
  // height (a slide at the same level would be one).
  for (double hz : {7.0, 15.0, 30.0}) {
    for (const bool swapped : {false, true}) {
      HandScene sc;
      sc.hz = hz, sc.lift_off = true;
      if (swapped) sc.lower = "zz-lower", sc.upper = "aa-upper";
      INFO(hz << " Hz" << (swapped ? ", names swapped" : ""));
      const auto r = hifes::observe(test::hand_track(sc));
      Facts at{"(at " + sc.lower + " table)", "(at " + sc.upper + " table)"};
      std::sort(at.begin(), at.end());
      CHECK(r.goal_strings() == at);
      CHECK(r.usage_strings() == Facts{"(as-mat " + sc.lower + ")"});
    }
  }
}

TEST_CASE("covers: a cup turned over a ball and lifted off again leaves the ball at its place",
          "[wild][cover]") {
  for (double hz : {10.0, 15.0, 30.0, 60.0}) {
    for (double lift : {0.15, 0.05, 0.0}) {  // from above, a short lift, a slide at the same level
      HandScene sc;
      sc.hz = hz, sc.bring = Bring::Over, sc.lower = "ball", sc.upper = "cup", sc.lower_height = 0.04,
      sc.upper_height = 0.08, sc.rise = 0;
      if (hz == 30.0) sc.lower_height = 0.09, sc.upper_height = 0.12;  // a cup over a taller one
      sc.lift = lift;
      sc.lift_off = true;
      INFO(hz << " Hz, lift " << lift);
      const auto r = hifes::observe(test::hand_track(sc));
      CHECK(r.goal_strings() == Facts{"(at ball table)", "(at cup table)"});
      CHECK(r.usage_strings() == Facts{"(as-storage cup)"});  // the cover ended, and showed it
      bool ended = false;
      for (const auto& rel : r.task.relations) ended |= rel.covered && rel.end_frame.has_value();
      CHECK(ended);
      // Without the carrier_leaves reading the cover never ends: the ball stays "in" the cup.
      hifes::ObserveOptions keep;
      keep.ext.carrier_leaves = false;
      CHECK(outcome(test::hand_track(sc), keep).goals == Facts{"(at cup table)", "(in ball cup)"});
      // Carried instead: the ball goes along, in the cup.
      sc.lift_off = false;
      CHECK(outcome(test::hand_track(sc)) ==
            Outcome{{"(at cup shelf)", "(in ball cup)"}, {"(as-container cup)", "(as-storage cup)"}});
    }
  }
}

TEST_CASE("covers, generated: from above, by a slide, a cup over a smaller cup, lifted off, 20 seeds",
          "[wild][cover]") {
  // turned over from above, then lifted off
  check_generated(std::string(scene) +
                  "duration 10\n"
                  "object ball-red toy 0.03 0.06 0.45 0.25 0.73\n"
                  "object cone-green cup 0.07 0.12 0.60 -0.20 0.76\n"
                  "cover 1.0 2.5 cone-green ball-red\n"
                  "lift-off 5.0 2.5 cone-green 0.75 -0.30 0.76\n");
  // a small cup under a big one, the big one then carried to the shelf with it
  check_generated(std::string(scene) +
                  "duration 11\n"
                  "object cup-small cup 0.04 0.08 0.45 0.25 0.74\n"
                  "object cone-big cup 0.08 0.14 0.60 -0.20 0.77\n"
                  "cover 1.0 2.5 cone-big cup-small\n"
                  "move 5.0 4.0 cone-big 0.60 1.15 1.07\n");
}

TEST_CASE("covers, generated: slid over at the same level or by a short lift, 20 seeds", "[wild][cover]") {
  for (double clearance : {0.0, 0.03}) {
    for (double dropout : {0.0, 0.02}) {
      int ok = 0;
      for (std::uint64_t seed = 0; seed < 20; ++seed) {
        auto s = script(std::string(scene) +
                        "duration 10\n"
                        "object ball-red toy 0.03 0.06 0.45 0.25 0.73\n"
                        "object cone-green cup 0.07 0.12 0.60 -0.20 0.76\n"
                        "cover 1.0 2.5 cone-green ball-red\n"
                        "lift-off 5.0 2.5 cone-green 0.75 -0.30 0.76\n");
        s.actions[0].clearance = clearance;
        s.tracker.dropout = dropout;
        const auto d = hifes::sim::generate(s, seed);
        const auto r = hifes::observe(d.track);
        INFO("clearance " << clearance << ", dropout " << dropout << ", seed " << seed << ": "
                          << test::join(r.goal_strings()) << " | " << test::join(r.usage_strings()));
        const bool right = r.goal_strings() == d.truth.goals && r.usage_strings() == d.truth.usages;
        if (dropout == 0.0) CHECK(right);
        ok += right;
      }
      CHECK(ok >= 18);
    }
  }
}

TEST_CASE("two containers in one demonstration: a toy put into a box, a ball covered by a cup, 20 seeds",
          "[wild][cover]") {
  check_generated(std::string(scene) +
                  "duration 14\n"
                  "object red-penguin toy 0.04 0.10 0.40 0.30 0.75\n"
                  "object orange-box box 0.09 0.12 0.40 -0.05 0.76\n"
                  "object ball-red toy 0.03 0.06 0.75 0.30 0.73\n"
                  "object cup-green cup 0.07 0.12 0.75 -0.25 0.76\n"
                  "put-into 1.0 2.5 red-penguin orange-box\n"
                  "cover 4.0 2.5 cup-green ball-red\n"
                  "move 7.5 4.0 orange-box 0.50 1.05 1.06\n"
                  "lift-off 11.5 2.0 cup-green 0.80 -0.45 0.76\n");
}

TEST_CASE("an object hidden in a box from the start and taken out shows the box's as-storage", "[wild][k6]") {
  // Hand-written, 10 to 60 Hz: the cup first seen at 3 s rising out of the box, carried to the shelf.
  for (double hz : {10.0, 15.0, 30.0, 60.0}) {
    test::Seq seq({"cup", "box"});
    seq.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
    seq.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
    for (int i = 0; i <= static_cast<int>(8 * hz); ++i) {
      const double t = i / hz, up = test::ramp(t, 3.0, 3.6), across = test::ramp(t, 3.4, 6.0);
      const Eigen::Vector3d cup(0.55 + 0.05 * across, -0.15 + 1.3 * across, 0.755 + 0.2 * up + 0.06 * across);
      const bool inside = cup.z() < 0.80;  // below the rim, 0.82 m
      seq.append_frame(
          t, {inside ? test::Obs::unseen() : test::Obs::seen(cup), test::Obs::seen({0.55, -0.15, 0.76})});
    }
    INFO(hz << " Hz");
    CHECK(outcome(seq) == Outcome{{"(at box table)", "(at cup shelf)"}, {"(as-storage box)"}});
  }
  check_generated(std::string(scene) +
                  "duration 9\n"
                  "object cup-blue cup 0.04 0.08 0.55 -0.15 0.745\n"
                  "object orange-box box 0.09 0.12 0.55 -0.15 0.76\n"
                  "move 3.0 3.0 cup-blue 0.60 1.15 0.99\n");
  const auto d =
      hifes::sim::generate(script(std::string(scene) + "duration 9\n"
                                                       "object cup-blue cup 0.04 0.08 0.55 -0.15 0.745\n"
                                                       "object orange-box box 0.09 0.12 0.55 -0.15 0.76\n"
                                                       "move 3.0 3.0 cup-blue 0.60 1.15 0.99\n"),
                           0);
  const auto r = hifes::observe(d.track);
  CHECK(r.usage_strings() == Facts{"(as-storage orange-box)"});
  bool initial = false;
  for (const auto& rel : r.task.relations) initial |= rel.initial && rel.end_frame.has_value();
  CHECK(initial);
}

TEST_CASE(
    "sanity warnings: milliseconds, millimetres, another object order, never seen, a hand too slow, strict "
    "refuses each, and an object that ends in no place is said",
    "[wild][warnings]") {
  HandScene sc;
  const auto good = test::hand_track(sc);
  CHECK(hifes::observe(good).warnings.empty());
  const auto rebuilt = [&](auto&& edit) { return test::edited(good, edit); };
  const auto code_of = [](const test::Seq& s) {
    const auto r = hifes::observe(s);
    return r.warnings.empty() ? std::string("none") : std::string(hifes::to_string(r.warnings.front().code));
  };
  const auto ms = rebuilt([](std::size_t, double& t, auto&) { t *= 1000.0; });
  CHECK(code_of(ms) == "frame-period");
  const auto mm = rebuilt([](std::size_t, double&, auto& f) {
    for (auto& o : f) o.position *= 1000.0;
  });
  const auto wm = hifes::observe(mm).warnings;
  REQUIRE_FALSE(wm.empty());
  CHECK(std::string(hifes::to_string(wm.front().code)) == "extent");
  const auto swapped = rebuilt([](std::size_t n, double&, auto& f) {
    if (n == 20) std::swap(f[0], f[1]);  // one frame given in the other object order
  });
  const auto ws = hifes::observe(swapped).warnings;
  REQUIRE(ws.size() == 1);
  CHECK(ws.front().code == hifes::WarningCode::SwappedIdentities);
  CHECK(ws.front().frame == std::optional<std::size_t>(20));
  const auto never = rebuilt([](std::size_t, double&, auto& f) { f[0] = test::Obs::unseen(); });
  CHECK(code_of(never) == "never-recognized");
  hifes::ObserveOptions strict;
  strict.strict = true;
  CHECK_NOTHROW(hifes::observe(good, strict));
  for (const auto* bad : {&ms, &mm, &swapped, &never}) {
    CHECK_THROWS_WITH(hifes::observe(*bad, strict), Catch::Matchers::StartsWith("strict: "));
  }
  // The stack lifted out of every place as the recording ends (the upper one seen rising, the
  // lower one still hidden under it: it rises with it, K5): the lower one has no goal, and a
  // warning says so (not refused by strict: it is about the outcome, not the input).
  const std::size_t nf = good.frame_count();
  const auto held = rebuilt([nf](std::size_t n, double&, auto& f) {
    if (n + 30 > nf && f[1].recognized) f[1].position.z() += 0.02 * static_cast<double>(n + 30 - nf);
  });
  const auto rh = hifes::observe(held);
  REQUIRE(rh.warnings.size() == 1);
  const auto& w = rh.warnings.front();
  CHECK(w.code == hifes::WarningCode::NoPlace);
  CHECK(w.object == std::optional<std::size_t>(0));
  CHECK(w.frame == std::optional<std::size_t>(nf - 1));
  CHECK_THAT(w.message,
             Catch::Matchers::StartsWith("object '" + rh.objects[0] + "' ends in no place (estimated at ("));
  CHECK(rh.goal_strings() == std::vector<std::string>{"(on " + rh.objects[1] + " " + rh.objects[0] + ")"});
  CHECK(rh.task.unplaced == std::vector<hifes::ObjectIndex>{0});
  CHECK_NOTHROW(hifes::observe(held, strict));
  // A hand too slow to be seen moving (12 s to bring the dish over, 0.05 m/s at most): no event,
  // so the goal is wrong, and a warning says why; refused by strict; with v_thr lowered, right.
  HandScene slow_scene;
  slow_scene.come = 12.0, slow_scene.carry = false, slow_scene.duration = 16.0;
  const auto slow = test::hand_track(slow_scene);
  const auto rs = hifes::observe(slow);
  REQUIRE(rs.warnings.size() == 1);
  CHECK(rs.warnings.front().code == hifes::WarningCode::SlowMotion);
  CHECK(rs.warnings.front().object == std::optional<std::size_t>(1));
  CHECK_THAT(rs.warnings.front().message, Catch::Matchers::Contains("without moving at v_thr (0.08 m/s)"));
  CHECK(rs.events.empty());
  CHECK_THROWS_WITH(hifes::observe(slow, strict),
                    Catch::Matchers::StartsWith("strict: object 'dish-orange' is seen"));
  hifes::ObserveOptions lower;
  lower.params.v_thr = 0.03;
  const auto rl = hifes::observe(slow, lower);
  CHECK(rl.warnings.empty());
  CHECK(rl.goal_strings() ==
        std::vector<std::string>{"(at dish-green table)", "(on dish-orange dish-green)"});
  // No warning on any shipped or generated demonstration.
  for (const char* f : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    CHECK(hifes::observe(hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + f))
              .warnings.empty());
  }
  hifes::sim::PaperTaskOptions po;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    for (int t = 1; t <= 4; ++t)
      CHECK(hifes::observe(hifes::sim::generate(hifes::sim::paper_task(t, po), seed).track).warnings.empty());
    for (auto make : {test::stack_of_three, test::two_carriers, test::passing_by, test::into_and_out}) {
      CHECK(hifes::observe(hifes::sim::generate(make(po), seed).track).warnings.empty());
    }
  }
}

TEST_CASE("observe(seq) applies the track's # param lines, and explicit options override them",
          "[wild][params]") {
  auto seq = test::hand_track({});
  seq.set_param("d_near", 0.001);  // nothing is ever Near: no LOAD
  const auto g = outcome(seq).goals;
  CHECK(std::find(g.begin(), g.end(), "(on dish-orange dish-green)") == g.end());
  CHECK(hifes::observe(seq).state.params.d_near == 0.001);
  hifes::ObserveOptions o;
  o.params.d_near = 0.10;  // explicit: wins over the file
  CHECK(hifes::observe(seq, o).state.params.d_near == 0.10);
  CHECK(outcome(seq, o).goals == Facts{"(at dish-green shelf)", "(on dish-orange dish-green)"});
  hifes::ObserveOptions ignore;
  ignore.track_params = false;
  CHECK(hifes::observe(seq, ignore).state.params.d_near == hifes::Parameters{}.d_near);
  // The same as the CLI, which applies parameters_for() and its flags.
  CHECK(hifes::observe(seq).goal_strings() ==
        hifes::observe(seq, {hifes::parameters_for(seq), {}}).goal_strings());
  seq.set_param("v_thr", -1.0);
  CHECK_THROWS_AS(hifes::observe(seq), hifes::InvalidArgument);
}

TEST_CASE("why not: which condition failed, where, and what would have filled it", "[wild][why]") {
  auto sc = cup_on_tray_scene();
  const auto seq = test::hand_track(sc);
  const auto paper = hifes::observe(seq, hifes::ObserveOptions::paper());
  const std::string on = hifes::why_not(paper, "(on cup tray)");
  CHECK_THAT(on, Catch::Matchers::Contains("was not learned"));
  CHECK_THAT(on, Catch::Matchers::Contains("S_H = Independent"));
  CHECK_THAT(on, Catch::Matchers::Contains("needs visible support (switched off)"));
  CHECK_THAT(hifes::why_not(paper, "(as-mat? tray)"),
             Catch::Matchers::Contains("it needs an object put on tray"));
  const auto full = hifes::observe(seq);
  CHECK_THAT(hifes::why_not(full, "(on cup tray)"), Catch::Matchers::StartsWith("(on cup tray) holds"));
  CHECK_THAT(hifes::why_not(full, "(as-tray tray)"), Catch::Matchers::StartsWith("(as-tray tray) holds"));
  // Without K3 the stack of two dishes has no Near at the stop: the explanation names it.
  hifes::ObserveOptions no_k3;
  no_k3.rules.k3 = false;
  const auto r3 = hifes::observe(test::hand_track({}), no_k3);
  const std::string w3 = hifes::why_not(r3, "(on dish-orange dish-green)");
  CHECK_THAT(w3, Catch::Matchers::Contains("NO  S_D = Unknown (no rule filled it), needs Near"));
  CHECK_THAT(w3, Catch::Matchers::Contains("ok  S_H = One-way(dish-orange) (K1)"));
  // A cover lifted off: the in-relation ended, so it is no goal.
  HandScene cover;
  cover.bring = Bring::Over, cover.lower = "ball", cover.upper = "cup", cover.lower_height = 0.04,
  cover.upper_height = 0.08, cover.rise = 0;
  cover.lift_off = true;
  CHECK_THAT(hifes::why_not(hifes::observe(test::hand_track(cover)), "(in ball cup)"),
             Catch::Matchers::Contains("it ended, so it is no goal"));
  CHECK_THROWS_AS(hifes::why_not(full, "(on cup nobody)"), hifes::InvalidArgument);
  CHECK_THROWS_AS(hifes::why_not(full, "on cup tray"), hifes::InvalidArgument);
}
