// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Checking a plan against a grounded task; reading and writing plan files.

#include <hifes/detail/extern_template.hpp>
#include <hifes/plan/grounding.hpp>
#include <hifes/plan/heuristics.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <ostream>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace hifes::plan {

/// @brief The result of checking a plan.
struct [[nodiscard]] Validation {
  bool valid = false;           ///< the plan applies step by step and reaches the goal
  std::size_t failed_step = 0;  ///< 0-based step that failed (or plan size when the goal is not reached)
  std::string message;          ///< why not, for people (empty when valid)
};

/// @brief Simulates @p plan from the initial state: every precondition must hold, and the goal at the end.
HIFES_INLINE Validation validate(const Task& task, const std::vector<ActionId>& plan)
#if HIFES_BODIES
{
  detail::StateSpace sp(task);
  auto s = sp.make(task.init);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (plan[i] >= task.actions.size())
      return {false, i, "step " + std::to_string(i + 1) + ": unknown action"};
    const auto& a = task.actions[plan[i]];
    for (FactId f : a.pre) {
      if (!sp.test(s, f)) {
        return {false, i,
                "step " + std::to_string(i + 1) + " " + a.text() + ": precondition " + task.fact_text(f) +
                    " is false"};
      }
    }
    s = sp.apply(s, a);
  }
  for (FactId g : task.goal) {
    if (!sp.test(s, g))
      return {false, plan.size(), "the goal " + task.fact_text(g) + " is false after the plan"};
  }
  if (task.trivially_unsolvable) return {false, plan.size(), "a goal fact can never hold"};
  return {true, plan.size(), "valid"};
}
#else
    ;
#endif

/// @brief Reads a plan, one "(action arg ...)" per line (';' comments, VAL's format), into action
/// ids. @throws ParseError naming the line of an unknown or inapplicable-by-grounding action.
HIFES_INLINE std::vector<ActionId> parse_plan(const Task& task, const std::string& text,
                                              const std::string& source = "<plan>")
#if HIFES_BODIES
{
  std::map<std::string, ActionId> by_text;
  for (ActionId a = 0; a < task.actions.size(); ++a) by_text[task.actions[a].text()] = a;
  std::vector<ActionId> out;
  std::istringstream in(text);
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto semi = line.find(';');
    if (semi != std::string::npos) line.erase(semi);
    std::string norm;
    bool space = false;
    for (char c : line) {
      if (c == ' ' || c == '\t' || c == '\r') {
        space = !norm.empty() && norm.back() != '(';
        continue;
      }
      if (space && c != ')') norm += ' ';
      space = false;
      norm += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    if (norm.empty()) continue;
    const auto colon = norm.find(':');  // "0: (a b)" time-stamped form
    const auto paren = norm.find('(');
    if (colon != std::string::npos && paren != std::string::npos && paren > colon) norm = norm.substr(paren);
    const auto it = by_text.find(norm);
    if (it == by_text.end()) {
      ::hifes::detail::fail_parse(
          source, no, 1, "expected a ground action of the problem, found " + ::hifes::detail::quote(norm));
    }
    out.push_back(it->second);
  }
  return out;
}
#else
    ;
#endif

/// @brief Writes @p plan as a plan file: one ground action per line, "(hold aero cup arm table)",
/// then "; cost = N (unit cost)", the form VAL and parse_plan() read.
HIFES_INLINE void write_plan(std::ostream& out, const Task& task, const std::vector<ActionId>& plan)
#if HIFES_BODIES
{
  for (const auto a : plan) out << task.actions[a].text() << '\n';
  out << "; cost = " << plan.size() << " (unit cost)\n";
}
#else
    ;
#endif

/// @brief Reads the plan file @p path (within input_limits::plan) with parse_plan().
[[nodiscard]] inline std::vector<ActionId> read_plan_file(const Task& task, const std::string& path) {
  return parse_plan(task, read_text_file(path, input_limits::plan), path);
}

}  // namespace hifes::plan
