// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/sim/script_io.hpp>

using hifes::sim::Visibility;

TEST_CASE("generator: a seed gives the same demonstration, another seed another", "[sim]") {
  const auto s = hifes::sim::paper_task(2);
  const auto a = hifes::sim::generate(s, 3), b = hifes::sim::generate(s, 3), c = hifes::sim::generate(s, 4);
  CHECK(a.track == b.track);
  CHECK_FALSE(a.track == c.track);
  CHECK(a.truth.goals == c.truth.goals);
}

TEST_CASE("generator: times increase with jitter and dropped frames around the nominal rate", "[sim]") {
  auto s = hifes::sim::paper_task(1);
  s.tracker.frame_drop = 0.1;
  const auto d = hifes::sim::generate(s, 1);
  const auto& t = d.track.times();
  double min_dt = 1e9, max_dt = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    min_dt = std::min(min_dt, t[i] - t[i - 1]);
    max_dt = std::max(max_dt, t[i] - t[i - 1]);
  }
  CHECK(min_dt >= 0.8 / 15.0 - 1e-3);
  CHECK(max_dt > 1.5 / 15.0);  // some frames were dropped
  CHECK(t.back() <= s.duration);
}

TEST_CASE("generator: noise has the configured spread on a still object", "[sim]") {
  auto s = hifes::sim::paper_task(1, {false, 0.0, 30.0, 0.002});
  s.actions.clear();
  const auto d = hifes::sim::generate(s, 2);
  double sum = 0, sum2 = 0;
  for (std::size_t n = 0; n < d.track.frame_count(); ++n) {
    const double e = d.track.at(n, 0).position.x() - d.truth.position[0][n].x();
    sum += e;
    sum2 += e * e;
  }
  const double m = static_cast<double>(d.track.frame_count());
  CHECK_THAT(std::sqrt(sum2 / m - (sum / m) * (sum / m)), Catch::Matchers::WithinAbs(0.002, 0.0004));
}

TEST_CASE("generator: visibility inside a box, under a stacked dish, out of view, in a frame-out", "[sim]") {
  const hifes::sim::PaperTaskOptions clean{true, 0.0, 15.0, 0.0};
  const auto t4 = hifes::sim::generate(hifes::sim::paper_task(4, clean), 1);
  const auto& vis = t4.truth.visibility[0];  // the penguin
  CHECK(vis.front() == Visibility::Visible);
  CHECK(vis.back() == Visibility::InsideBox);
  CHECK(t4.truth.hidden_by[0].back() == 1);
  CHECK(std::count(vis.begin(), vis.end(), Visibility::FrameOut) > 0);
  for (std::size_t n = 0; n < t4.track.frame_count(); ++n) {
    CHECK(t4.track.at(n, 0).recognized == (vis[n] == Visibility::Visible));
  }
  const auto t2 = hifes::sim::generate(hifes::sim::paper_task(2, clean), 1);
  CHECK(t2.truth.visibility[0].back() == Visibility::Covered);  // green under orange
  CHECK(t2.truth.visibility[1].back() == Visibility::Visible);
  auto s = hifes::sim::paper_task(1, clean);
  s.tracker.view_max.y() = 0.8;  // the shelf is out of view
  const auto t1 = hifes::sim::generate(s, 1);
  CHECK(t1.truth.visibility[0].back() == Visibility::OutOfView);
}

TEST_CASE("generator: ground truth comes from the script's own semantics", "[sim]") {
  const auto d = hifes::sim::generate(test::stack_of_three(), 0);
  CHECK(d.truth.goals ==
        std::vector<std::string>{"(at dish-a shelf)", "(on dish-b dish-a)", "(on dish-c dish-b)"});
  CHECK(d.truth.usages == std::vector<std::string>{"(as-mat dish-a)", "(as-mat dish-b)", "(as-tray dish-a)",
                                                   "(as-tray dish-b)"});
  const auto io = hifes::sim::generate(test::into_and_out(), 0);
  CHECK(io.truth.usages == std::vector<std::string>{"(as-storage orange-box)"});
  // riders move with their carrier
  CHECK((d.truth.position[2].back() - d.truth.position[0].back() - Eigen::Vector3d(0, 0, 0.04)).norm() <
        1e-9);
}

TEST_CASE("generator rejects bad scripts clearly", "[sim][errors]") {
  auto s = hifes::sim::paper_task(1);
  s.actions[0].object = "spoon";
  CHECK_THROWS_AS(hifes::sim::generate(s, 0), hifes::InvalidArgument);
  s = hifes::sim::paper_task(1);
  s.tracker.rate_hz = 0;
  CHECK_THROWS_AS(hifes::sim::generate(s, 0), hifes::InvalidArgument);
  s = hifes::sim::paper_task(1);
  s.duration = 1e9;
  CHECK_THROWS_AS(hifes::sim::generate(s, 0), hifes::InvalidArgument);
  CHECK_THROWS_AS(hifes::sim::paper_task(5), hifes::InvalidArgument);
}

TEST_CASE("script files describe demonstrations and report faults by line and column", "[sim][script]") {
  std::istringstream in(
      "# hifes-script 1\nduration 11   # seconds\nrate 15\ndropout 0\n"
      "place table 0.25 -0.55 0.65 0.95 0.55 0.95\nplace shelf 0.30 0.85 0.95 0.95 1.55 1.30\n"
      "object red-penguin toy 0.04 0.10 0.55 0.20 0.75\nobject orange-box box 0.09 0.12 0.55 -0.15 0.76\n"
      "put-into 1.0 2.5 red-penguin orange-box\nmove 5.0 4.0 orange-box 0.60 1.15 1.06\nframe-out 6 8\n");
  const auto script = hifes::sim::read_script(in, "t4.script");
  const auto d = hifes::sim::generate(script, 1);
  const auto r = hifes::observe(d.track);
  CHECK(r.goal_strings() == d.truth.goals);
  CHECK(r.usage_strings() ==
        std::vector<std::string>{"(as-container orange-box)", "(as-storage orange-box)"});
  const auto err = [](const std::string& text) {
    std::istringstream s(text);
    try {
      (void)hifes::sim::read_script(s, "x.script");
    } catch (const hifes::ParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(err(""), Contains("x.script:1:1:"));
  CHECK_THAT(err("# hifes-script 1\nobject a spoon 1 1 0 0 0\n"),
             Contains("x.script:2:10:") && Contains("shape"));
  CHECK_THAT(err("# hifes-script 1\nobject a dish 1 1 0 0 zero\n"), Contains("x.script:2:23:"));
  CHECK_THAT(err("# hifes-script 1\nwiggle 1\n"), Contains("x.script:2:1:"));
  CHECK_THAT(err("# hifes-script 1\nrate 15 16\n"), Contains("x.script:2:9:"));
  CHECK_THAT(err("# hifes-script 1\nrate 15\n"), Contains("at least one 'object'"));
  // What only the whole script shows, at the line it concerns.
  const std::string two =
      "# hifes-script 1\nduration 10\nobject a dish 0.1 0.02 0 0 0\nobject b dish 0.1 0.02 0.5 0 0\n";
  CHECK_THAT(err(two + "put-on 1 2 a a\n"),
             Contains("x.script:5:1: expected two objects, found 'a' put on itself"));
  CHECK_THAT(err(two + "put-into 1 2 b b\n"), Contains("x.script:5:1:") && Contains("put into itself"));
  CHECK_THAT(
      err(two + "put-on 1 2 a b\nput-on 4 2 b a\nmove 7 2 a 1 1 1\n"),
      Contains("x.script:6:1: expected no cycle, found 'b' put on 'a', which already rests on or in it"));
  CHECK_THAT(err(two + "frame-out 8 6\n"),
             Contains("x.script:5:1: expected a frame-out that ends after it starts, found 8 to 6"));
  CHECK_THAT(err(two + "frame-out 8 12\n"),
             Contains("x.script:5:1: expected a frame-out inside the duration"));
  CHECK_THAT(err(two + "move 9 2 a 1 1 1\n"), Contains("x.script:5:1: expected an action that ends by the "
                                                       "script's duration (10 s), found one ending at 11 s"));
  CHECK_THAT(err(two + "object A dish 0.1 0.02 1 0 0\n"),
             Contains("x.script:5:1: expected each object once, found 'a' again"));
  CHECK_THAT(err(two + "put-on 1 2 a spoon\n"),
             Contains("x.script:5:1: expected an object of the script, found unknown 'spoon'"));
  // A cycle that only the geometry shows (a 504 m toy under the box it is then put into): the
  // generator refuses it instead of walking the cycle for ever (found by the fuzzer).
  {
    std::istringstream huge(
        "# hifes-script 1\nduration 4\nrate 5\nobject toy toy 504 0.10 0.55 0.20 0.65\n"
        "object box box 0.09 0.12 0.55 -0.15 0.76\nput-into 0.0 2.5 toy box\n");
    const auto huge_script = hifes::sim::read_script(huge, "huge.script");
    CHECK_THROWS_WITH(hifes::sim::generate(huge_script, 1),
                      Contains("'toy' would rest on or in 'box', which rests on or in it"));
  }
  // Settings in their range, at their value; cover and sink faults at their action's line.
  CHECK_THAT(err("# hifes-script 1\nrate 5000\n"),
             Contains("x.script:2:6: expected rate in (0, 1000] Hz, found 5000"));
  CHECK_THAT(err("# hifes-script 1\nduration 0\n"),
             Contains("x.script:2:10: expected duration in (0, 1e5] s, found 0"));
  CHECK_THAT(err("# hifes-script 1\ndropout 1.5\n"),
             Contains("x.script:2:9: expected dropout in [0, 1], found 1.5"));
  CHECK_THAT(err("# hifes-script 1\njitter 1\n"),
             Contains("x.script:2:8: expected jitter in [0, 1), found 1"));
  CHECK_THAT(err(two + "cover 1 2 a b\n"),
             Contains("x.script:5:1: expected a box or a cup to turn over, found 'a'"));
  CHECK_THAT(err(two + "object c box 0.05 0.01 1 0 0\ncover 1 2 c a\n"),
             Contains("x.script:6:1: expected 'a' to fit under 'c'"));
  CHECK_THAT(err(two + "put-on 1 2 a b 0.5\n"),
             Contains("x.script:5:1: expected a sink less than the height of 'b' (0.02 m), found 0.5"));
  CHECK_THAT(err(two + "put-into 1 2 a b 0.01\n"), Contains("x.script:5:"));
  // Moving a away from b ends the relation, so putting b on a afterwards is no cycle.
  CHECK(err(two + "put-on 1 2 a b\nmove 4 2 a 1 0 0\nput-on 7 2 b a\n").empty());
}

TEST_CASE(
    "a script beyond GeneratorLimits is a LimitError at its rate or duration line, before anything is "
    "generated",
    "[sim][script][limits]") {
  using Catch::Matchers::Contains;
  using hifes::sim::GeneratorLimits;
  // frames = floor(duration x rate) + 1, so duration = (limit / objects - 1) / rate is the
  // largest that fits; a hundredth of a second more does not.
  const double rate = 1000.0;
  const std::size_t objects = 2;
  const double fits = static_cast<double>(GeneratorLimits::max_observations / objects - 1) / rate;
  const auto script_text = [&](double duration) {
    return "# hifes-script 1\nrate 1000\nduration " + hifes::detail::format_number(duration) +
           "\nobject a dish 0.1 0.02 0 0 0.7\nobject b dish 0.1 0.02 0.5 0 0.7\n";
  };
  {
    std::istringstream in(script_text(fits));
    const auto s = hifes::sim::read_script(in, "fits.script");
    CHECK_FALSE(hifes::sim::size_fault(s).has_value());
  }
  std::istringstream in(script_text(fits + 0.01));
  try {
    (void)hifes::sim::read_script(in, "big.script");
    FAIL("a script beyond the limit was read");
  } catch (const hifes::LimitError& e) {
    CHECK(e.line() == 3);  // the duration line, the later of the two
    CHECK_THAT(std::string(e.what()), Contains("big.script:3:1: expected at most " +
                                               std::to_string(GeneratorLimits::max_observations) +
                                               " observations (duration x rate x objects)"));
  }
  // In code, generate() refuses it the same way, as a LimitError.
  auto s = hifes::sim::paper_task(1);
  s.duration = 1e5;
  s.tracker.rate_hz = 1000.0;
  CHECK_THROWS_AS(hifes::sim::generate(s, 0), hifes::LimitError);
}
