// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Search for a plan with the fewest actions: A* and, for checking, breadth-first search
/// (`<hifes/plan/planner.hpp>` has the overview).
///
/// Ties: among equal f, the lower h first, then the state generated last. The search stops at a
/// budget of time, memory and expansions (PlannerOptions) and then reports what it proved.

#include <hifes/detail/extern_template.hpp>
#include <hifes/plan/grounding.hpp>
#include <hifes/plan/heuristics.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace hifes::plan {

/// @brief Why a search ended.
enum class PlanStatus : std::uint8_t { Solved, Unsolvable, LimitReached };

/// @brief The name of a PlanStatus as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(PlanStatus s) noexcept {
  return s == PlanStatus::Solved ? "solved" : s == PlanStatus::Unsolvable ? "unsolvable" : "limit reached";
}

/// @brief The outcome of a search.
struct [[nodiscard]] PlanResult {
  PlanStatus status = PlanStatus::LimitReached;  ///< Solved, Unsolvable or LimitReached
  std::vector<ActionId> plan;                    ///< action ids into Task::actions
  std::size_t expanded = 0;                      ///< states expanded
  std::size_t generated = 0;                     ///< states generated
  std::size_t stored = 0;                        ///< distinct states kept
  int initial_h = 0;                             ///< the heuristic's value at the start
  /// No plan has fewer actions (the lowest f left open; the plan's length when solved).
  int lower_bound = 0;
  double seconds = 0.0;          ///< time spent searching
  std::size_t memory_bytes = 0;  ///< estimated memory of the search's states and open list
  /// When LimitReached: which limit ("time", "memory" or "expansions").
  std::string limit;
};

/// @brief Options of the search. The default budget (60 s, 1 GiB) ends a search that would run
/// away; PlanStatus::LimitReached then says which limit and PlanResult::lower_bound what was proved.
struct PlannerOptions {
  bool symmetry = true;   ///< merge states that differ by interchangeable objects
  bool landmarks = true;  ///< use the landmark heuristic where the tidy bound is not used (else h^max alone)
  std::size_t max_expansions = 20'000'000;  ///< the search stops (LimitReached) after this many expansions
  double time_limit_s = 60.0;               ///< search time budget
  bool tidy_bound = true;  ///< on TaskStructure::Tidy tasks, use the tidy bound (see TidyBound)
  std::size_t memory_limit_bytes = std::size_t{1} << 30;  ///< search memory budget (estimated)
};

/// @brief For people: where a search that reached its budget stopped and what it proved,
/// "the search stopped at its time limit (60.00 s, 312 MiB, 1200000 states expanded, 900000
/// stored): every plan has at least 14 actions, none was found". Empty unless LimitReached.
[[nodiscard]] HIFES_INLINE std::string limit_reason(const PlanResult& r)
#if HIFES_BODIES
{
  if (r.status != PlanStatus::LimitReached) return {};
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.2f", r.seconds);
  return "the search stopped at its " + r.limit + " limit (" + secs + " s, " +
         std::to_string(r.memory_bytes / (1024 * 1024)) + " MiB, " + std::to_string(r.expanded) +
         " states expanded, " + std::to_string(r.stored) + " stored): every plan has at least " +
         std::to_string(r.lower_bound) + " actions, none was found";
}
#else
    ;
#endif

/// @brief A* for a plan with the fewest actions (see the file comment for the heuristic and the
/// symmetry reduction). Optimal when it returns Solved.
HIFES_INLINE PlanResult astar(const Task& task, const PlannerOptions& opt = {})
#if HIFES_BODIES
{
  // One function of about 115 lines: the node store, the open list and the budget are the
  // search's state, read by every exit (solved, a limit, unsolvable); the state space, its
  // heuristics and the symmetry test are their own (detail::StateSpace, detail::TidyBound).
  PlanResult r;
  if (task.trivially_unsolvable) {
    r.status = PlanStatus::Unsolvable;
    return r;
  }
  detail::StateSpace sp(task);
  const bool sym = opt.symmetry && sp.symmetric();
  struct Node {
    detail::StateSpace::Bits state;
    std::size_t parent;
    ActionId action;
    int g;
    int h;
  };
  std::vector<Node> nodes;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen;
  detail::TidyBound tidy(task);
  const bool use_tidy = opt.tidy_bound && tidy.enabled();
  const auto heuristic = [&](const detail::StateSpace::Bits& s) {
    int hm = sp.hmax(s);
    if (hm == std::numeric_limits<int>::max()) return hm;
    if (use_tidy) return std::max(hm, tidy(s));  // the landmarks cost more than they add here
    if (!opt.landmarks) return hm;
    const double hl = sp.landmarks(s);
    if (!std::isfinite(hl)) return std::numeric_limits<int>::max();
    return std::max(hm, static_cast<int>(std::ceil(hl - 1e-9)));
  };
  // Open list ordered by f, then h, then newest first. Among states of equal f and h, taking the
  // one generated last dives along a plateau instead of sweeping it breadth-first: where many
  // orders of independent steps lead to the same f (stacking n trays has 2^(n-1) partial stacks
  // of equal f), this expands one path instead of all of them. Any order among equal f keeps
  // A* optimal with an admissible heuristic.
  using Entry = std::tuple<int, int, std::size_t, std::size_t>;  // f, h, ~push count, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  std::size_t pushes = 0;
  const auto push = [&](int f, int h, std::size_t node) { open.emplace(f, h, ~pushes++, node); };
  const auto lookup = [&](const detail::StateSpace::Bits& s, std::uint64_t k) -> std::optional<std::size_t> {
    const auto it = seen.find(k);
    if (it == seen.end()) return std::nullopt;
    for (std::size_t id : it->second) {
      if (sym ? sp.equivalent(s, nodes[id].state) : s == nodes[id].state) return id;
    }
    return std::nullopt;
  };
  auto init = sp.make(task.init);
  const int h0 = heuristic(init);
  r.initial_h = h0;
  if (h0 == std::numeric_limits<int>::max()) {
    r.status = PlanStatus::Unsolvable;
    return r;
  }
  const std::uint64_t k0 = sp.key(init);
  nodes.push_back({init, 0, 0, 0, h0});
  seen[k0].push_back(0);
  push(h0, h0, 0);
  const auto start = std::chrono::steady_clock::now();
  const std::size_t per_node =
      sizeof(Node) + init.size() * sizeof(std::uint64_t) + 16 + 48;  // state, its heap block, seen entry
  const auto finish = [&](PlanStatus st, const char* limit) {
    r.status = st;
    r.stored = nodes.size();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.memory_bytes = nodes.size() * per_node + open.size() * sizeof(Entry);
    if (limit) r.limit = limit;
    return r;
  };
  while (!open.empty()) {
    const auto [f, h, order, id] = open.top();
    (void)h, (void)order;
    if (f > nodes[id].g + nodes[id].h) {  // stale entry
      open.pop();
      continue;
    }
    r.lower_bound = std::max(r.lower_bound, f);
    if (sp.goal(nodes[id].state)) {
      for (std::size_t n = id; n != 0; n = nodes[n].parent) r.plan.push_back(nodes[n].action);
      std::reverse(r.plan.begin(), r.plan.end());
      r.lower_bound = static_cast<int>(r.plan.size());
      return finish(PlanStatus::Solved, nullptr);
    }
    if (r.expanded >= opt.max_expansions) return finish(PlanStatus::LimitReached, "expansions");
    if (nodes.size() * per_node + open.size() * sizeof(Entry) > opt.memory_limit_bytes)
      return finish(PlanStatus::LimitReached, "memory");
    if ((r.expanded & 63) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > opt.time_limit_s)
      return finish(PlanStatus::LimitReached, "time");
    open.pop();
    ++r.expanded;
    const int g = nodes[id].g;
    for (ActionId a = 0; a < task.actions.size(); ++a) {
      if (!sp.applicable(nodes[id].state, task.actions[a])) continue;
      ++r.generated;
      auto s = sp.apply(nodes[id].state, task.actions[a]);
      const std::uint64_t k = sp.key(s);
      if (const auto old = lookup(s, k)) {
        Node& o = nodes[*old];
        if (g + 1 < o.g) {  // a cheaper path: reopen with this concrete state
          o.state = std::move(s);
          o.parent = id;
          o.action = a;
          o.g = g + 1;
          push(o.g + o.h, o.h, *old);
        }
        continue;
      }
      const int hs = heuristic(s);
      if (hs == std::numeric_limits<int>::max()) continue;
      nodes.push_back({std::move(s), id, a, g + 1, hs});
      seen[k].push_back(nodes.size() - 1);
      push(g + 1 + hs, hs, nodes.size() - 1);
    }
  }
  return finish(PlanStatus::Unsolvable, nullptr);
}
#else
    ;
#endif

/// @brief Why no plan exists, for people: the goal facts that can never hold (or never together),
/// or that the search exhausted every state reachable from the initial state.
[[nodiscard]] HIFES_INLINE std::string unsolvable_reason(const Task& task, const PlanResult& r)
#if HIFES_BODIES
{
  if (!task.unreachable_goals.empty()) {
    std::string s;
    for (const auto& g : task.unreachable_goals) {
      if (!s.empty()) s += "; ";
      s += "the goal " + g +
           (g.find(") and (") != std::string::npos ? " can never hold together" : " can never hold");
    }
    return s;
  }
  if (r.expanded == 0) return "the goal is unreachable even ignoring delete effects";
  return "the search exhausted every reachable state (" + std::to_string(r.stored) + " states)";
}
#else
    ;
#endif

/// @brief Breadth-first search over concrete states: the reference for optimal plan lengths.
HIFES_INLINE PlanResult breadth_first(const Task& task, std::size_t max_states = 5'000'000)
#if HIFES_BODIES
{
  PlanResult r;
  if (task.trivially_unsolvable) {
    r.status = PlanStatus::Unsolvable;
    return r;
  }
  detail::StateSpace sp(task);
  std::vector<detail::StateSpace::Bits> states{sp.make(task.init)};
  std::vector<std::pair<std::size_t, ActionId>> parent{{0, 0}};
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> seen;
  const auto hash = [](const detail::StateSpace::Bits& s) {
    std::uint64_t h = 0;
    for (auto w : s) h = detail::mix(h, w);
    return h;
  };
  seen[hash(states[0])].push_back(0);
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (sp.goal(states[i])) {
      for (std::size_t n = i; n != 0; n = parent[n].first) r.plan.push_back(parent[n].second);
      std::reverse(r.plan.begin(), r.plan.end());
      r.status = PlanStatus::Solved;
      r.stored = states.size();
      return r;
    }
    ++r.expanded;
    for (ActionId a = 0; a < task.actions.size(); ++a) {
      if (!sp.applicable(states[i], task.actions[a])) continue;
      auto s = sp.apply(states[i], task.actions[a]);
      auto& bucket = seen[hash(s)];
      if (std::any_of(bucket.begin(), bucket.end(), [&](std::size_t j) { return states[j] == s; })) continue;
      if (states.size() >= max_states) {
        r.status = PlanStatus::LimitReached;
        return r;
      }
      bucket.push_back(states.size());
      states.push_back(std::move(s));
      parent.emplace_back(i, a);
    }
  }
  r.status = PlanStatus::Unsolvable;
  return r;
}
#else
    ;
#endif

}  // namespace hifes::plan
