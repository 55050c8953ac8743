// SPDX-License-Identifier: BSD-3-Clause
#include "helpers.hpp"

#include <hifes/plan/pddl.hpp>
#include <hifes/plan/tidy_problem.hpp>

using Catch::Matchers::Contains;

namespace {
const char* mini_domain = R"(; a tiny domain
(define (domain Mini)
  (:requirements :strips :typing)
  (:types block - object table)
  (:predicates (on ?x - block ?y - block) (clear ?x - block) (onTable ?x - block) (handempty) (holding ?x - block))
  (:action pick :parameters (?x - block)
    :precondition (and (clear ?x) (onTable ?x) (handempty))
    :effect (and (holding ?x) (not (clear ?x)) (not (onTable ?x)) (not (handempty))))
  (:action stack :parameters (?x ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (clear ?x) (handempty) (not (holding ?x)) (not (clear ?y)))))
)";

std::string domain_error(const std::string& text) {
  try {
    (void)hifes::pddl::parse_domain(text, "d.pddl");
  } catch (const hifes::ParseError& e) {
    return e.what();
  }
  return "";
}
std::string problem_error(const std::string& text) {
  const auto d = hifes::pddl::parse_domain(mini_domain, "d.pddl");
  try {
    (void)hifes::pddl::parse_problem(text, d, "p.pddl");
  } catch (const hifes::ParseError& e) {
    return e.what();
  }
  return "";
}
/// The error names a line and column that point at @p token in @p text.
bool points_at(const std::string& text, const std::string& error, const std::string& token) {
  const auto a = error.find(".pddl:");
  if (a == std::string::npos) return false;
  std::size_t line = 0, col = 0;
  if (std::sscanf(error.c_str() + a + 6, "%zu:%zu", &line, &col) != 2) return false;
  std::size_t at = 0;
  for (std::size_t l = 1; l < line; ++l) at = text.find('\n', at) + 1;
  return text.compare(at + col - 1, token.size(), token) == 0;
}
}  // namespace

TEST_CASE("PDDL reader reads typed STRIPS, case-insensitively", "[pddl]") {
  const auto d = hifes::pddl::parse_domain(mini_domain, "d.pddl");
  CHECK(d.name == "mini");
  CHECK(d.actions.size() == 2);
  CHECK(d.actions[1].params[1].type == "block");
  CHECK(d.actions[0].del.size() == 3);
  CHECK(d.is_a("block", "object"));
  CHECK_FALSE(d.is_a("block", "table"));
  const auto p = hifes::pddl::parse_problem(
      "(define (problem p1) (:domain mini) (:objects a b - block) (:init (clear a) (clear b) (ontable a) "
      "(ontable b) (handempty))"
      " (:goal (and (on a b))))",
      d, "p.pddl");
  CHECK(p.objects.size() == 2);
  CHECK(p.goal.size() == 1);
}

TEST_CASE("PDDL writer output reads back to the same domain and problem", "[pddl]") {
  const auto d = hifes::tidy_domain();
  const auto d2 = hifes::pddl::parse_domain(hifes::pddl::to_pddl(d), "again");
  CHECK(hifes::pddl::to_pddl(d2) == hifes::pddl::to_pddl(d));
  REQUIRE(d2.actions.size() == d.actions.size());
  for (std::size_t i = 0; i < d.actions.size(); ++i) {
    CHECK(d2.actions[i].precondition == d.actions[i].precondition);
    CHECK(d2.actions[i].add == d.actions[i].add);
    CHECK(d2.actions[i].del == d.actions[i].del);
  }
  // No '?' inside a name anywhere: standard tools reject it.
  std::istringstream lines(hifes::tidy_domain_pddl());
  for (std::string line; std::getline(lines, line);) {
    line = line.substr(0, line.find(';'));  // comments may say "as-mat?"
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '?') CHECK((line[i - 1] == ' ' || line[i - 1] == '('));
    }
  }
}

TEST_CASE("PDDL reader: malformed domains get line and column", "[pddl][errors]") {
  CHECK_THAT(domain_error(""), Contains("d.pddl:1:1:") && Contains("empty file"));
  // A cyclic type hierarchy, refused at the type that closes the cycle.
  CHECK_THAT(
      domain_error("(define (domain x) (:types a - b b - a))"),
      Contains("d.pddl:1:32: expected a type hierarchy without cycles, found 'a' among its own ancestors"));
  CHECK_THAT(domain_error("(define (domain x) (:types a - a))"), Contains("without cycles"));
  CHECK_THAT(domain_error("(define (domain x)"), Contains("d.pddl:1:19:") && Contains("expected ')'"));
  CHECK_THAT(domain_error("(define (problem x))"), Contains("d.pddl:1:10:") && Contains("expected domain"));
  {
    const std::string t = "(define (domain x) (:requirements :adl))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains(":adl"));
    CHECK(points_at(t, e, ":adl"));
  }
  {
    const std::string t = "(define (domain x) (:predicates (p ?x - thing)))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("'thing'"));
    CHECK(points_at(t, e, "thing"));
  }
  {
    const std::string t =
        "(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition (p ?z) :effect (p "
        "?y)))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("'?z'"));
    CHECK(points_at(t, e, "?z"));
  }
  {
    const std::string t =
        "(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition (q ?y) :effect (p "
        "?y)))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("'q'"));
    CHECK(points_at(t, e, "q ?y"));
  }
  CHECK_THAT(domain_error("(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition "
                          "(p ?y ?y) :effect (p ?y)))"),
             Contains("d.pddl:1:") && Contains("expected 1 arguments"));
  CHECK_THAT(domain_error("(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition "
                          "(not (p ?y)) :effect (p ?y)))"),
             Contains("d.pddl:1:") && Contains("not"));
  CHECK_THAT(domain_error("(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition "
                          "(or (p ?y)) :effect (p ?y)))"),
             Contains("d.pddl:1:") && Contains("'or'"));
  CHECK_THAT(
      domain_error(
          "(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :precondition (p ?y)))"),
      Contains("expected an :effect"));
  {
    const std::string t = "(define (domain x) (:predicates (p ?x) (p ?y)))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("again"));
    CHECK(points_at(t, e, "p ?y"));
  }
  CHECK_THAT(domain_error("(define (domain x))\n(extra)"),
             Contains("d.pddl:2:1:") && Contains("end of file"));
  {
    const std::string t = "(define (domain x) (:types a - b))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("parent type"));
    CHECK(points_at(t, e, "b))"));
  }
  {
    const std::string t =
        "(define (domain x) (:predicates (p ?x)) (:action a :parameters (y) :effect (p y)))";
    const std::string e = domain_error(t);
    CHECK_THAT(e, Contains("variable"));
    CHECK(points_at(t, e, "y)"));
  }
  CHECK_THAT(domain_error("(define (domain x) \x01)"), Contains("d.pddl:1:20:"));
}

TEST_CASE("PDDL reader: malformed problems get line and column", "[pddl][errors]") {
  {
    const std::string t = "(define (problem p) (:domain other) (:goal (and)))";
    const std::string e = problem_error(t);
    CHECK_THAT(e, Contains("'mini'"));
    CHECK(points_at(t, e, "other"));
  }
  {
    const std::string t =
        "(define (problem p) (:domain mini) (:objects a - block) (:init (clear c)) (:goal (and)))";
    const std::string e = problem_error(t);
    CHECK_THAT(e, Contains("'c'"));
    CHECK(points_at(t, e, "c))"));
  }
  {
    const std::string t = "(define (problem p) (:domain mini) (:objects a - block a - block) (:goal (and)))";
    const std::string e = problem_error(t);
    CHECK_THAT(e, Contains("twice"));
    CHECK(points_at(t, e, "a - block)"));
  }
  CHECK_THAT(problem_error("(define (problem p) (:domain mini) (:objects a - block) (:init (clear a)))"),
             Contains("p.pddl:") && Contains(":goal"));
  CHECK_THAT(
      problem_error(
          "(define (problem p) (:domain mini) (:objects a - block)\n(:init (handempty a)) (:goal (and)))"),
      Contains("p.pddl:2:") && Contains("expected 0 arguments"));
  {
    const std::string t =
        "(define (problem p) (:domain mini) (:objects t - table) (:init (clear t)) (:goal (and)))";
    const std::string e = problem_error(t);
    CHECK_THAT(e, Contains("type block"));
    CHECK(points_at(t, e, "t))"));
  }
  CHECK_THAT(
      problem_error("(define (problem p) (:domain mini) (:objects a - block) (:goal (not (clear a))))"),
      Contains("p.pddl:1:") && Contains("positive"));
  // Each section once: a second :objects would leave the first one's objects undeclared.
  for (const char* section :
       {"(:objects b - block)", "(:init (clear a))", "(:goal (and))", "(:domain mini)"}) {
    const std::string t =
        std::string(
            "(define (problem p) (:domain mini) (:objects a - block) (:init (clear a)) (:goal (and)) ") +
        section + ")";
    const std::string e = problem_error(t);
    INFO(t);
    CHECK_THAT(e, Contains("expected each section once, found " +
                           std::string(section).substr(1, std::string(section).find(' ') - 1) + " again"));
    CHECK(points_at(t, e, std::string(section).substr(1) + ")"));
  }
}
