// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"
#include "planning_problems.hpp"

#include <hifes/detail/random.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_problem.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

std::vector<std::string> plan_text(const hifes::plan::Task& t, const hifes::plan::PlanResult& r) {
  std::vector<std::string> out;
  for (auto a : r.plan) out.push_back(hifes::paper_form(t.actions[a]));
  return out;
}

struct Planned {
  hifes::plan::Task task;
  hifes::plan::PlanResult result;
};

Planned plan_shipped(const std::string& file, hifes::Hands hands = hifes::Hands::OneObject) {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + file);
  const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto domain = hifes::tidy_domain();
  hifes::ReproduceOptions opt;
  opt.hands = hifes::Hands(hands);
  const auto problem = hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq), opt);
  const auto task =
      hifes::plan::ground(domain, hifes::pddl::parse_problem(hifes::pddl::to_pddl(problem), domain));
  auto result = hifes::plan::astar(task);
  return {task, std::move(result)};
}

}  // namespace

TEST_CASE("R1, R2 and R4: the paper's plans of Fig. 6 from the shipped T1, T2, T4", "[planner][paper]") {
  // Fig. 6, as multisets of actions (order of independent steps may differ).
  const std::vector<std::string> r1{"(HOLD AERO DISH-GREEN ARM TABLE)",  "(MOVE AERO TABLE SHELF)",
                                    "(PLACE AERO DISH-GREEN ARM SHELF)", "(MOVE AERO SHELF TABLE)",
                                    "(HOLD AERO DISH-ORANGE ARM TABLE)", "(MOVE AERO TABLE SHELF)",
                                    "(PLACE AERO DISH-ORANGE ARM SHELF)"};
  const std::vector<std::string> r2{
      "(HOLD AERO DISH-ORANGE ARM TABLE)", "(PLACE-ON-OBJ AERO DISH-ORANGE ARM DISH-GREEN TABLE)",
      "(HOLD AERO DISH-GREEN ARM TABLE)", "(MOVE AERO TABLE SHELF)", "(PLACE AERO DISH-GREEN ARM SHELF)"};
  const std::vector<std::string> r4{
      "(HOLD AERO RED-PENGUIN ARM TABLE)", "(PUT-INTO-OBJ AERO RED-PENGUIN ARM ORANGE-BOX TABLE)",
      "(HOLD AERO ORANGE-BOX ARM TABLE)", "(MOVE AERO TABLE SHELF)", "(PLACE AERO ORANGE-BOX ARM SHELF)"};
  const std::pair<const char*, const std::vector<std::string>*> cases[] = {
      {"t1.csv", &r1}, {"t2.csv", &r2}, {"t4.csv", &r4}};
  for (const auto& [file, expected] : cases) {
    INFO(file);
    const auto rep = plan_shipped(file);
    REQUIRE(rep.result.status == hifes::plan::PlanStatus::Solved);
    auto got = plan_text(rep.task, rep.result);
    CHECK(got.size() == expected->size());
    CHECK(hifes::plan::validate(rep.task, rep.result.plan).valid);
    auto a = got, b = *expected;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
  }
}

TEST_CASE("a usage not learned is never used: T1's learning never stacks or puts into", "[planner]") {
  const auto rep = plan_shipped("t1.csv");
  for (const auto& a : rep.task.actions) {
    CHECK(a.name != "place-on-obj");
    CHECK(a.name != "put-into-obj");
    CHECK(a.name != "place-on-mat");
    CHECK(a.name != "put-into-storage");
  }
}

TEST_CASE("two hands: the robot carries two objects at once when it may", "[planner]") {
  const auto one = plan_shipped("t1.csv");
  const auto two = plan_shipped("t1.csv", hifes::Hands::TwoObjects);
  CHECK(one.result.plan.size() == 7);
  CHECK(two.result.plan.size() == 5);  // hold, hold, move, place, place
  CHECK(hifes::plan::validate(two.task, two.result.plan).valid);
}

TEST_CASE("A* is optimal: its plans are as short as breadth-first search's, and valid",
          "[planner][optimal]") {
  const auto domain = hifes::tidy_domain();
  for (auto f : test::all_families) {
    for (int n = 2; n <= (f == test::Family::Independent ? 8 : 5); n += f == test::Family::Pairs ? 2 : 1) {
      for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
        INFO(test::family_name(f) << " " << n << (hands == hifes::Hands::TwoObjects ? " two hands" : ""));
        const auto task = hifes::plan::ground(domain, test::tidy_family(f, n, hands));
        const auto a = hifes::plan::astar(task);
        const auto b = hifes::plan::breadth_first(task);
        REQUIRE(a.status == hifes::plan::PlanStatus::Solved);
        REQUIRE(b.status == hifes::plan::PlanStatus::Solved);
        CHECK(a.plan.size() == b.plan.size());
        CHECK(static_cast<int>(a.plan.size()) == test::optimal_length(f, n, hands));
        CHECK(hifes::plan::validate(task, a.plan).valid);
        const auto nosym = hifes::plan::astar(task, {false, true, 20'000'000, 300.0});
        CHECK(nosym.plan.size() == a.plan.size());
      }
    }
  }
}

TEST_CASE("large tidying problems: 16 and 32 objects, optimal, without sweeping plateaus",
          "[planner][optimal]") {
  // The optimal lengths are known in closed form (4n - 1 carrying one at a time, 2n + 1 stacking
  // or putting into; each action counted is needed). Stacking distinct trays has 2^(n-1) partial
  // stacks of equal f; the expansion bound fails if the search sweeps them.
  const auto domain = hifes::tidy_domain();
  for (auto f : {test::Family::Independent, test::Family::Stacked, test::Family::Container}) {
    for (int n : {16, 32}) {
      INFO(test::family_name(f) << " " << n);
      const auto task = hifes::plan::ground(domain, test::tidy_family(f, n));
      const auto r = hifes::plan::astar(task);
      REQUIRE(r.status == hifes::plan::PlanStatus::Solved);
      CHECK(static_cast<int>(r.plan.size()) == test::optimal_length(f, n));
      CHECK(hifes::plan::validate(task, r.plan).valid);
      CHECK(r.expanded <= 2 * r.plan.size() + 2);
    }
  }
}

TEST_CASE("A* equals breadth-first search on random tidying problems", "[planner][optimal]") {
  const auto domain = hifes::tidy_domain();
  hifes::detail::Rng rng(42);  // the library's generator: the same problems on every standard library
  for (int trial = 0; trial < 40; ++trial) {
    // 3-5 items with random usages, random start places and random goals among them.
    const int n = 3 + trial % 3;
    hifes::pddl::Problem p;
    p.name = "random";
    p.domain = "hifes-tidy";
    p.objects = {{"aero", "robot", {}, {}},
                 {"arm", "arm", {}, {}},
                 {"table", "place", {}, {}},
                 {"shelf", "place", {}, {}}};
    p.init = {{"robot-at", {"aero", trial % 2 ? "table" : "shelf"}, {}, ""}, {"free", {"arm"}, {}, ""}};
    std::vector<std::string> items;
    for (int i = 0; i < n; ++i) {
      const std::string o = "o" + std::to_string(i);
      items.push_back(o);
      p.objects.push_back({o, "item", {}, {}});
      const std::string place = rng.next() % 2 ? "table" : "shelf";
      p.init.push_back({"at", {o, place}, {}, ""});
      p.init.push_back({"stands", {o, place}, {}, ""});
      p.init.push_back({"clear", {o}, {}, ""});
      p.init.push_back({"liftable", {o}, {}, ""});
      const auto u = rng.next() % 4;
      if (u == 1) p.init.push_back({"as-mat", {o}, {}, ""}), p.init.push_back({"as-tray", {o}, {}, ""});
      if (u == 2)
        p.init.push_back({"as-storage", {o}, {}, ""}), p.init.push_back({"as-container", {o}, {}, ""});
      if (u == 3) p.init.push_back({"as-mat", {o}, {}, ""}), p.init.push_back({"mat-only", {o}, {}, ""});
    }
    for (int i = 0; i < n; ++i) {
      const auto g = rng.next() % 4;
      const std::string& o = items[static_cast<std::size_t>(i)];
      const std::string& other = items[static_cast<std::size_t>((i + 1) % n)];
      if (g == 0) p.goal.push_back({"at", {o, "shelf"}, {}, ""});
      if (g == 1) p.goal.push_back({"at", {o, "table"}, {}, ""});
      if (g == 2 && i + 1 < n) p.goal.push_back({"on", {o, other}, {}, ""});
      if (g == 3 && i + 1 < n) p.goal.push_back({"in", {o, other}, {}, ""});
    }
    INFO("trial " << trial << "\n" << hifes::pddl::to_pddl(p));
    const auto task = hifes::plan::ground(domain, p);
    const auto a = hifes::plan::astar(task);
    const auto b = hifes::plan::breadth_first(task);
    REQUIRE(a.status == b.status);
    if (a.status == hifes::plan::PlanStatus::Solved) {
      CHECK(a.plan.size() == b.plan.size());
      CHECK(hifes::plan::validate(task, a.plan).valid);
    }
  }
}

TEST_CASE("the validator rejects plans that break a precondition or miss the goal", "[planner]") {
  const auto rep = plan_shipped("t2.csv");
  auto plan = rep.result.plan;
  CHECK(hifes::plan::validate(rep.task, plan).valid);
  auto missing = plan;
  missing.pop_back();
  const auto v1 = hifes::plan::validate(rep.task, missing);
  CHECK_FALSE(v1.valid);
  CHECK_THAT(v1.message, Catch::Matchers::Contains("goal"));
  auto swapped = plan;
  std::swap(swapped[0], swapped[1]);
  const auto v2 = hifes::plan::validate(rep.task, swapped);
  CHECK_FALSE(v2.valid);
  CHECK(v2.failed_step == 0);
  CHECK_THAT(v2.message, Catch::Matchers::Contains("precondition"));
  std::string text;
  for (auto a : plan) text += rep.task.actions[a].text() + "\n";
  CHECK(hifes::plan::parse_plan(rep.task, "; comment\n" + text) == plan);
  CHECK_THROWS_AS(hifes::plan::parse_plan(rep.task, "(fly aero)\n"), hifes::ParseError);
  // A ':' with no action after it is an unknown line, not a read past its end (found by the fuzzer).
  CHECK_THROWS_AS(hifes::plan::parse_plan(rep.task, "0: hold\n"), hifes::ParseError);
  CHECK(hifes::plan::parse_plan(rep.task, "0: " + rep.task.actions[plan[0]].text() + "\n").size() == 1);
}

TEST_CASE("read_task and read_plan_file: the files hifes plan and hifes validate read", "[planner][pddl]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t3.csv");
  const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto problem = hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq), {});
  const std::string dir = std::string(HIFES_TEST_TMP) + "/read_task";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/domain.pddl") << hifes::pddl::to_pddl(hifes::tidy_domain());
  std::ofstream(dir + "/problem.pddl") << hifes::pddl::to_pddl(problem);
  const auto task = hifes::plan::read_task(dir + "/domain.pddl", dir + "/problem.pddl");
  const auto domain = hifes::tidy_domain();
  const auto direct =
      hifes::plan::ground(domain, hifes::pddl::parse_problem(hifes::pddl::to_pddl(problem), domain));
  REQUIRE(task.actions.size() == direct.actions.size());
  for (std::size_t a = 0; a < task.actions.size(); ++a)
    CHECK(task.actions[a].text() == direct.actions[a].text());
  const auto found = hifes::plan::astar(task, {});
  REQUIRE(found.status == hifes::plan::PlanStatus::Solved);
  std::ofstream(dir + "/plan.txt") << [&] {
    std::ostringstream o;
    hifes::plan::write_plan(o, task, found.plan);
    return o.str();
  }();
  CHECK(hifes::plan::read_plan_file(task, dir + "/plan.txt") == found.plan);
  // Errors name the file: a missing one, and the line of an action the problem does not have.
  CHECK_THROWS_WITH(hifes::plan::read_task(dir + "/none.pddl", dir + "/problem.pddl"),
                    Catch::Matchers::Contains(dir + "/none.pddl"));
  std::ofstream(dir + "/bad-plan.txt") << "; a comment\n(fly aero)\n";
  CHECK_THROWS_WITH(hifes::plan::read_plan_file(task, dir + "/bad-plan.txt"),
                    Catch::Matchers::Contains(dir + "/bad-plan.txt:2:1"));
}

TEST_CASE("unsolvable problems are reported as such", "[planner]") {
  const auto domain = hifes::tidy_domain();
  auto p = test::tidy_family(test::Family::Independent, 2);
  p.goal.push_back({"on", {"dish-1", "dish-2"}, {}, ""});  // no usage learned: cannot stack
  const auto task = hifes::plan::ground(domain, p);
  CHECK(hifes::plan::astar(task).status == hifes::plan::PlanStatus::Unsolvable);
  CHECK(hifes::plan::breadth_first(task).status == hifes::plan::PlanStatus::Unsolvable);
}

TEST_CASE("the emitted problem is sorted, commented and deterministic", "[planner][emit]") {
  const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/t4.csv");
  const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
  const auto p1 = hifes::pddl::to_pddl(hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq)));
  const auto p2 = hifes::pddl::to_pddl(hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq)));
  CHECK(p1 == p2);
  using Catch::Matchers::Contains;
  CHECK_THAT(p1, Contains("(as-storage orange-box)") && Contains("learned: red-penguin put into orange-box"));
  CHECK_THAT(p1, Contains("(in red-penguin orange-box)") && Contains("(at orange-box shelf)"));
  CHECK_THAT(p1, Contains("(at red-penguin table)") && Contains("first frame"));
  const auto parsed = hifes::pddl::parse_problem(p1, hifes::tidy_domain());
  CHECK(std::is_sorted(parsed.init.begin(), parsed.init.end()));
  CHECK(std::is_sorted(parsed.goal.begin(), parsed.goal.end()));
  // Any initial state from code.
  hifes::TidyState s;
  s.at = {{"red-penguin", "shelf"}, {"orange-box", "table"}};
  s.robot_at = "shelf";
  const auto task = hifes::plan::ground(hifes::tidy_domain(), hifes::tidy_problem(r, seq, s));
  const auto res = hifes::plan::astar(task);
  CHECK(res.plan.size() == 6);  // hold penguin, move, put into box, hold box, move, place
  s.at["spoon"] = "table";
  CHECK_THROWS_AS(hifes::tidy_problem(r, seq, s), hifes::InvalidArgument);
}

TEST_CASE(
    "the shipped demonstrations' problems: any order of their objects and facts, the same plan and work",
    "[planner][order]") {
  // The emitter sorts what it writes; a problem written by hand need not be. 50 orders each.
  const auto domain = hifes::tidy_domain();
  hifes::detail::Rng rng(5);
  for (const char* file : {"t1.csv", "t2.csv", "t3.csv", "t4.csv"}) {
    INFO(file);
    const auto seq = hifes::read_track_file(std::string(HIFES_SOURCE_DIR) + "/examples/data/" + file);
    const auto r = hifes::observe(seq, {hifes::parameters_for(seq), {}});
    const auto problem = hifes::tidy_problem(r, seq, hifes::first_frame_state(r, seq));
    const auto t0 = hifes::plan::ground(domain, problem);
    const auto r0 = hifes::plan::astar(t0);
    REQUIRE(r0.status == hifes::plan::PlanStatus::Solved);
    for (int k = 0; k < 50; ++k) {
      auto p = problem;
      rng.shuffle(p.objects), rng.shuffle(p.init), rng.shuffle(p.goal);
      const auto t = hifes::plan::ground(domain, p);
      const auto res = hifes::plan::astar(t);
      CHECK(res.expanded == r0.expanded);
      CHECK(plan_text(t, res) == plan_text(t0, r0));
    }
  }
}
