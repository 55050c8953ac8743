// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A minimum-action STRIPS planner: grounding, A* with an admissible heuristic, duplicate
/// detection and symmetry reduction; a plan validator; and a breadth-first search for checking.
///
/// Heuristic: the maximum of h^max and a landmark heuristic with uniform cost partitioning. Its
/// fact landmarks for a state s (sets of facts false in s of which one must become true) come by
/// regression from the goal: each goal fact false in s; for a landmark F, each precondition c
/// shared by all achievers of F and false in s; and the set of one false non-shared precondition
/// chosen per achiever of F. Each F gives the action landmark "the achievers of F" (less those
/// that need a fact false in s which only actions needing F can add: they cannot come first); a goal fact
/// true in s that every action of one of those landmarks deletes must be achieved again, which
/// gives the landmark of its achievers too. Every plan
/// from s contains an action of each, so splitting each action's cost equally among the
/// landmarks that contain it gives an admissible sum (Karpas & Domshlak 2009), and so does the
/// count of a set of pairwise-disjoint landmarks (picked greedily, smallest first); the larger of
/// the two is used.
///
/// Symmetry: objects that can be swapped without changing the initial state (static facts
/// included) or the goal are interchangeable. States are hashed by a colour refinement that
/// forgets which of the interchangeable objects is which, and two states are merged only after a
/// check that an explicit permutation maps one onto the other, so the reduction is exact and the
/// plan found is optimal. The search stores concrete states, so the plan needs no mapping back.
///
/// Ties: among equal f, the lower h first, then the state generated last. Orders of independent
/// steps that reach the same f form plateaus (a stack of n distinct trays has 2^(n-1) partial
/// stacks); last-in tie-breaking follows one path through them instead of sweeping them.

#include <hifes/errors.hpp>
#include <hifes/pddl.hpp>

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
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace hifes::plan {

using FactId = std::uint32_t;
using ActionId = std::uint32_t;

/// @brief A ground action: its name and arguments, and fact ids (fluents only).
struct GroundAction {
  std::string name;
  std::vector<std::string> args;
  std::vector<FactId> pre, add, del;
  /// "(name arg ...)" in lower case.
  [[nodiscard]] std::string text() const {
    std::string s = "(" + name;
    for (const auto& a : args) s += " " + a;
    return s + ")";
  }
};

/// @brief A grounded task: fluent facts, reachable non-trivial actions, initial state and goal.
struct Task {
  std::vector<std::string> objects;
  std::vector<std::string> fact_predicate;             ///< predicate of each fluent fact
  std::vector<std::vector<std::uint32_t>> fact_args;   ///< object ids of each fluent fact
  std::vector<GroundAction> actions;
  std::vector<FactId> init;
  std::vector<FactId> goal;
  bool trivially_unsolvable = false;  ///< a goal fact is static-false or unreachable
  /// The goal facts that are static-false or unreachable even ignoring delete effects, "(in a b)".
  std::vector<std::string> unreachable_goals;
  std::vector<std::uint32_t> object_class;  ///< interchangeable objects share a class id

  [[nodiscard]] std::size_t fact_count() const noexcept { return fact_predicate.size(); }
  [[nodiscard]] std::string fact_text(FactId f) const {
    std::string s = "(" + fact_predicate[f];
    for (auto a : fact_args[f]) s += " " + objects[a];
    return s + ")";
  }
};

/// @brief Limits on grounding, so an absurd problem is refused rather than exhausting memory.
struct GroundingLimits {
  std::size_t max_actions = 2'000'000;
  std::size_t max_facts = 1'000'000;
};

namespace detail {

/// Typed objects of a problem plus the domain's constants.
struct Universe {
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::map<std::string, std::uint32_t> index;
  std::vector<bool> constant;
};

inline Universe universe(const pddl::Domain& d, const pddl::Problem& p) {
  Universe u;
  for (const auto& c : d.constants) {
    u.index[c.name] = static_cast<std::uint32_t>(u.names.size());
    u.names.push_back(c.name), u.types.push_back(c.type), u.constant.push_back(true);
  }
  for (const auto& o : p.objects) {
    u.index[o.name] = static_cast<std::uint32_t>(u.names.size());
    u.names.push_back(o.name), u.types.push_back(o.type), u.constant.push_back(false);
  }
  return u;
}

inline std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h *= 0xbf58476d1ce4e5b9ULL;
  return h ^ (h >> 31);
}

}  // namespace detail

/// @brief Grounds @p problem of @p domain: binds parameters by type, checks static preconditions,
/// keeps the actions reachable in the delete relaxation, and drops actions that change nothing.
/// @throws InvalidArgument when the grounding would exceed @p limits.
[[nodiscard]] inline Task ground(const pddl::Domain& domain, const pddl::Problem& problem, const GroundingLimits& limits = {}) {
  const auto u = detail::universe(domain, problem);
  // Static predicates: never in an effect.
  std::set<std::string> fluent_preds;
  for (const auto& a : domain.actions) {
    for (const auto& x : a.add) fluent_preds.insert(x.predicate);
    for (const auto& x : a.del) fluent_preds.insert(x.predicate);
  }
  using Key = std::pair<std::string, std::vector<std::uint32_t>>;
  std::set<Key> static_true, init_fluent;
  const auto key_of = [&](const pddl::Atom& at, const std::map<std::string, std::uint32_t>& bind) {
    Key k{at.predicate, {}};
    for (const auto& x : at.args) {
      const auto b = bind.find(x);
      k.second.push_back(b != bind.end() ? b->second : u.index.at(x));
    }
    return k;
  };
  const std::map<std::string, std::uint32_t> none;
  for (const auto& at : problem.init) {
    (fluent_preds.count(at.predicate) ? init_fluent : static_true).insert(key_of(at, none));
  }
  // Enumerate bindings per action.
  struct Proto {
    const pddl::Action* schema;
    std::vector<std::uint32_t> args;
  };
  std::vector<Proto> protos;
  for (const auto& a : domain.actions) {
    std::vector<std::vector<std::uint32_t>> cand(a.params.size());
    for (std::size_t i = 0; i < a.params.size(); ++i) {
      for (std::uint32_t o = 0; o < u.names.size(); ++o) {
        if (domain.is_a(u.types[o], a.params[i].type)) cand[i].push_back(o);
      }
    }
    // static preconditions checkable once all their variables are bound, by the last one's index
    std::vector<std::vector<const pddl::Atom*>> check_at(a.params.size() + 1);
    std::map<std::string, std::size_t> pos;
    for (std::size_t i = 0; i < a.params.size(); ++i) pos[a.params[i].name] = i;
    for (const auto& pre : a.precondition) {
      if (fluent_preds.count(pre.predicate)) continue;
      std::size_t last = 0;
      for (const auto& x : pre.args) {
        const auto it = pos.find(x);
        if (it != pos.end()) last = std::max(last, it->second + 1);
      }
      check_at[last].push_back(&pre);
    }
    std::map<std::string, std::uint32_t> bind;
    std::vector<std::uint32_t> args(a.params.size());
    const auto ok_at = [&](std::size_t level) {
      for (const auto* pre : check_at[level]) {
        if (!static_true.count(key_of(*pre, bind))) return false;
      }
      return true;
    };
    if (!ok_at(0)) continue;
    std::function<void(std::size_t)> rec = [&](std::size_t i) {
      if (i == a.params.size()) {
        if (protos.size() >= limits.max_actions) {
          ::hifes::detail::fail_precondition("ground", "the problem has more than " + std::to_string(limits.max_actions) +
                                                           " ground actions; refusing to ground it");
        }
        protos.push_back({&a, args});
        return;
      }
      for (std::uint32_t o : cand[i]) {
        bind[a.params[i].name] = o;
        args[i] = o;
        if (ok_at(i + 1)) rec(i + 1);
      }
      bind.erase(a.params[i].name);
    };
    rec(0);
  }
  // Relaxed reachability over fluent facts.
  std::map<Key, FactId> fact_id;
  Task t;
  t.objects = u.names;
  const auto intern = [&](const Key& k) {
    const auto it = fact_id.find(k);
    if (it != fact_id.end()) return it->second;
    if (t.fact_predicate.size() >= limits.max_facts) {
      ::hifes::detail::fail_precondition("ground", "the problem has more than " + std::to_string(limits.max_facts) + " facts");
    }
    const FactId id = static_cast<FactId>(t.fact_predicate.size());
    fact_id.emplace(k, id);
    t.fact_predicate.push_back(k.first);
    t.fact_args.push_back(k.second);
    return id;
  };
  std::vector<bool> reached;
  for (const auto& k : init_fluent) intern(k);
  reached.assign(t.fact_predicate.size(), true);
  struct Inst {
    std::vector<Key> pre, add, del;
  };
  std::vector<Inst> inst(protos.size());
  for (std::size_t i = 0; i < protos.size(); ++i) {
    std::map<std::string, std::uint32_t> b;
    for (std::size_t j = 0; j < protos[i].args.size(); ++j) b[protos[i].schema->params[j].name] = protos[i].args[j];
    for (const auto& x : protos[i].schema->precondition)
      if (fluent_preds.count(x.predicate)) inst[i].pre.push_back(key_of(x, b));
    for (const auto& x : protos[i].schema->add) inst[i].add.push_back(key_of(x, b));
    for (const auto& x : protos[i].schema->del) inst[i].del.push_back(key_of(x, b));
  }
  std::vector<bool> live(protos.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < protos.size(); ++i) {
      if (live[i]) continue;
      bool ok = true;
      for (const auto& k : inst[i].pre) {
        const auto it = fact_id.find(k);
        if (it == fact_id.end() || !reached[it->second]) {
          ok = false;
          break;
        }
      }
      if (!ok) continue;
      live[i] = true;
      changed = true;
      for (const auto& k : inst[i].add) {
        const FactId f = intern(k);
        if (f >= reached.size()) reached.resize(f + 1, false);
        reached[f] = true;
      }
    }
  }
  for (std::size_t i = 0; i < protos.size(); ++i) {
    if (!live[i]) continue;
    GroundAction g;
    g.name = protos[i].schema->name;
    for (auto o : protos[i].args) g.args.push_back(u.names[o]);
    for (const auto& k : inst[i].pre) g.pre.push_back(fact_id.at(k));
    for (const auto& k : inst[i].add) g.add.push_back(intern(k));
    for (const auto& k : inst[i].del) {
      const auto it = fact_id.find(k);
      if (it != fact_id.end()) g.del.push_back(it->second);
    }
    const auto uniq = [](std::vector<FactId>& v) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    uniq(g.pre), uniq(g.add), uniq(g.del);
    // PDDL: adds win over deletes of the same fact.
    std::vector<FactId> del;
    std::set_difference(g.del.begin(), g.del.end(), g.add.begin(), g.add.end(), std::back_inserter(del));
    g.del = del;
    const bool adds_new = std::any_of(g.add.begin(), g.add.end(),
                                      [&](FactId f) { return !std::binary_search(g.pre.begin(), g.pre.end(), f); });
    if (!adds_new && g.del.empty()) continue;  // changes nothing
    t.actions.push_back(std::move(g));
  }
  for (const auto& k : init_fluent) t.init.push_back(fact_id.at(k));
  std::sort(t.init.begin(), t.init.end());
  for (const auto& at : problem.goal) {
    const Key k = key_of(at, none);
    const auto unreachable = [&] {
      t.trivially_unsolvable = true;
      std::string text = "(" + at.predicate;
      for (const auto& a : at.args) text += " " + a;
      t.unreachable_goals.push_back(text + ")");
    };
    if (!fluent_preds.count(at.predicate)) {
      if (!static_true.count(k)) unreachable();
      continue;
    }
    const auto it = fact_id.find(k);
    if (it == fact_id.end()) {
      unreachable();
      continue;
    }
    t.goal.push_back(it->second);
  }
  std::sort(t.goal.begin(), t.goal.end());
  t.goal.erase(std::unique(t.goal.begin(), t.goal.end()), t.goal.end());
  // Interchangeable objects: a transposition that maps init (static too) and goal onto themselves.
  std::set<Key> all_init = static_true;
  all_init.insert(init_fluent.begin(), init_fluent.end());
  std::set<Key> goal_set;
  for (const auto& at : problem.goal) goal_set.insert(key_of(at, none));
  std::vector<std::uint32_t> parent(u.names.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  const auto swapped = [](const std::set<Key>& s, std::uint32_t x, std::uint32_t y) {
    for (const auto& k : s) {
      Key m = k;
      bool touched = false;
      for (auto& a : m.second) {
        if (a == x) a = y, touched = true;
        else if (a == y) a = x, touched = true;
      }
      if (touched && !s.count(m)) return false;
    }
    return true;
  };
  if (u.names.size() <= 2000) {
    for (std::uint32_t x = 0; x < u.names.size(); ++x) {
      if (u.constant[x]) continue;
      for (std::uint32_t y = x + 1; y < u.names.size(); ++y) {
        if (u.constant[y] || u.types[x] != u.types[y] || find(x) == find(y)) continue;
        if (swapped(all_init, x, y) && swapped(goal_set, x, y)) parent[find(y)] = find(x);
      }
    }
  }
  t.object_class.resize(u.names.size());
  for (std::uint32_t x = 0; x < u.names.size(); ++x) t.object_class[x] = find(x);
  return t;
}

/// @brief Why a search ended.
enum class PlanStatus : std::uint8_t { Solved, Unsolvable, LimitReached };

[[nodiscard]] constexpr const char* to_string(PlanStatus s) noexcept {
  return s == PlanStatus::Solved ? "solved" : s == PlanStatus::Unsolvable ? "unsolvable" : "limit reached";
}

/// @brief The outcome of a search.
struct [[nodiscard]] PlanResult {
  PlanStatus status = PlanStatus::LimitReached;
  std::vector<ActionId> plan;  ///< action ids into Task::actions
  std::size_t expanded = 0;
  std::size_t generated = 0;
  std::size_t stored = 0;   ///< distinct states kept
  int initial_h = 0;
};

/// @brief Options of the search.
struct PlannerOptions {
  bool symmetry = true;            ///< merge states that differ by interchangeable objects
  bool landmarks = true;           ///< use the landmark heuristic (else h^max alone)
  std::size_t max_expansions = 20'000'000;
  double time_limit_s = 300.0;
};

namespace detail {

class StateSpace {
 public:
  explicit StateSpace(const Task& t) : t_(t), words_((t.fact_count() + 63) / 64) {
    achievers_.resize(t.fact_count());
    for (ActionId a = 0; a < t.actions.size(); ++a)
      for (FactId f : t.actions[a].add) achievers_[f].push_back(a);
    count_.assign(t.actions.size(), 0);
    hmax_.assign(t.fact_count(), 0);
    unsat_.assign(t.actions.size(), 0);
    for (std::uint32_t o = 0; o < t.object_class.size(); ++o) {
      if (t.object_class[o] != o) symmetric_ = true;
    }
    facts_of_object_.resize(t.objects.size());
    for (FactId f = 0; f < t.fact_count(); ++f)
      for (auto o : t.fact_args[f]) facts_of_object_[o].push_back(f);
    for (FactId f = 0; f < t.fact_count(); ++f) fact_index_[{t.fact_predicate[f], t.fact_args[f]}] = f;
  }
  using Bits = std::vector<std::uint64_t>;
  [[nodiscard]] Bits make(const std::vector<FactId>& facts) const {
    Bits b(words_, 0);
    for (FactId f : facts) set(b, f);
    return b;
  }
  static bool test(const Bits& b, FactId f) { return (b[f >> 6] >> (f & 63)) & 1u; }
  static void set(Bits& b, FactId f) { b[f >> 6] |= std::uint64_t{1} << (f & 63); }
  static void reset(Bits& b, FactId f) { b[f >> 6] &= ~(std::uint64_t{1} << (f & 63)); }
  [[nodiscard]] bool applicable(const Bits& s, const GroundAction& a) const {
    return std::all_of(a.pre.begin(), a.pre.end(), [&](FactId f) { return test(s, f); });
  }
  [[nodiscard]] Bits apply(const Bits& s, const GroundAction& a) const {
    Bits n = s;
    for (FactId f : a.del) reset(n, f);
    for (FactId f : a.add) set(n, f);
    return n;
  }
  [[nodiscard]] bool goal(const Bits& s) const {
    return std::all_of(t_.goal.begin(), t_.goal.end(), [&](FactId f) { return test(s, f); });
  }
  /// h^max with unit costs; infinity (INT_MAX) when the goal is unreachable.
  int hmax(const Bits& s) {
    constexpr int inf = std::numeric_limits<int>::max();
    std::fill(hmax_.begin(), hmax_.end(), inf);
    std::vector<FactId> layer;
    for (FactId f = 0; f < t_.fact_count(); ++f)
      if (test(s, f)) hmax_[f] = 0, layer.push_back(f);
    for (ActionId a = 0; a < t_.actions.size(); ++a) unsat_[a] = static_cast<std::uint32_t>(t_.actions[a].pre.size());
    if (users_.empty()) {
      users_.resize(t_.fact_count());
      for (ActionId a = 0; a < t_.actions.size(); ++a)
        for (FactId f : t_.actions[a].pre) users_[f].push_back(a);
      for (ActionId a = 0; a < t_.actions.size(); ++a)
        if (t_.actions[a].pre.empty()) free_.push_back(a);
    }
    std::vector<ActionId> ready = free_;
    int level = 0;
    std::size_t goals_left = 0;
    for (FactId g : t_.goal) goals_left += hmax_[g] == inf;
    int result = 0;
    for (FactId g : t_.goal) result = std::max(result, hmax_[g] == inf ? 0 : hmax_[g]);
    while (goals_left > 0) {
      for (FactId f : layer)
        for (ActionId a : users_[f])
          if (--unsat_[a] == 0) ready.push_back(a);
      if (ready.empty()) return inf;
      ++level;
      layer.clear();
      for (ActionId a : ready) {
        for (FactId f : t_.actions[a].add) {
          if (hmax_[f] == inf) {
            hmax_[f] = level;
            layer.push_back(f);
            if (std::binary_search(t_.goal.begin(), t_.goal.end(), f)) --goals_left, result = std::max(result, level);
          }
        }
      }
      ready.clear();
    }
    return result;
  }
  /// The landmark heuristic with uniform cost partitioning (see the file comment).
  double landmarks(const Bits& s) {
    // Fact landmarks (sets of facts of which one must become true), found by regression from
    // the goal to depth `max_depth`; each gives the action landmark of its facts' achievers.
    constexpr int max_depth = 4;
    lms_.clear();
    seen_sets_.clear();
    queue_.clear();
    for (FactId g : t_.goal) {
      if (!test(s, g)) queue_.push_back({{g}, 0});
    }
    for (std::size_t qi = 0; qi < queue_.size(); ++qi) {
      const std::vector<FactId> facts = queue_[qi].first;
      const int depth = queue_[qi].second;
      if (!seen_sets_.insert(facts).second) continue;
      actions_.emplace_back();
      auto& l = actions_.back();
      const auto in_facts = [&](FactId f) { return std::binary_search(facts.begin(), facts.end(), f); };
      for (FactId f : facts) {
        for (ActionId a : achievers_[f]) {
          // Not a possible first achiever: it needs a fact false in s that only actions needing
          // a fact of F can add (so F would already be true).
          const bool later = std::any_of(t_.actions[a].pre.begin(), t_.actions[a].pre.end(), [&](FactId c) {
            if (test(s, c) || achievers_[c].empty()) return false;
            return std::all_of(achievers_[c].begin(), achievers_[c].end(), [&](ActionId b) {
              return std::any_of(t_.actions[b].pre.begin(), t_.actions[b].pre.end(), in_facts);
            });
          });
          if (!later) l.push_back(a);
        }
      }
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
      if (l.empty()) {
        actions_.clear();
        return std::numeric_limits<double>::infinity();  // a needed fact has no achiever
      }
      lms_.push_back(&l);
      if (depth >= max_depth) continue;
      std::vector<FactId> shared = t_.actions[l[0]].pre;
      for (std::size_t i = 1; i < l.size() && !shared.empty(); ++i) {
        std::vector<FactId> n;
        const auto& pre = t_.actions[l[i]].pre;
        std::set_intersection(shared.begin(), shared.end(), pre.begin(), pre.end(), std::back_inserter(n));
        shared.swap(n);
      }
      for (FactId c : shared)
        if (!test(s, c)) queue_.push_back({{c}, depth + 1});
      std::vector<FactId> disj;
      bool all = true;
      for (ActionId a : l) {
        bool found = false;
        for (FactId c : t_.actions[a].pre) {
          if (test(s, c) || std::binary_search(shared.begin(), shared.end(), c)) continue;
          disj.push_back(c);
          found = true;
          break;
        }
        if (!found) {
          all = false;
          break;
        }
      }
      if (all && !disj.empty()) {
        std::sort(disj.begin(), disj.end());
        disj.erase(std::unique(disj.begin(), disj.end()), disj.end());
        queue_.push_back({disj, depth + 1});
      }
    }
    // Required again: a goal fact true in s that every action of some landmark deletes will be
    // false at some point, so it must be achieved again afterwards.
    for (FactId g : t_.goal) {
      if (!test(s, g)) continue;
      const bool deleted = std::any_of(lms_.begin(), lms_.end(), [&](const auto* l) {
        return std::all_of(l->begin(), l->end(), [&](ActionId a) {
          const auto& del = t_.actions[a].del;
          return std::binary_search(del.begin(), del.end(), g);
        });
      });
      if (deleted && !achievers_[g].empty()) lms_.push_back(&achievers_[g]);
    }
    for (const auto* l : lms_)
      for (ActionId a : *l) ++count_[a];
    double h = 0.0;
    for (const auto* l : lms_) {
      double best = std::numeric_limits<double>::infinity();
      for (ActionId a : *l) best = std::min(best, 1.0 / count_[a]);
      h += best;
    }
    for (const auto* l : lms_)
      for (ActionId a : *l) count_[a] = 0;
    // Pairwise-disjoint landmarks each need an action of their own: pick them greedily, smallest
    // first. Uniform partitioning loses much where a large landmark overlaps small ones.
    std::vector<const std::vector<ActionId>*> order = lms_;
    std::stable_sort(order.begin(), order.end(), [](const auto* x, const auto* y) { return x->size() < y->size(); });
    double disjoint = 0.0;
    for (const auto* l : order) {
      if (std::any_of(l->begin(), l->end(), [&](ActionId a) { return count_[a] != 0; })) continue;
      for (ActionId a : *l) count_[a] = 1;
      disjoint += 1.0;
    }
    for (const auto* l : order)
      for (ActionId a : *l) count_[a] = 0;
    actions_.clear();
    return std::max(h, disjoint);
  }
  // --- symmetry ---------------------------------------------------------------------------
  [[nodiscard]] bool symmetric() const noexcept { return symmetric_; }
  /// Colours of all objects after refinement in state s (objects alone in their class keep a
  /// colour of their own).
  std::vector<std::uint64_t> colours(const Bits& s) const {
    const std::size_t no = t_.objects.size();
    std::vector<std::uint64_t> c(no), n(no);
    for (std::uint32_t o = 0; o < no; ++o) c[o] = mix(t_.object_class[o] == o && !in_class(o) ? 1000003u + o : 7u, t_.object_class[o]);
    std::size_t distinct = 0;
    for (int round = 0; round < 4; ++round) {
      for (std::uint32_t o = 0; o < no; ++o) {
        if (!in_class(o)) {
          n[o] = c[o];
          continue;
        }
        std::vector<std::uint64_t> sig;
        for (FactId f : facts_of_object_[o]) {
          if (!test(s, f)) continue;
          std::uint64_t h = mix(17, std::hash<std::string>{}(t_.fact_predicate[f]));
          const auto& args = t_.fact_args[f];
          for (std::size_t i = 0; i < args.size(); ++i) h = mix(h, args[i] == o ? 0x5bd1e995u + i : c[args[i]]);
          sig.push_back(h);
        }
        std::sort(sig.begin(), sig.end());
        std::uint64_t h = c[o];
        for (auto x : sig) h = mix(h, x);
        n[o] = h;
      }
      c.swap(n);
      std::vector<std::uint64_t> tmp = c;
      std::sort(tmp.begin(), tmp.end());
      const std::size_t d = static_cast<std::size_t>(std::unique(tmp.begin(), tmp.end()) - tmp.begin());
      if (d == distinct) break;
      distinct = d;
    }
    return c;
  }
  /// Hash of a state up to interchangeable objects.
  std::uint64_t key(const Bits& s) const {
    if (!symmetric_) {
      std::uint64_t h = 0;
      for (auto w : s) h = mix(h, w);
      return h;
    }
    const auto c = colours(s);
    std::vector<std::uint64_t> fh;
    for (FactId f = 0; f < t_.fact_count(); ++f) {
      if (!test(s, f)) continue;
      std::uint64_t h = std::hash<std::string>{}(t_.fact_predicate[f]);
      for (auto a : t_.fact_args[f]) h = mix(h, c[a]);
      fh.push_back(h);
    }
    std::sort(fh.begin(), fh.end());
    std::uint64_t h = 0;
    for (auto x : fh) h = mix(h, x);
    return h;
  }
  /// True when a permutation of interchangeable objects maps a onto b (checked explicitly).
  bool equivalent(const Bits& a, const Bits& b) const {
    if (a == b) return true;
    if (!symmetric_) return false;
    const auto ca = colours(a), cb = colours(b);
    std::map<std::uint32_t, std::vector<std::uint32_t>> classes;
    for (std::uint32_t o = 0; o < t_.objects.size(); ++o)
      if (in_class(o)) classes[t_.object_class[o]].push_back(o);
    std::vector<std::uint32_t> perm(t_.objects.size());
    std::iota(perm.begin(), perm.end(), 0u);
    for (auto& [cls, members] : classes) {
      (void)cls;
      auto ma = members, mb = members;
      std::stable_sort(ma.begin(), ma.end(), [&](auto x, auto y) { return ca[x] < ca[y]; });
      std::stable_sort(mb.begin(), mb.end(), [&](auto x, auto y) { return cb[x] < cb[y]; });
      for (std::size_t i = 0; i < ma.size(); ++i) {
        if (ca[ma[i]] != cb[mb[i]]) return false;
        perm[ma[i]] = mb[i];
      }
    }
    for (FactId f = 0; f < t_.fact_count(); ++f) {
      if (!test(a, f)) continue;
      std::vector<std::uint32_t> args = t_.fact_args[f];
      for (auto& x : args) x = perm[x];
      const auto it = fact_index_.find({t_.fact_predicate[f], args});
      if (it == fact_index_.end() || !test(b, it->second)) return false;
    }
    std::size_t na = 0, nb = 0;
    for (auto w : a) na += static_cast<std::size_t>(__builtin_popcountll(w));
    for (auto w : b) nb += static_cast<std::size_t>(__builtin_popcountll(w));
    return na == nb;
  }

 private:
  bool in_class(std::uint32_t o) const {
    if (class_size_.empty()) {
      class_size_.assign(t_.objects.size(), 0);
      for (auto c : t_.object_class) ++class_size_[c];
    }
    return class_size_[t_.object_class[o]] > 1;
  }
  const Task& t_;
  std::size_t words_;
  std::vector<std::vector<ActionId>> achievers_;
  std::vector<std::uint32_t> count_;
  std::vector<const std::vector<ActionId>*> lms_;
  std::deque<std::vector<ActionId>> actions_;  // stable addresses for lms_
  std::set<std::vector<FactId>> seen_sets_;
  std::vector<std::pair<std::vector<FactId>, int>> queue_;
  std::vector<int> hmax_;
  std::vector<std::uint32_t> unsat_;
  std::vector<std::vector<ActionId>> users_;
  std::vector<ActionId> free_;
  bool symmetric_ = false;
  std::vector<std::vector<FactId>> facts_of_object_;
  std::map<std::pair<std::string, std::vector<std::uint32_t>>, FactId> fact_index_;
  mutable std::vector<std::uint32_t> class_size_;
};

}  // namespace detail

/// @brief A* for a plan with the fewest actions (see the file comment for the heuristic and the
/// symmetry reduction). Optimal when it returns Solved.
inline PlanResult astar(const Task& task, const PlannerOptions& opt = {}) {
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
  const auto heuristic = [&](const detail::StateSpace::Bits& s) {
    const int hm = sp.hmax(s);
    if (hm == std::numeric_limits<int>::max()) return hm;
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
  while (!open.empty()) {
    const auto [f, h, order, id] = open.top();
    (void)h, (void)order;
    open.pop();
    if (f > nodes[id].g + nodes[id].h) continue;  // stale entry
    if (sp.goal(nodes[id].state)) {
      for (std::size_t n = id; n != 0; n = nodes[n].parent) r.plan.push_back(nodes[n].action);
      std::reverse(r.plan.begin(), r.plan.end());
      r.status = PlanStatus::Solved;
      r.stored = nodes.size();
      return r;
    }
    if (++r.expanded > opt.max_expansions ||
        ((r.expanded & 255) == 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > opt.time_limit_s)) {
      r.status = PlanStatus::LimitReached;
      r.stored = nodes.size();
      return r;
    }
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
  r.status = PlanStatus::Unsolvable;
  r.stored = nodes.size();
  return r;
}

/// @brief Breadth-first search over concrete states: the reference for optimal plan lengths.
inline PlanResult breadth_first(const Task& task, std::size_t max_states = 5'000'000) {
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

/// @brief The result of checking a plan.
struct [[nodiscard]] Validation {
  bool valid = false;
  std::size_t failed_step = 0;  ///< 0-based step that failed (or plan size when the goal is not reached)
  std::string message;
};

/// @brief Simulates @p plan from the initial state: every precondition must hold, and the goal at the end.
inline Validation validate(const Task& task, const std::vector<ActionId>& plan) {
  detail::StateSpace sp(task);
  auto s = sp.make(task.init);
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (plan[i] >= task.actions.size()) return {false, i, "step " + std::to_string(i + 1) + ": unknown action"};
    const auto& a = task.actions[plan[i]];
    for (FactId f : a.pre) {
      if (!sp.test(s, f)) {
        return {false, i, "step " + std::to_string(i + 1) + " " + a.text() + ": precondition " + task.fact_text(f) + " is false"};
      }
    }
    s = sp.apply(s, a);
  }
  for (FactId g : task.goal) {
    if (!sp.test(s, g)) return {false, plan.size(), "the goal " + task.fact_text(g) + " is false after the plan"};
  }
  if (task.trivially_unsolvable) return {false, plan.size(), "a goal fact can never hold"};
  return {true, plan.size(), "valid"};
}

/// @brief Reads a plan, one "(action arg ...)" per line (';' comments, VAL's format), into action
/// ids. @throws ParseError naming the line of an unknown or inapplicable-by-grounding action.
inline std::vector<ActionId> parse_plan(const Task& task, const std::string& text, const std::string& source = "<plan>") {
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
    if (colon != std::string::npos && norm.find('(') > colon) norm = norm.substr(norm.find('('));
    const auto it = by_text.find(norm);
    if (it == by_text.end()) {
      ::hifes::detail::fail_parse(source, no, 1, "expected a ground action of the problem, found '" + norm.substr(0, 80) + "'");
    }
    out.push_back(it->second);
  }
  return out;
}

}  // namespace hifes::plan
