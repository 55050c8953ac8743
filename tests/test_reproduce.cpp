// SPDX-License-Identifier: BSD-3-Clause
// The pipeline as one library call: hifes::reproduce() against the same stages called one by one,
// on the shipped demonstrations and on hand-written tracks; its negative answers; its writers.
#include <hifes/report/states.hpp>
#include <hifes/reproduce.hpp>
#include <hifes/track/io.hpp>

#include "catch.hpp"
#include "hand_tracks.hpp"
#include "helpers.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

namespace {

hifes::TrackSequence<double> shipped(const std::string& name) {
  return hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + name);
}

// The plan of @p seq by the stages one at a time (the pipeline's documented composition).
std::vector<std::string> by_stages(const hifes::TrackSequence<double>& seq) {
  const auto r = hifes::observe(seq);
  const auto task = hifes::plan::ground(hifes::tidy_domain(),
                                        hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq)));
  const auto result = hifes::plan::astar(task);
  std::vector<std::string> out;
  for (auto a : result.plan) out.push_back(hifes::paper_form(task.actions[a]));
  return out;
}

}  // namespace

TEST_CASE(
    "reproduce() on the shipped demonstrations: the stages' plan, validated, reaching the learned goals",
    "[reproduce]") {
  for (const char* file : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    INFO(file);
    const auto seq = shipped(file);
    const auto r = hifes::reproduce(seq);
    REQUIRE(r.planned());
    CHECK(r.why.empty());
    CHECK(r.steps() == by_stages(seq));
    CHECK(r.observed.goal_strings() == hifes::observe(seq).goal_strings());
    CHECK(hifes::plan::validate(r.task, r.plan()).valid);
    // the task is the one of the problem text: it parses to the same ground task
    const auto again = hifes::plan::ground(
        hifes::tidy_domain(), hifes::pddl::parse_problem(r.problem_pddl, hifes::tidy_domain(), "p"));
    CHECK(again.actions.size() == r.task.actions.size());
    CHECK(!r.motion.has_value());
  }
}

TEST_CASE("reproduce() on hand-written tracks: a stack at 10 and 30 Hz is planned as the stages plan it",
          "[reproduce]") {
  for (double hz : {10.0, 30.0}) {
    INFO(hz);
    test::HandScene sc;
    sc.hz = hz;
    const auto seq = test::hand_track(sc);
    const auto r = hifes::reproduce(seq);
    REQUIRE(r.planned());
    CHECK(r.steps() == by_stages(seq));
    // the plan ends with the learned goals true: the last state satisfies every goal of the task
    CHECK(hifes::plan::validate(r.task, r.plan()).valid);
    CHECK_FALSE(r.plan().empty());
  }
}

TEST_CASE("reproduce() on hand-written stacks of three and four dishes built where they stand, any order",
          "[reproduce][stack]") {
  // Dishes never carried together are mats, not trays: the robot builds the stack from the
  // bottom up, each dish onto the one below, which stands on the table (no plan existed for three
  // before the domain's `stands`).
  const std::vector<std::string> names{"plate", "bowl", "saucer", "cup"};
  const auto upper = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
  };
  for (const std::size_t n : {std::size_t{3}, std::size_t{4}}) {
    const std::vector<std::string> dishes(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<std::string> goals{"(at plate table)"}, usages;
    for (std::size_t k = 1; k < n; ++k) {
      goals.push_back("(on " + dishes[k] + " " + dishes[k - 1] + ")");
      usages.push_back("(as-mat " + dishes[k - 1] + ")");
    }
    std::sort(goals.begin(), goals.end());
    std::sort(usages.begin(), usages.end());
    for (double hz : {10.0, 30.0}) {
      std::vector<std::size_t> order(n);
      std::iota(order.begin(), order.end(), std::size_t{0});
      for (bool reversed : {false, true}) {
        if (reversed) std::reverse(order.begin(), order.end());
        INFO(n << " dishes at " << hz << " Hz" << (reversed ? ", listed top first" : ""));
        test::StackScene sc;
        sc.hz = hz, sc.order = order;
        const auto seq = test::stack_track(dishes, sc);
        const auto r = hifes::reproduce(seq);
        CHECK(r.observed.goal_strings() == goals);
        CHECK(r.observed.usage_strings() == usages);
        REQUIRE(r.planned());
        CHECK(hifes::plan::validate(r.task, r.plan()).valid);
        // each dish but the bottom one picked up and put on the one below, bottom first
        std::vector<std::string> expected;
        for (std::size_t k = 1; k < n; ++k) {
          expected.push_back("(HOLD AERO " + upper(dishes[k]) + " ARM TABLE)");
          expected.push_back("(PLACE-ON-MAT AERO " + upper(dishes[k]) + " ARM " + upper(dishes[k - 1]) +
                             " TABLE)");
        }
        CHECK(r.steps() == expected);
      }
    }
  }
}

TEST_CASE("tidy_problem from a start already stacked: what rests on a stack of mats stands at its place",
          "[reproduce][stack]") {
  // Learned from a hand-written stack of three: plate, bowl and saucer are mats, no trays.
  const auto seq = test::stack_track({"plate", "bowl", "saucer"});
  const auto r = hifes::observe(seq);
  REQUIRE(r.usage_strings() == std::vector<std::string>{"(as-mat bowl)", "(as-mat plate)"});
  // From code: the bowl already on the plate, the saucer on the shelf, the robot at the table.
  hifes::TidyState start;
  start.at = {{"plate", "table"}, {"saucer", "shelf"}};
  start.on = {{"bowl", "plate"}};
  start.robot_at = "table";
  const auto problem = hifes::tidy_problem(r, seq, start);
  const auto text = hifes::pddl::to_pddl(problem);
  CHECK_THAT(text, Catch::Matchers::Contains("(stands bowl table)") &&
                       Catch::Matchers::Contains("on a stack of mats that rests there"));
  const auto task = hifes::plan::ground(hifes::tidy_domain(), problem);
  const auto res = hifes::plan::astar(task);
  REQUIRE(res.status == hifes::plan::PlanStatus::Solved);
  // fetch the saucer and put it on the bowl where the stack stands (without the bowl's stands,
  // the bowl would have to be taken off and put back first: 6)
  std::vector<std::string> steps;
  for (auto a : res.plan) steps.push_back(hifes::paper_form(task.actions[a]));
  CHECK(steps == std::vector<std::string>{"(MOVE AERO TABLE SHELF)", "(HOLD AERO SAUCER ARM SHELF)",
                                          "(MOVE AERO SHELF TABLE)",
                                          "(PLACE-ON-MAT AERO SAUCER ARM BOWL TABLE)"});
}

TEST_CASE("reproduce() on hand-written tracks: a dish on a dish on a tray, the tray carried: both are trays",
          "[reproduce][stack]") {
  // The dish on the tray is hidden under the one on it while the tray is carried: it moves with
  // its occluder (K5), which moves with the tray, so the tray carried it (moves_with()).
  const std::vector<std::string> names{"tray", "plate", "bowl"};
  for (double hz : {10.0, 30.0}) {
    for (bool reversed : {false, true}) {
      INFO(hz << " Hz" << (reversed ? ", listed top first" : ""));
      test::StackScene sc;
      sc.hz = hz, sc.bottom_seen = true, sc.carry = true;
      if (reversed) sc.order = {2, 1, 0};
      const auto r = hifes::reproduce(test::stack_track(names, sc));
      CHECK(r.observed.goal_strings() ==
            std::vector<std::string>{"(at tray shelf)", "(on bowl plate)", "(on plate tray)"});
      CHECK(r.observed.usage_strings() ==
            std::vector<std::string>{"(as-mat plate)", "(as-mat tray)", "(as-tray plate)", "(as-tray tray)"});
      REQUIRE(r.planned());
      // the stack built top down on the table (the bowl on the plate, the plate with it onto the
      // tray), then carried once
      std::vector<std::string> expected{
          "(HOLD AERO BOWL ARM TABLE)",  "(PLACE-ON-OBJ AERO BOWL ARM PLATE TABLE)",
          "(HOLD AERO PLATE ARM TABLE)", "(PLACE-ON-OBJ AERO PLATE ARM TRAY TABLE)",
          "(HOLD AERO TRAY ARM TABLE)",  "(MOVE AERO TABLE SHELF)",
          "(PLACE AERO TRAY ARM SHELF)"};
      CHECK(r.steps() == expected);
    }
  }
}

TEST_CASE("reproduce() passes its options to each stage", "[reproduce]") {
  const auto seq = shipped("t4.csv");
  hifes::PipelineOptions opt;
  opt.observe = hifes::ObserveOptions::paper();
  const auto r = hifes::reproduce(seq, opt);
  CHECK(r.observed.goal_strings() == hifes::observe(seq, hifes::ObserveOptions::paper()).goal_strings());
  opt = {};
  opt.problem.hands = hifes::Hands::TwoObjects;
  const auto two = hifes::reproduce(seq, opt);
  REQUIRE(two.planned());
  CHECK(two.problem_pddl.find("left-arm") != std::string::npos);
  CHECK(two.plan().size() <= hifes::reproduce(seq).plan().size());  // two hands never need more actions
}

TEST_CASE("reproduce(): a budget reached is a status with what the search proved, not an error",
          "[reproduce]") {
  hifes::PipelineOptions opt;
  opt.planner.max_expansions = 1;
  const auto r = hifes::reproduce(shipped("t2.csv"), opt);
  CHECK(r.status == hifes::PipelineStatus::LimitReached);
  CHECK_FALSE(r.planned());
  CHECK(r.plan().empty());
  CHECK(r.steps().empty());
  CHECK(r.why.find("expansions limit") != std::string::npos);
  CHECK(r.why.find("at least " + std::to_string(r.search.lower_bound) + " actions") != std::string::npos);
  CHECK(std::string(hifes::to_string(r.status)) == "limit reached");
}

TEST_CASE("reproduce() with motion: one motion per object-handling step", "[reproduce][motion]") {
  hifes::PipelineOptions opt;
  opt.motion = true;
  const auto r = hifes::reproduce(shipped("t4.csv"), opt);
  REQUIRE(r.planned());
  REQUIRE(r.motion.has_value());
  std::size_t handling = 0;
  for (const auto& s : r.steps()) handling += s.rfind("(MOVE", 0) == 0 ? 0U : 1U;
  CHECK(r.motion->steps.size() == handling);
  CHECK(r.motion->ok());
}

TEST_CASE("write_reproduction(): domain, problem and a plan file that reads back and validates",
          "[reproduce]") {
  const auto r = hifes::reproduce(shipped("t3.csv"));
  REQUIRE(r.planned());
  const std::string dir = std::string(HIFES_TEST_TMP) + "/write_reproduction";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  hifes::write_reproduction(dir, r);
  CHECK(test::slurp(dir + "/domain.pddl") == hifes::tidy_domain_pddl());
  CHECK(test::slurp(dir + "/problem.pddl") == r.problem_pddl);
  const auto plan = hifes::plan::parse_plan(r.task, test::slurp(dir + "/plan.txt"), "plan.txt");
  CHECK(plan == r.plan());
  CHECK(test::slurp(dir + "/plan.txt").find("; cost = " + std::to_string(r.plan().size()) + " (unit cost)") !=
        std::string::npos);
  // a folder that does not exist: the error names the file
  try {
    hifes::write_reproduction(dir + "/missing/below", r);
    FAIL("expected InvalidArgument");
  } catch (const hifes::InvalidArgument& e) {
    CHECK(std::string(e.what()).find("missing/below/domain.pddl: cannot write") != std::string::npos);
  }
}

TEST_CASE("ObserveOptions::disable names rules, the gate and extensions, any case", "[reproduce][observe]") {
  hifes::ObserveOptions o;
  CHECK(o.disable("K3"));
  CHECK_FALSE(o.rules.k3);
  CHECK(o.rules.k2);
  CHECK(o.disable("gate"));
  CHECK_FALSE(o.gate);
  const hifes::ObserveOptions before = o;
  CHECK_FALSE(o.disable("k7"));
  CHECK_FALSE(o.disable(""));
  CHECK(o.rules == before.rules);
  CHECK(o.ext == before.ext);
  CHECK(o.disable("partial-occlusion"));
  CHECK_FALSE(o.ext.partial_occlusion);
}

TEST_CASE("write_state_table: a line per frame, a column group per object and pair, rule marks",
          "[reproduce][report]") {
  const auto seq = shipped("t1.csv");
  const auto r = hifes::observe(seq);
  std::ostringstream out;
  hifes::write_state_table(out, r);
  std::istringstream in(out.str());
  std::string header, legend, line;
  std::getline(in, header);
  std::getline(in, legend);
  std::size_t rows = 0, marked = 0;
  while (std::getline(in, line)) {
    ++rows;
    // 1 time + one group per object + one per pair, separated by " | "
    std::size_t bars = 0;
    for (std::size_t p = line.find(" | "); p != std::string::npos; p = line.find(" | ", p + 1)) ++bars;
    CHECK(bars == r.objects.size() + r.state.states.pair_count());
    marked += line.find("[K") != std::string::npos ? 1U : 0U;
  }
  CHECK(rows == r.state.frame_count());
  CHECK(header.rfind("# time | " + r.objects[0] + ": recog move", 0) == 0);
  // a line is marked exactly when a value of its frame was filled by a rule
  const auto filled = [](hifes::Source src) {
    return src != hifes::Source::Observed && src != hifes::Source::Unknown;
  };
  std::size_t expected = 0;
  const auto& st = r.state.states;
  for (std::size_t n = 0; n < st.frame_count(); ++n) {
    bool any = false;
    for (const auto& o : st.objects()) any = any || filled(o.movement.source(n));
    for (std::size_t i = 0; i < st.pair_count(); ++i) {
      const auto p = st.pair_at(i);
      any = any || filled(p.distance.source(n)) || filled(p.co_movement.source(n)) ||
            filled(p.hierarchy.source(n));
    }
    expected += any ? 1U : 0U;
  }
  CHECK(marked == expected);
  CHECK(marked > 0);  // t1 hides a dish under the other: K1..K6 fill values
}
