// SPDX-License-Identifier: BSD-3-Clause
// The planner on inputs written independently of hifes: any order of objects and facts, any
// names, the four tidying families at 32 objects, problems that must be refused (grounding too
// large) or shown unsolvable, and the search budget. Only the planner and the PDDL reader.
#include <hifes/detail/random.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_domain.hpp>

#include "catch.hpp"
#include "helpers.hpp"
#include "planning_problems.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace {

using hifes::plan::PlanStatus;

using hifes::detail::Rng;  // the same numbers on every standard library

/// @p p with its objects, init and goal in a random order.
hifes::pddl::Problem permuted(hifes::pddl::Problem p, Rng& rng) {
  rng.shuffle(p.objects), rng.shuffle(p.init), rng.shuffle(p.goal);
  return p;
}

/// @p p with every item renamed at random (a random word, so the name order is random too).
hifes::pddl::Problem renamed(hifes::pddl::Problem p, Rng& rng) {
  std::map<std::string, std::string> to;
  for (const auto& o : p.objects) {
    if (o.type != "item") continue;
    std::string n = "o";
    for (int i = 0; i < 8; ++i) n += static_cast<char>('a' + rng.next() % 26);
    to[o.name] = n;
  }
  const auto map = [&](std::string& s) {
    const auto it = to.find(s);
    if (it != to.end()) s = it->second;
  };
  for (auto& o : p.objects) map(o.name);
  for (auto* facts : {&p.init, &p.goal})
    for (auto& a : *facts)
      for (auto& x : a.args) map(x);
  return p;
}

std::string plan_lines(const hifes::plan::Task& t, const hifes::plan::PlanResult& r) {
  std::string s;
  for (auto a : r.plan) s += t.actions[a].text() + "\n";
  return s;
}

/// Exhaustively, the true distance to the goal of every reachable state of @p t (breadth-first
/// search backwards over the whole reachable graph) against the tidy bound there: fails at the
/// first state where the bound is larger. Adds the states compared and those where it is exact.
void bound_never_overestimates(const hifes::plan::Task& t, std::size_t& states, std::size_t& exact) {
  hifes::plan::detail::StateSpace sp(t);
  hifes::plan::detail::TidyBound bound(t);
  REQUIRE(bound.enabled());
  using Bits = hifes::plan::detail::StateSpace::Bits;
  std::vector<Bits> all{sp.make(t.init)};
  std::map<Bits, std::size_t> id{{all[0], 0}};
  std::vector<std::vector<std::size_t>> pred(1);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (const auto& a : t.actions) {
      if (!sp.applicable(all[i], a)) continue;
      auto s = sp.apply(all[i], a);
      auto [it, fresh] = id.emplace(s, all.size());
      if (fresh) all.push_back(std::move(s)), pred.emplace_back();
      pred[it->second].push_back(i);
    }
  }
  std::vector<int> dist(all.size(), -1);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (sp.goal(all[i])) dist[i] = 0, queue.push_back(i);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (auto j : pred[queue[q]])
      if (dist[j] < 0) dist[j] = dist[queue[q]] + 1, queue.push_back(j);
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (dist[i] < 0) continue;
    const int h = bound(all[i]);
    ++states;
    exact += h == dist[i];
    if (h > dist[i]) {
      std::string facts;
      for (hifes::plan::FactId f = 0; f < t.fact_count(); ++f)
        if (sp.test(all[i], f)) facts += " " + t.fact_text(f);
      FAIL("bound " << h << " > distance " << dist[i] << " in" << facts);
    }
  }
}
}  // namespace

TEST_CASE(
    "the grounded task is canonical: any order of objects, init and goal gives the same task and search",
    "[planner][order]") {
  const auto domain = hifes::tidy_domain();
  Rng rng(7);
  for (auto f : test::all_families) {
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      const auto base = test::tidy_family(f, 8, hands);
      const auto t0 = hifes::plan::ground(domain, base);
      const auto r0 = hifes::plan::astar(t0);
      REQUIRE(r0.status == PlanStatus::Solved);
      for (int k = 0; k < 50; ++k) {
        INFO(test::family_name(f) << " permutation " << k);
        const auto t = hifes::plan::ground(domain, permuted(base, rng));
        CHECK(t.objects == t0.objects);
        CHECK(t.fact_predicate == t0.fact_predicate);
        CHECK(t.init == t0.init);
        CHECK(t.goal == t0.goal);
        REQUIRE(t.actions.size() == t0.actions.size());
        const auto r = hifes::plan::astar(t);
        CHECK(r.expanded == r0.expanded);
        CHECK(plan_lines(t, r) == plan_lines(t0, r0));
      }
    }
  }
}

TEST_CASE("object names do not decide the work: 20 random renamings of each family, 16 objects",
          "[planner][order]") {
  // Renaming changes the canonical order itself, so it is the structure of the search (the tidy
  // bound and its tie-breaking), not a lucky order, that keeps the work near the plan's length.
  const auto domain = hifes::tidy_domain();
  Rng rng(11);
  for (auto f : test::all_families) {
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      const int optimal = test::optimal_length(f, 16, hands);
      for (int k = 0; k < test::sweep_share(20); ++k) {  // 3 under the sanitizers
        INFO(test::family_name(f) << (hands == hifes::Hands::TwoObjects ? " two hands" : "") << " renaming "
                                  << k);
        const auto t =
            hifes::plan::ground(domain, permuted(renamed(test::tidy_family(f, 16, hands), rng), rng));
        const auto r = hifes::plan::astar(t);
        REQUIRE(r.status == PlanStatus::Solved);
        CHECK(static_cast<int>(r.plan.size()) == optimal);
        CHECK(r.expanded <= 2 * r.plan.size() + 2);
        CHECK(hifes::plan::validate(t, r.plan).valid);
      }
    }
  }
}

TEST_CASE("the four families at 32 objects, both object orders, one and two hands: optimal in closed form",
          "[planner][optimal]") {
  const auto domain = hifes::tidy_domain();
  // Under the sanitizers (test::sweep_share) each family runs one of the four settings, the
  // families together all four; the Release run runs all sixteen.
  const bool all = test::sweep_share(4) == 4;
  int family = 0, runs = 0;
  for (auto f : test::all_families) {
    int setting = 0;
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      for (bool string_order : {false, true}) {
        if (!all && setting++ != family % 4) continue;
        ++runs;
        INFO(test::family_name(f) << (hands == hifes::Hands::TwoObjects ? " two hands" : "")
                                  << (string_order ? " string order" : ""));
        const auto t = hifes::plan::ground(domain, test::tidy_family(f, 32, hands, string_order));
        CHECK(t.structure == hifes::plan::TaskStructure::Tidy);
        const auto r = hifes::plan::astar(t);
        REQUIRE(r.status == PlanStatus::Solved);
        CHECK(static_cast<int>(r.plan.size()) == test::optimal_length(f, 32, hands));
        CHECK(r.initial_h == static_cast<int>(r.plan.size()));  // the bound is exact here
        CHECK(r.expanded <= 2 * r.plan.size() + 2);
        CHECK(hifes::plan::validate(t, r.plan).valid);
      }
    }
    ++family;
  }
  CHECK(runs == (all ? 16 : 4));
}

TEST_CASE("the tidy bound never overestimates: every reachable state of 200 random tidying problems",
          "[planner][optimal]") {
  // Exhaustive: the true distance to the goal (breadth-first search backwards over the whole
  // reachable graph) against the bound, state by state, with random usages, places and goals.
  const auto domain = hifes::tidy_domain();
  Rng rng(2024);
  std::size_t states = 0, exact = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + trial % 2;
    const bool two = trial % 3 == 0;
    hifes::pddl::Problem p;
    p.name = "random";
    p.domain = "hifes-tidy";
    p.objects = {{"aero", "robot", {}, {}},
                 {"table", "place", {}, {}},
                 {"shelf", "place", {}, {}},
                 {"rack", "place", {}, {}}};
    const std::vector<std::string> places{"table", "shelf", "rack"};
    if (two)
      p.objects.push_back({"left-arm", "arm", {}, {}}), p.objects.push_back({"right-arm", "arm", {}, {}});
    else
      p.objects.push_back({"arm", "arm", {}, {}});
    for (const auto& o : p.objects)
      if (o.type == "arm") p.init.push_back({"free", {o.name}, {}, ""});
    p.init.push_back({"robot-at", {"aero", places[rng.next() % 3]}, {}, ""});
    std::vector<std::string> items;
    for (int i = 0; i < n; ++i) {
      const std::string o = "o" + std::to_string(i);
      items.push_back(o);
      p.objects.push_back({o, "item", {}, {}});
      const std::string& place = places[rng.next() % 3];
      p.init.push_back({"at", {o, place}, {}, ""});
      p.init.push_back({"stands", {o, place}, {}, ""});
      p.init.push_back({"clear", {o}, {}, ""});
      p.init.push_back({"liftable", {o}, {}, ""});
      const auto u = rng.next() % 5;
      if (u == 1 || u == 4)
        p.init.push_back({"as-mat", {o}, {}, ""}), p.init.push_back({"as-tray", {o}, {}, ""});
      if (u == 2 || u == 4)
        p.init.push_back({"as-storage", {o}, {}, ""}), p.init.push_back({"as-container", {o}, {}, ""});
      if (u == 3) p.init.push_back({"as-mat", {o}, {}, ""}), p.init.push_back({"mat-only", {o}, {}, ""});
    }
    for (int i = 0; i < n; ++i) {
      const auto g = rng.next() % 5;
      const std::string& o = items[static_cast<std::size_t>(i)];
      const std::string& other =
          items[(static_cast<std::size_t>(i) + 1 + rng.next() % static_cast<std::uint64_t>(n - 1)) %
                items.size()];
      if (g <= 1) p.goal.push_back({"at", {o, places[rng.next() % 3]}, {}, ""});
      if (g == 2) p.goal.push_back({"on", {o, other}, {}, ""});
      if (g == 3) p.goal.push_back({"in", {o, other}, {}, ""});
    }
    const auto t = hifes::plan::ground(domain, p);
    if (t.trivially_unsolvable) continue;
    INFO("trial " << trial);
    bound_never_overestimates(t, states, exact);
  }
  CHECK(states > 50'000);
  CHECK(exact * 4 > states);  // and it is not trivially low: exact on more than a quarter of them
}

namespace {

/// @p n mat-only dishes on the table (o0 at the bottom of the goal's stack, at @p bottom), the
/// robot at the table; with @p shuffled, a random place for each and usages mixing in trays.
hifes::pddl::Problem mat_stack(int n, const std::string& bottom, hifes::Hands hands,
                               Rng* shuffled = nullptr) {
  hifes::pddl::Problem p;
  p.name = "mats";
  p.domain = "hifes-tidy";
  p.objects = {{"aero", "robot", {}, {}}, {"table", "place", {}, {}}, {"shelf", "place", {}, {}}};
  if (hands == hifes::Hands::TwoObjects)
    p.objects.push_back({"left-arm", "arm", {}, {}}), p.objects.push_back({"right-arm", "arm", {}, {}});
  else
    p.objects.push_back({"arm", "arm", {}, {}});
  for (const auto& o : p.objects)
    if (o.type == "arm") p.init.push_back({"free", {o.name}, {}, ""});
  const auto place = [&] {
    return shuffled && shuffled->next() % 2 ? std::string("shelf") : std::string("table");
  };
  p.init.push_back({"robot-at", {"aero", place()}, {}, ""});
  for (int i = 0; i < n; ++i) {
    const std::string o = "o" + std::to_string(i), at = place();
    p.objects.push_back({o, "item", {}, {}});
    p.init.push_back({"at", {o, at}, {}, ""});
    p.init.push_back({"stands", {o, at}, {}, ""});
    p.init.push_back({"clear", {o}, {}, ""});
    p.init.push_back({"liftable", {o}, {}, ""});
    if (i + 1 == n) continue;  // the top one is no mat
    p.init.push_back({"as-mat", {o}, {}, ""});
    if (shuffled && shuffled->next() % 4 == 0)
      p.init.push_back({"as-tray", {o}, {}, ""});
    else
      p.init.push_back({"mat-only", {o}, {}, ""});
  }
  p.goal.push_back({"at", {"o0", bottom}, {}, ""});
  for (int i = 1; i < n; ++i)
    p.goal.push_back({"on", {"o" + std::to_string(i), "o" + std::to_string(i - 1)}, {}, ""});
  return p;
}

}  // namespace

TEST_CASE("stacks of mats: built from the bottom up where they stand, or carried one by one, optimal",
          "[planner][optimal][stack]") {
  // Mats are never carried loaded: each dish is picked up and put on the one below, which stands
  // at its place. Where it stands: 2 (n - 1) actions. On the shelf: every dish carried on its
  // own, n pick-ups, n releases, and a walk of 2 A - 1 moves for A arrivals (n with one object
  // per trip, ceil(n / 2) with two hands).
  const auto domain = hifes::tidy_domain();
  for (int n = 2; n <= 6; ++n) {
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      for (const std::string bottom : {"table", "shelf"}) {
        INFO(n << " on the " << bottom << (hands == hifes::Hands::TwoObjects ? ", two hands" : ""));
        const auto t = hifes::plan::ground(domain, mat_stack(n, bottom, hands));
        REQUIRE(t.structure == hifes::plan::TaskStructure::Tidy);
        const auto r = hifes::plan::astar(t);
        REQUIRE(r.status == PlanStatus::Solved);
        CHECK(hifes::plan::validate(t, r.plan).valid);
        const int arrivals = hands == hifes::Hands::TwoObjects ? (n + 1) / 2 : n;
        CHECK(static_cast<int>(r.plan.size()) ==
              (bottom == "table" ? 2 * (n - 1) : 2 * n + 2 * arrivals - 1));
        if (n <= 4) CHECK(hifes::plan::breadth_first(t).plan.size() == r.plan.size());
      }
    }
  }
  // The bound, state by state, on stacks from random places with trays among the mats.
  Rng rng(7);
  std::size_t states = 0, exact = 0;
  for (int trial = 0; trial < 40; ++trial) {
    INFO("trial " << trial);
    const auto hands = trial % 3 == 0 ? hifes::Hands::TwoObjects : hifes::Hands::OneObject;
    const auto p = mat_stack(3 + trial % 2, rng.next() % 2 ? "shelf" : "table", hands, &rng);
    INFO(hifes::pddl::to_pddl(p));
    bound_never_overestimates(hifes::plan::ground(domain, p), states, exact);
  }
  CHECK(states > 5'000);
}

TEST_CASE("A* with the tidy bound equals breadth-first search on the pairs family, one and two hands",
          "[planner][optimal]") {
  const auto domain = hifes::tidy_domain();
  for (int n : {2, 4, 6}) {
    for (auto hands : {hifes::Hands::OneObject, hifes::Hands::TwoObjects}) {
      INFO(n << (hands == hifes::Hands::TwoObjects ? " two hands" : ""));
      const auto t = hifes::plan::ground(domain, test::tidy_family(test::Family::Pairs, n, hands));
      const auto a = hifes::plan::astar(t);
      const auto b = hifes::plan::breadth_first(t);
      REQUIRE(a.status == PlanStatus::Solved);
      REQUIRE(b.status == PlanStatus::Solved);
      CHECK(a.plan.size() == b.plan.size());
      CHECK(static_cast<int>(a.plan.size()) == test::optimal_length(test::Family::Pairs, n, hands));
    }
  }
}

namespace {

std::string domain_with(const std::string& action) {
  return "(define (domain d) (:requirements :strips :typing) (:types obj)\n"
         "  (:predicates (p ?a - obj) (q ?a - obj ?b - obj) (link ?a - obj ?b - obj) (done))\n" +
         action + ")\n";
}

std::string objects(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += " o" + std::to_string(i);
  return s + " - obj";
}

std::string params(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += " ?x" + std::to_string(i);
  return s + " - obj";
}

/// The message of the ParseError that grounding throws ("" if none).
std::string grounding_error(const std::string& domain_text, const std::string& problem_text) {
  const auto d = hifes::pddl::parse_domain(domain_text, "big.pddl");
  const auto p = hifes::pddl::parse_problem(problem_text, d, "big-problem.pddl");
  try {
    (void)hifes::plan::ground(d, p);
  } catch (const hifes::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a hifes-tidy problem with (at o p) but no (stands o p) is refused at the fact's line and column",
          "[planner][stack]") {
  // Written for the domain before `stands`, it would plan, longer, with nothing to say why.
  std::string text = hifes::pddl::to_pddl(test::tidy_family(test::Family::Pairs, 2));
  const std::string stands = "(stands tray-1 table)";
  const auto at = text.find(stands);
  REQUIRE(at != std::string::npos);
  text.erase(at, stands.size());
  const auto domain = hifes::tidy_domain();
  const auto p = hifes::pddl::parse_problem(text, domain, "old.pddl");
  std::size_t line = 1, column = 1;
  const auto fact = text.find("(at tray-1 table)");
  REQUIRE(fact != std::string::npos);
  for (std::size_t i = 0; i < fact; ++i) text[i] == '\n' ? (++line, column = 1) : ++column;
  CHECK_THROWS_WITH(hifes::plan::ground(domain, p),
                    "old.pddl:" + std::to_string(line) + ":" + std::to_string(column) +
                        ": expected (stands o p) beside each (at o p) of the initial state of a hifes-tidy "
                        "problem, found (at tray-1 table) alone");
  // With it, the same problem grounds.
  CHECK_NOTHROW(hifes::plan::ground(domain, test::tidy_family(test::Family::Pairs, 2)));
}

TEST_CASE("grounding that would run away is refused at the action's file:line:column", "[planner][limits]") {
  using Catch::Matchers::Contains;
  using Catch::Matchers::StartsWith;
  // 8 parameters over 20 objects and a static precondition that never holds (no object links to
  // itself), checked when the last parameter is bound: 20^8 bindings to examine and none to
  // keep. Refused by the work count, not by memory.
  const std::string eight =
      domain_with("  (:action a :parameters (" + params(8) +
                  ")\n    :precondition (and (link ?x0 ?x1) (link ?x7 ?x7))\n    :effect (and (p ?x0)))");
  std::string links;
  for (int i = 0; i < 20; ++i)
    links += " (link o" + std::to_string(i) + " o" + std::to_string((i + 1) % 20) + ")";
  const auto e1 = grounding_error(eight, "(define (problem x) (:domain d) (:objects" + objects(20) +
                                             ") (:init" + links + ") (:goal (and (done))))");
  CHECK_THAT(e1, StartsWith("big.pddl:3:3: ") && Contains("max_bindings"));
  // 4 parameters, 12 add effects, 37 objects: 1.9 million ground actions.
  std::string adds;
  for (int i = 0; i < 12; ++i)
    adds += " (q ?x" + std::to_string(i % 4) + " ?x" + std::to_string((i + 1) % 4) + ")";
  const std::string four = domain_with("  (:action b :parameters (" + params(4) +
                                       ")\n    :precondition (and)\n    :effect (and" + adds + "))");
  const auto e2 = grounding_error(
      four, "(define (problem x) (:domain d) (:objects" + objects(37) + ") (:init) (:goal (and (done))))");
  CHECK_THAT(e2, StartsWith("big.pddl:3:3: ") && Contains("max_actions"));
  // 25,000 parameters: grounded without recursion over one object, refused over two.
  const std::string wide = domain_with("  (:action c :parameters (" + params(25'000) +
                                       ")\n    :precondition (and (p ?x0))\n    :effect (and (done)))");
  const auto d = hifes::pddl::parse_domain(wide, "wide.pddl");
  const auto t = hifes::plan::ground(
      d, hifes::pddl::parse_problem(
             "(define (problem x) (:domain d) (:objects o0 - obj) (:init (p o0)) (:goal (and (done))))", d));
  REQUIRE(t.actions.size() == 1);
  CHECK(t.actions[0].args.size() == 25'000);
  CHECK(hifes::plan::astar(t).plan.size() == 1);
  CHECK_THAT(grounding_error(wide, "(define (problem x) (:domain d) (:objects" + objects(2) +
                                       ") (:init (p o0)) (:goal (and (done))))"),
             StartsWith("big.pddl:3:3: ") && Contains("refusing to ground"));
}

TEST_CASE("interchangeable objects are found in near-linear time: 2,000 objects in a chain of 1,999 facts",
          "[planner][limits]") {
  const std::string dom = domain_with(
      "  (:action a :parameters (?x - obj ?y - obj)\n    :precondition (and (link ?x ?y) (p ?x))\n    "
      ":effect (and (p ?y) (not (p ?x))))");
  std::string init = " (p o0)";
  for (int i = 0; i + 1 < 2000; ++i)
    init += " (link o" + std::to_string(i) + " o" + std::to_string(i + 1) + ")";
  const auto d = hifes::pddl::parse_domain(dom);
  const auto t = hifes::plan::ground(
      d, hifes::pddl::parse_problem("(define (problem x) (:domain d) (:objects" + objects(2000) + ") (:init" +
                                        init + ") (:goal (and (p o1999))))",
                                    d));
  // A chain has no interchangeable objects: every object keeps a class of its own.
  std::vector<std::uint32_t> cls = t.object_class;
  std::sort(cls.begin(), cls.end());
  CHECK(std::unique(cls.begin(), cls.end()) == cls.end());
  hifes::plan::PlannerOptions opt;
  opt.landmarks = false;
  const auto r = hifes::plan::astar(t, opt);
  REQUIRE(r.status == PlanStatus::Solved);
  CHECK(r.plan.size() == 1999);
}

TEST_CASE("goal facts that can never hold together are unsolvable before any search: 20 toggles",
          "[planner][unsolvable]") {
  const std::string dom =
      "(define (domain toggles) (:requirements :strips :typing) (:types toggle) (:predicates (on ?t - "
      "toggle) (off ?t - toggle))\n"
      "  (:action flip-on :parameters (?t - toggle) :precondition (and (off ?t)) :effect (and (on ?t) (not "
      "(off ?t))))\n"
      "  (:action flip-off :parameters (?t - toggle) :precondition (and (on ?t)) :effect (and (off ?t) (not "
      "(on ?t)))))";
  std::string objs, init, goal;
  for (int i = 0; i < 20; ++i) {
    const std::string t = "t" + std::to_string(i);
    objs += " " + t, init += " (off " + t + ")", goal += " (on " + t + ") (off " + t + ")";
  }
  const auto d = hifes::pddl::parse_domain(dom);
  const auto t = hifes::plan::ground(
      d, hifes::pddl::parse_problem("(define (problem x) (:domain toggles) (:objects" + objs +
                                        " - toggle) (:init" + init + ") (:goal (and" + goal + ")))",
                                    d));
  CHECK(t.trivially_unsolvable);
  REQUIRE_FALSE(t.unreachable_goals.empty());
  CHECK(t.unreachable_goals[0] == "(off t0) and (on t0)");
  const auto r = hifes::plan::astar(t);
  CHECK(r.status == PlanStatus::Unsolvable);
  CHECK(r.expanded == 0);
  // One toggle needing one value stays solvable: the check is about pairs that exclude each other.
  const auto t1 = hifes::plan::ground(
      d, hifes::pddl::parse_problem("(define (problem x) (:domain toggles) (:objects a b - toggle) (:init "
                                    "(off a) (off b)) (:goal (and (on a) (off b))))",
                                    d));
  CHECK_FALSE(t1.trivially_unsolvable);
  CHECK(hifes::plan::astar(t1).plan.size() == 1);
}

TEST_CASE("a search that runs out of budget says which limit and what it proved", "[planner][limits]") {
  const auto domain = hifes::tidy_domain();
  const auto t = hifes::plan::ground(domain, test::tidy_family(test::Family::Pairs, 8));
  hifes::plan::PlannerOptions opt;
  opt.tidy_bound = false;  // the weaker heuristic has to search
  opt.max_expansions = 50;
  const auto r = hifes::plan::astar(t, opt);
  CHECK(r.status == PlanStatus::LimitReached);
  CHECK(r.limit == "expansions");
  CHECK(r.expanded == 50);
  CHECK(r.lower_bound >= r.initial_h);
  CHECK(r.lower_bound <= test::optimal_length(test::Family::Pairs, 8));
  opt.max_expansions = 20'000'000;
  opt.memory_limit_bytes = 1 << 16;
  const auto m = hifes::plan::astar(t, opt);
  CHECK(m.status == PlanStatus::LimitReached);
  CHECK(m.limit == "memory");
  CHECK(m.memory_bytes > (1u << 16));
  opt.memory_limit_bytes = std::size_t{1} << 30;
  opt.time_limit_s = 0.0;
  const auto s = hifes::plan::astar(t, opt);
  CHECK(s.status == PlanStatus::LimitReached);
  CHECK(s.limit == "time");
}
