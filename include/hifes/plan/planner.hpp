// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief A minimum-action STRIPS planner: bounded canonical grounding, A* with an admissible
/// heuristic, duplicate detection and symmetry reduction; a plan validator; and a breadth-first
/// search for checking. docs/planning.md states the limits and the proofs.
///
/// Grounding is canonical (objects, facts and actions in name order), so nothing depends on the
/// order of the input; its work is counted and refused over GroundingLimits. Goal facts that can
/// never hold, or never together, make the task unsolvable before search.
///
/// Heuristic: the maximum of h^max and, on hifes's tidying domain (TaskStructure::Tidy), the tidy
/// bound (detail::TidyBound: the pick-ups and releases each item still needs plus the trips its
/// arrivals force, exact on the tidying families); on other domains a landmark heuristic. Its
/// fact landmarks for a state s (sets of facts false in s of which one must become true) come by
/// regression from the goal: each goal fact false in s; for a landmark F, each precondition c
/// shared by all achievers of F and false in s; and the set of one false non-shared precondition
/// chosen per achiever of F. Each F gives the action landmark "the achievers of F" (less those
/// that need a fact false in s which only actions needing F can add: they cannot come first); a
/// goal fact true in s that every action of one of those landmarks deletes must be achieved
/// again, which gives the landmark of its achievers too. Every plan from s contains an action of
/// each, so splitting each action's cost equally among the landmarks that contain it gives an
/// admissible sum (Karpas & Domshlak 2009), and so does the count of a set of pairwise-disjoint
/// landmarks (picked greedily, smallest first); the larger of the two is used.
///
/// Symmetry: objects that can be swapped without changing the initial state (static facts
/// included) or the goal are interchangeable. States are hashed by a colour refinement that
/// forgets which of the interchangeable objects is which, and two states are merged only after a
/// check that an explicit permutation maps one onto the other, so the reduction is exact and the
/// plan found is optimal. The search stores concrete states, so the plan needs no mapping back.
///
/// Ties: among equal f, the lower h first, then the state generated last. The search stops at a
/// budget of time, memory and expansions (PlannerOptions) and then reports what it proved.

#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/plan/pddl.hpp>
#include <hifes/plan/tidy_domain.hpp>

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
#include <unordered_set>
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

/// @brief Limits on grounding and its work, so an absurd problem is refused within about a second
/// instead of exhausting time or memory. Each refusal names the action's `file:line:column`.
struct GroundingLimits {
  std::size_t max_actions = 500'000;        ///< ground actions (before the reachability pass)
  std::size_t max_facts = 500'000;          ///< distinct fluent facts mentioned
  std::size_t max_bindings = 10'000'000;    ///< partial parameter bindings examined, all actions
  std::size_t max_atoms = 8'000'000;        ///< precondition and effect atoms of all ground actions
  std::size_t max_symmetry_checks = 4'000'000;  ///< fact lookups spent finding interchangeable objects
};

/// @brief What the planner knows of a task's domain beyond STRIPS.
enum class TaskStructure : std::uint8_t {
  General,  ///< any STRIPS domain
  Tidy,     ///< hifes's tidying domain (tidy_domain()): enables the tidy bound, see astar()
};

/// @brief A grounded task: fluent facts, reachable non-trivial actions, initial state and goal.
///
/// Canonical: objects are numbered in name order, facts in (predicate, arguments) order and
/// actions in (name, arguments) order, so the task, and every search on it, is the same whatever
/// the order of the objects, the init facts, the goal facts or the actions in the input.
struct Task {
  std::vector<std::string> objects;                    ///< constants and objects, in name order
  std::vector<std::string> object_type;                ///< the declared type of each object
  std::vector<std::string> fact_predicate;             ///< predicate of each fluent fact
  std::vector<std::vector<std::uint32_t>> fact_args;   ///< object ids of each fluent fact
  std::vector<GroundAction> actions;
  std::vector<FactId> init;
  std::vector<FactId> goal;
  bool trivially_unsolvable = false;  ///< shown unsolvable before search (see unreachable_goals)
  /// Why it is trivially unsolvable: goal facts that are static-false or unreachable even ignoring
  /// delete effects, "(in a b)", or two goal facts that can never hold together, "(a) and (b)".
  std::vector<std::string> unreachable_goals;
  std::vector<std::uint32_t> object_class;  ///< interchangeable objects share a class id
  TaskStructure structure = TaskStructure::General;

  [[nodiscard]] std::size_t fact_count() const noexcept { return fact_predicate.size(); }
  [[nodiscard]] std::string fact_text(FactId f) const {
    std::string s = "(" + fact_predicate[f];
    for (auto a : fact_args[f]) s += " " + objects[a];
    return s + ")";
  }
};

namespace detail {

/// Hash of a small vector of ids (a fact: predicate rank, then object ids).
struct IdsHash {
  std::size_t operator()(const std::vector<std::uint32_t>& v) const noexcept {
    std::uint64_t h = 0x84222325cbf29ce4ULL;
    for (auto x : v) h = (h ^ x) * 0x100000001b3ULL;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
using FactSet = std::unordered_set<std::vector<std::uint32_t>, IdsHash>;

inline std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h *= 0xbf58476d1ce4e5b9ULL;
  return h ^ (h >> 31);
}

/// Colour refinement's step: @p seed folded with the sorted signature @p sig (sorted in place).
inline std::uint64_t fold_sorted(std::uint64_t seed, std::vector<std::uint64_t>& sig) {
  std::sort(sig.begin(), sig.end());
  for (auto x : sig) seed = mix(seed, x);
  return seed;
}

/// The number of distinct colours.
inline std::size_t distinct_colours(std::vector<std::uint64_t> c) {
  std::sort(c.begin(), c.end());
  return static_cast<std::size_t>(std::unique(c.begin(), c.end()) - c.begin());
}

[[noreturn]] inline void fail_grounding(const pddl::Domain& d, const pddl::Action* a, const std::string& what) {
  if (a) ::hifes::detail::fail_parse(d.source.empty() ? "<domain>" : d.source, a->where.line, a->where.column, what);
  ::hifes::detail::fail_precondition("ground", what);
}

/// A GroundingLimits ceiling reached: a LimitError at the action (or the problem) that reached it.
[[noreturn]] inline void fail_grounding_limit(const pddl::Domain& d, const pddl::Problem& p, const pddl::Action* a,
                                              const std::string& what) {
  if (a) ::hifes::detail::fail_limit(d.source.empty() ? "<domain>" : d.source, a->where.line, a->where.column, what);
  ::hifes::detail::fail_limit(p.source.empty() ? "<problem>" : p.source, 0, 0, what);
}

/// An action schema with its variables numbered: each atom is a predicate rank and, per
/// argument, a parameter index or (with the top bit set) an object id.
struct Schema {
  const pddl::Action* action = nullptr;
  struct A {
    std::uint32_t pred;
    std::vector<std::uint32_t> args;
  };
  std::vector<A> fluent_pre, add, del;
  std::vector<std::vector<A>> static_at;  ///< static preconditions, by the level that binds them last
};
constexpr std::uint32_t object_bit = 0x80000000u;

inline void instantiate(const Schema::A& a, const std::vector<std::uint32_t>& binding, std::vector<std::uint32_t>& out) {
  out.clear();
  out.push_back(a.pred);
  for (auto x : a.args) out.push_back(x & object_bit ? x & ~object_bit : binding[x]);
}

/// True when swapping objects x and y maps every fact of @p s touching them into @p s.
inline bool swap_preserves(const FactSet& s, const std::vector<std::vector<const std::vector<std::uint32_t>*>>& touching, std::uint32_t x,
                           std::uint32_t y, std::size_t& budget) {
  std::vector<std::uint32_t> m;
  for (auto o : {x, y}) {
    for (const auto* f : touching[o]) {
      if (budget == 0) return false;
      --budget;
      m = *f;
      for (std::size_t i = 1; i < m.size(); ++i) m[i] = m[i] == x ? y : m[i] == y ? x : m[i];
      if (!s.count(m)) return false;
    }
  }
  return true;
}

/// Interchangeable objects: colour refinement over the init and goal facts (at most 32 rounds)
/// proposes classes, and
/// a transposition is kept only when it maps the init and the goal onto themselves (checked on the
/// facts touching the two objects). Transpositions that hold compose, so each object is checked
/// against one representative of each group found so far in its colour. Constants are never merged.
inline std::vector<std::uint32_t> interchangeable(std::size_t n, const std::vector<std::string>& types, const std::vector<bool>& constant,
                                                  const FactSet& init, const FactSet& goal, std::size_t budget) {
  std::vector<std::vector<const std::vector<std::uint32_t>*>> touch_init(n), touch_goal(n);
  for (const auto& f : init)
    for (std::size_t i = 1; i < f.size(); ++i)
      if (touch_init[f[i]].empty() || touch_init[f[i]].back() != &f) touch_init[f[i]].push_back(&f);
  for (const auto& f : goal)
    for (std::size_t i = 1; i < f.size(); ++i)
      if (touch_goal[f[i]].empty() || touch_goal[f[i]].back() != &f) touch_goal[f[i]].push_back(&f);
  // Colour refinement (1-dimensional Weisfeiler-Leman) to a fixpoint, at most n rounds.
  std::vector<std::uint64_t> colour(n), next(n);
  for (std::uint32_t o = 0; o < n; ++o) colour[o] = constant[o] ? mix(0xc0ffee, o) : std::hash<std::string>{}(types[o]);
  std::size_t classes = 0;
  std::vector<std::uint64_t> sig;
  for (std::size_t round = 0; round < 32; ++round) {  // enough to split what the check would refuse
    for (std::uint32_t o = 0; o < n; ++o) {
      sig.clear();
      for (int g = 0; g < 2; ++g) {
        for (const auto* f : (g ? touch_goal : touch_init)[o]) {
          std::uint64_t h = mix(static_cast<std::uint64_t>(g) + 1, (*f)[0]);
          for (std::size_t i = 1; i < f->size(); ++i) h = mix(h, (*f)[i] == o ? 0x5bd1e995u + i : colour[(*f)[i]]);
          sig.push_back(h);
        }
      }
      next[o] = fold_sorted(colour[o], sig);
    }
    colour.swap(next);
    const std::size_t d = distinct_colours(colour);
    if (d == classes || d == n) break;
    classes = d;
  }
  std::vector<std::uint32_t> cls(n);
  std::iota(cls.begin(), cls.end(), 0u);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> reps;  // colour -> representatives
  for (std::uint32_t o = 0; o < n; ++o) {
    if (constant[o]) continue;
    auto& r = reps[colour[o]];
    bool merged = false;
    for (auto rep : r) {
      if (budget == 0) break;
      if (swap_preserves(init, touch_init, rep, o, budget) && swap_preserves(goal, touch_goal, rep, o, budget)) {
        cls[o] = rep;
        merged = true;
        break;
      }
    }
    if (!merged) r.push_back(o);
  }
  return cls;
}

/// True when @p d has exactly the actions of hifes's tidying domain (names, parameter types,
/// preconditions and effects up to the names of the variables).
inline bool is_tidy_domain(const pddl::Domain& d) {
  static const pddl::Domain tidy = tidy_domain();
  if (d.actions.size() != tidy.actions.size()) return false;
  const auto shape = [](const pddl::Action& a) {
    std::map<std::string, std::string> var;
    for (std::size_t i = 0; i < a.params.size(); ++i) var[a.params[i].name] = "$" + std::to_string(i);
    std::vector<std::string> out;
    for (const auto& p : a.params) out.push_back(p.type);
    const auto atoms = [&](const std::vector<pddl::Atom>& v, const char* tag) {
      std::vector<std::string> s;
      for (const auto& x : v) {
        std::string t = tag + x.predicate;
        for (const auto& y : x.args) t += " " + (var.count(y) ? var[y] : y);
        s.push_back(t);
      }
      std::sort(s.begin(), s.end());
      return s;
    };
    for (const auto* tag : {"pre ", "add ", "del "}) {
      const auto& v = tag[0] == 'p' ? a.precondition : tag[0] == 'a' ? a.add : a.del;
      for (auto& s : atoms(v, tag)) out.push_back(std::move(s));
    }
    return out;
  };
  for (const auto& t : tidy.actions) {
    const auto it = std::find_if(d.actions.begin(), d.actions.end(), [&](const pddl::Action& a) { return a.name == t.name; });
    if (it == d.actions.end() || shape(*it) != shape(t)) return false;
  }
  return true;
}

}  // namespace detail

/// @brief Grounds @p problem of @p domain: binds parameters by type, checks static preconditions,
/// keeps the actions reachable in the delete relaxation, and drops actions that change nothing.
///
/// Work is bounded before memory is spent: bindings are enumerated depth first without recursion,
/// each binding examined counts against GroundingLimits::max_bindings, and the ground actions and
/// their atoms are counted before they are built. The result is canonical (see Task).
/// @throws ParseError at the action's `file:line:column` when it exceeds @p limits.
[[nodiscard]] inline Task ground(const pddl::Domain& domain, const pddl::Problem& problem, const GroundingLimits& limits = {}) {
  Task t;
  // Objects in name order (constants first when names tie, which the reader does not allow).
  std::vector<std::pair<std::string, std::pair<std::string, bool>>> objs;
  for (const auto& c : domain.constants) objs.push_back({c.name, {c.type, true}});
  for (const auto& o : problem.objects) objs.push_back({o.name, {o.type, false}});
  std::sort(objs.begin(), objs.end());
  std::map<std::string, std::uint32_t> index;
  std::vector<bool> constant;
  for (const auto& [name, tc] : objs) {
    index.emplace(name, static_cast<std::uint32_t>(t.objects.size()));
    t.objects.push_back(name), t.object_type.push_back(tc.first), constant.push_back(tc.second);
  }
  const std::size_t no = t.objects.size();
  // Predicates in name order; fluent = in some effect.
  std::set<std::string> fluent_names;
  for (const auto& a : domain.actions) {
    for (const auto& x : a.add) fluent_names.insert(x.predicate);
    for (const auto& x : a.del) fluent_names.insert(x.predicate);
  }
  std::vector<std::string> preds;
  for (const auto& p : domain.predicates) preds.push_back(p.name);
  for (const auto& at : problem.init) preds.push_back(at.predicate);
  for (const auto& at : problem.goal) preds.push_back(at.predicate);
  std::sort(preds.begin(), preds.end());
  preds.erase(std::unique(preds.begin(), preds.end()), preds.end());
  const auto pred_rank = [&](const std::string& p) {
    return static_cast<std::uint32_t>(std::lower_bound(preds.begin(), preds.end(), p) - preds.begin());
  };
  std::vector<bool> fluent(preds.size());
  for (std::size_t i = 0; i < preds.size(); ++i) fluent[i] = fluent_names.count(preds[i]) > 0;
  const auto ground_atom = [&](const pddl::Atom& at) {
    std::vector<std::uint32_t> k{pred_rank(at.predicate)};
    for (const auto& x : at.args) {
      const auto it = index.find(x);
      if (it == index.end()) {  // the reader checks this; a Problem built in code may not
        ::hifes::detail::fail_parse(problem.source.empty() ? "<problem>" : problem.source, at.where.line, at.where.column,
                                    "expected a declared object, found '" + x + "' in (" + at.predicate + " ...)");
      }
      k.push_back(it->second);
    }
    return k;
  };
  detail::FactSet static_true, init_fluent, init_all, goal_all;
  for (const auto& at : problem.init) {
    auto k = ground_atom(at);
    init_all.insert(k);
    (fluent[k[0]] ? init_fluent : static_true).insert(std::move(k));
  }
  for (const auto& at : problem.goal) goal_all.insert(ground_atom(at));
  // Schemas in name order, their atoms numbered.
  std::vector<const pddl::Action*> order;
  for (const auto& a : domain.actions) order.push_back(&a);
  std::sort(order.begin(), order.end(), [](const auto* x, const auto* y) { return x->name < y->name; });
  std::vector<detail::Schema> schemas;
  for (const auto* a : order) {
    detail::Schema s;
    s.action = a;
    std::map<std::string, std::uint32_t> pos;
    for (std::size_t i = 0; i < a->params.size(); ++i) pos[a->params[i].name] = static_cast<std::uint32_t>(i);
    const auto number = [&](const pddl::Atom& at) {
      detail::Schema::A x{pred_rank(at.predicate), {}};
      for (const auto& y : at.args) {
        const auto it = pos.find(y);
        if (it == pos.end() && !index.count(y)) detail::fail_grounding(domain, a, "expected a parameter or a constant, found '" + y + "'");
        x.args.push_back(it != pos.end() ? it->second : index.at(y) | detail::object_bit);
      }
      return x;
    };
    s.static_at.resize(a->params.size() + 1);
    for (const auto& pre : a->precondition) {
      auto x = number(pre);
      if (fluent[x.pred]) {
        s.fluent_pre.push_back(std::move(x));
        continue;
      }
      std::size_t last = 0;
      for (auto y : x.args)
        if (!(y & detail::object_bit)) last = std::max<std::size_t>(last, y + 1);
      s.static_at[last].push_back(std::move(x));
    }
    for (const auto& e : a->add) s.add.push_back(number(e));
    for (const auto& e : a->del) s.del.push_back(number(e));
    schemas.push_back(std::move(s));
  }
  // Enumerate bindings depth first with an explicit stack; protos are (schema, first arg offset).
  std::vector<std::pair<std::uint32_t, std::size_t>> protos;
  std::vector<std::uint32_t> proto_args;
  std::size_t work = 0, atoms = 0;
  std::vector<std::uint32_t> buf;
  for (std::uint32_t si = 0; si < schemas.size(); ++si) {
    const auto& s = schemas[si];
    const auto* a = s.action;
    const std::size_t np = a->params.size();
    std::vector<std::vector<std::uint32_t>> cand(np);
    for (std::size_t i = 0; i < np; ++i)
      for (std::uint32_t o = 0; o < no; ++o)
        if (domain.is_a(t.object_type[o], a->params[i].type)) cand[i].push_back(o);
    const std::size_t per_action = s.fluent_pre.size() + s.add.size() + s.del.size() + np;
    std::vector<std::uint32_t> binding(np);
    const auto ok_at = [&](std::size_t level) {
      for (const auto& pre : s.static_at[level]) {
        detail::instantiate(pre, binding, buf);
        if (!static_true.count(buf)) return false;
      }
      return true;
    };
    if (!ok_at(0)) continue;
    std::vector<std::size_t> next(np + 1, 0);  // next candidate to try at each level
    std::size_t level = 0;
    while (true) {
      if (level == np) {
        if (protos.size() >= limits.max_actions)
          detail::fail_grounding_limit(domain, problem, a, "expected at most " + std::to_string(limits.max_actions) +
                                                " ground actions (GroundingLimits::max_actions), found more; refusing to ground");
        atoms += per_action;
        if (atoms > limits.max_atoms)
          detail::fail_grounding_limit(domain, problem, a, "expected at most " + std::to_string(limits.max_atoms) +
                                                " atoms in the ground actions (GroundingLimits::max_atoms), found more; refusing to ground");
        protos.emplace_back(si, proto_args.size());
        proto_args.insert(proto_args.end(), binding.begin(), binding.end());
        if (level == 0) break;
        --level;
        continue;
      }
      if (next[level] == cand[level].size()) {
        next[level] = 0;
        if (level == 0) break;
        --level;
        continue;
      }
      if (++work > limits.max_bindings)
        detail::fail_grounding_limit(domain, problem, a, "expected at most " + std::to_string(limits.max_bindings) +
                                              " parameter bindings to examine (GroundingLimits::max_bindings), found more; refusing to ground");
      binding[level] = cand[level][next[level]++];
      if (ok_at(level + 1)) ++level;
    }
  }
  // Fluent facts mentioned by the protos (and the init), then relaxed reachability by counters.
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, detail::IdsHash> mentioned;
  std::vector<const std::vector<std::uint32_t>*> key_of;
  const auto intern = [&](const std::vector<std::uint32_t>& k) {
    const auto it = mentioned.find(k);
    if (it != mentioned.end()) return it->second;
    if (mentioned.size() >= limits.max_facts)
      detail::fail_grounding_limit(domain, problem, nullptr, "expected at most " + std::to_string(limits.max_facts) +
                                                  " facts (GroundingLimits::max_facts), found more; refusing to ground");
    const auto id = static_cast<std::uint32_t>(mentioned.size());
    key_of.push_back(&mentioned.emplace(k, id).first->first);
    return id;
  };
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  const auto lookup = [&](const std::vector<std::uint32_t>& k) {
    const auto it = mentioned.find(k);
    return it == mentioned.end() ? none : it->second;
  };
  for (const auto& k : init_fluent) intern(k);
  std::vector<std::uint32_t> pre_off{0}, pre_ids, add_off{0}, add_ids;
  std::vector<std::uint32_t> binding;
  for (const auto& [si, off] : protos) {
    const auto& s = schemas[si];
    binding.assign(proto_args.begin() + static_cast<std::ptrdiff_t>(off),
                   proto_args.begin() + static_cast<std::ptrdiff_t>(off + s.action->params.size()));
    for (const auto& x : s.fluent_pre) detail::instantiate(x, binding, buf), pre_ids.push_back(intern(buf));
    for (const auto& x : s.add) detail::instantiate(x, binding, buf), add_ids.push_back(intern(buf));
    pre_off.push_back(static_cast<std::uint32_t>(pre_ids.size()));
    add_off.push_back(static_cast<std::uint32_t>(add_ids.size()));
  }
  const std::size_t nf = mentioned.size();
  std::vector<std::uint32_t> unsat(protos.size());
  std::vector<std::vector<std::uint32_t>> users(nf);
  std::vector<bool> reached(nf, false), live(protos.size(), false);
  std::vector<std::uint32_t> queue;
  for (const auto& k : init_fluent) reached[lookup(k)] = true, queue.push_back(lookup(k));
  std::vector<std::uint32_t> ready;
  for (std::uint32_t i = 0; i < protos.size(); ++i) {
    std::vector<std::uint32_t> pre(pre_ids.begin() + pre_off[i], pre_ids.begin() + pre_off[i + 1]);
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    unsat[i] = static_cast<std::uint32_t>(pre.size());
    for (auto f : pre) users[f].push_back(i);
    if (pre.empty()) ready.push_back(i);
  }
  const auto fire = [&](std::uint32_t i) {
    live[i] = true;
    for (auto j = add_off[i]; j < add_off[i + 1]; ++j)
      if (!reached[add_ids[j]]) reached[add_ids[j]] = true, queue.push_back(add_ids[j]);
  };
  for (auto i : ready) fire(i);
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (auto i : users[queue[q]])
      if (--unsat[i] == 0) fire(i);
  // Reached facts get canonical ids: sorted by (predicate, arguments).
  std::vector<std::uint32_t> reached_list;
  for (std::uint32_t f = 0; f < nf; ++f)
    if (reached[f]) reached_list.push_back(f);
  std::sort(reached_list.begin(), reached_list.end(), [&](auto x, auto y) { return *key_of[x] < *key_of[y]; });
  std::vector<FactId> canon(nf, none);
  for (std::size_t i = 0; i < reached_list.size(); ++i) {
    const auto& k = *key_of[reached_list[i]];
    canon[reached_list[i]] = static_cast<FactId>(i);
    t.fact_predicate.push_back(preds[k[0]]);
    t.fact_args.emplace_back(k.begin() + 1, k.end());
  }
  const auto uniq = [](std::vector<FactId>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  for (std::uint32_t i = 0; i < protos.size(); ++i) {
    if (!live[i]) continue;
    const auto& s = schemas[protos[i].first];
    GroundAction g;
    g.name = s.action->name;
    binding.assign(proto_args.begin() + static_cast<std::ptrdiff_t>(protos[i].second),
                   proto_args.begin() + static_cast<std::ptrdiff_t>(protos[i].second + s.action->params.size()));
    for (auto o : binding) g.args.push_back(t.objects[o]);
    for (auto j = pre_off[i]; j < pre_off[i + 1]; ++j) g.pre.push_back(canon[pre_ids[j]]);
    for (auto j = add_off[i]; j < add_off[i + 1]; ++j) g.add.push_back(canon[add_ids[j]]);
    for (const auto& x : s.del) {
      detail::instantiate(x, binding, buf);
      const auto f = lookup(buf);
      if (f != none && canon[f] != none) g.del.push_back(canon[f]);
    }
    uniq(g.pre), uniq(g.add), uniq(g.del);
    // PDDL: adds win over deletes of the same fact.
    std::vector<FactId> del;
    std::set_difference(g.del.begin(), g.del.end(), g.add.begin(), g.add.end(), std::back_inserter(del));
    g.del = std::move(del);
    const bool adds_new = std::any_of(g.add.begin(), g.add.end(),
                                      [&](FactId f) { return !std::binary_search(g.pre.begin(), g.pre.end(), f); });
    if (!adds_new && g.del.empty()) continue;  // changes nothing
    t.actions.push_back(std::move(g));
  }
  for (const auto& k : init_fluent) t.init.push_back(canon[lookup(k)]);
  uniq(t.init);
  // The goal, in canonical order; facts no action can reach make the task trivially unsolvable.
  std::vector<std::vector<std::uint32_t>> goal_keys(goal_all.begin(), goal_all.end());
  std::sort(goal_keys.begin(), goal_keys.end());
  const auto text = [&](const std::vector<std::uint32_t>& k) {
    std::string s = "(" + preds[k[0]];
    for (std::size_t i = 1; i < k.size(); ++i) s += " " + t.objects[k[i]];
    return s + ")";
  };
  for (const auto& k : goal_keys) {
    const bool ok = fluent[k[0]] ? lookup(k) != none && canon[lookup(k)] != none : static_true.count(k) > 0;
    if (!ok) {
      t.trivially_unsolvable = true;
      t.unreachable_goals.push_back(text(k));
    } else if (fluent[k[0]]) {
      t.goal.push_back(canon[lookup(k)]);
    }
  }
  uniq(t.goal);
  // Two goal facts that no state reachable from the init has together (an inductive mutex: not
  // both in the init, and every action that adds one deletes the other or needs the one it adds).
  if (!t.trivially_unsolvable && t.goal.size() <= 2000) {
    std::vector<std::vector<ActionId>> adders(t.fact_count());
    for (ActionId a = 0; a < t.actions.size(); ++a)
      for (FactId f : t.actions[a].add)
        if (std::binary_search(t.goal.begin(), t.goal.end(), f)) adders[f].push_back(a);
    const auto keeps_out = [&](FactId p, FactId q) {  // every adder of p leaves q false
      return std::all_of(adders[p].begin(), adders[p].end(), [&](ActionId a) {
        const auto& g = t.actions[a];
        if (std::binary_search(g.add.begin(), g.add.end(), q)) return false;
        return std::binary_search(g.del.begin(), g.del.end(), q) || std::binary_search(g.pre.begin(), g.pre.end(), p);
      });
    };
    std::size_t checks = 0;
    for (std::size_t i = 0; i < t.goal.size() && checks < limits.max_symmetry_checks; ++i) {
      for (std::size_t j = i + 1; j < t.goal.size() && checks < limits.max_symmetry_checks; ++j) {
        const FactId p = t.goal[i], q = t.goal[j];
        checks += adders[p].size() + adders[q].size() + 1;
        const bool both = std::binary_search(t.init.begin(), t.init.end(), p) && std::binary_search(t.init.begin(), t.init.end(), q);
        if (!both && keeps_out(p, q) && keeps_out(q, p)) {
          t.trivially_unsolvable = true;
          t.unreachable_goals.push_back(t.fact_text(p) + " and " + t.fact_text(q));
        }
      }
    }
  }
  t.object_class = detail::interchangeable(no, t.object_type, constant, init_all, goal_all, limits.max_symmetry_checks);
  t.structure = detail::is_tidy_domain(domain) ? TaskStructure::Tidy : TaskStructure::General;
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
  bool symmetry = true;            ///< merge states that differ by interchangeable objects
  bool landmarks = true;           ///< use the landmark heuristic where the tidy bound is not used (else h^max alone)
  std::size_t max_expansions = 20'000'000;
  double time_limit_s = 60.0;      ///< search time budget
  bool tidy_bound = true;          ///< on TaskStructure::Tidy tasks, use the tidy bound (see TidyBound)
  std::size_t memory_limit_bytes = std::size_t{1} << 30;  ///< search memory budget (estimated)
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
        n[o] = fold_sorted(c[o], sig);
      }
      c.swap(n);
      const std::size_t d = distinct_colours(c);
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

/// The tidy bound (TaskStructure::Tidy): a lower bound on the actions left, from the items that
/// must still be picked up and released and the trips the robot must still make. See
/// docs/planning.md for the proof that it never overestimates.
///
/// Items: an item whose goal (at/on/in with it first) is false needs a pick-up (unless held) and a
/// release. An item y with a false goal (on x y) or (in x y) must rest at a place when x is put on
/// it (every such action needs (at y p)); if y does not rest at a place now it needs a release at a
/// place first, and, when its own goal is on or in another item, one more pick-up and release
/// after that. These are actions moving that item, so they add up over items.
///
/// Trips: units must arrive at a place q. A unit is an item whose only goal is (at x q), or the
/// set of items whose only goal is on or in the same item z whose only goal, (at z q), holds, when the item (or one of
/// the set) is not at q and not on or in anything (it rests at another place, or is held). A unit
/// arrives held by an arm (at most c arms per arrival), or its items ride on something they were
/// put on for the trip (a release and a pick-up more than counted above), or z travels to fetch
/// them (z leaves q and comes back: two pick-ups and two releases where at most one of each is
/// counted). With k units arriving the costly ways, at least ceil((u - k) / c) arrivals at q, and
/// the robot's walk has at least max(sum over q of A_q, 2 A_q - 1, or 2 A_q when it starts at q)
/// moves. Each such unit lowers that by at most 2 and costs at least 2, so k = 0 gives the bound.
class TidyBound {
 public:
  explicit TidyBound(const Task& t) : t_(t) {
    if (t.structure != TaskStructure::Tidy) return;
    const std::size_t no = t.objects.size();
    item_.assign(no, none), place_.assign(no, none);
    std::size_t robots = 0;
    for (std::uint32_t o = 0; o < no; ++o) {
      const auto& ty = t.object_type[o];
      if (ty == "item") item_[o] = static_cast<std::uint32_t>(items_++);
      else if (ty == "place") place_[o] = static_cast<std::uint32_t>(places_++);
      else if (ty == "arm") ++arms_;
      else if (ty == "robot") ++robots;
    }
    if (robots != 1 || arms_ == 0) return;
    kind_.assign(t.fact_count(), Other), a_.assign(t.fact_count(), none), b_.assign(t.fact_count(), none);
    for (FactId f = 0; f < t.fact_count(); ++f) {
      const auto& p = t.fact_predicate[f];
      const auto& x = t.fact_args[f];
      if (p == "robot-at") kind_[f] = RobotAt, b_[f] = place_[x[1]];
      else if (p == "at") kind_[f] = At, a_[f] = item_[x[0]], b_[f] = place_[x[1]];
      else if (p == "on") kind_[f] = On, a_[f] = item_[x[0]], b_[f] = item_[x[1]];
      else if (p == "in") kind_[f] = In, a_[f] = item_[x[0]], b_[f] = item_[x[1]];
      else if (p == "holding") kind_[f] = Holding, a_[f] = item_[x[1]];
    }
    // The invariants the bound relies on, checked on the initial state (the actions keep them):
    // the robot at one place; each item at one place, on or in one item, or held; no cycle.
    Decoded d;
    std::vector<int> where(items_, 0);
    int robot_facts = 0;
    for (FactId f : t.init) {
      if (kind_[f] == RobotAt) ++robot_facts;
      if (kind_[f] == At || kind_[f] == On || kind_[f] == In || kind_[f] == Holding) ++where[a_[f]];
    }
    if (robot_facts != 1 || std::any_of(where.begin(), where.end(), [](int w) { return w != 1; })) return;
    decode(make_bits(t.init), d);
    for (std::uint32_t x = 0; x < items_; ++x) {
      std::size_t steps = 0;
      for (auto y = d.parent[x]; y != none; y = d.parent[y])
        if (++steps > items_) return;  // a cycle of on/in
    }
    // Goals per item.
    goal_facts_.resize(items_);
    own_.assign(items_, none);
    has_onin_.assign(items_, false);
    std::vector<int> at_goals(items_, 0), other_goals(items_, 0);
    for (FactId g : t.goal) {
      if (kind_[g] == At || kind_[g] == On || kind_[g] == In) goal_facts_[a_[g]].push_back(g);
      if (kind_[g] == At) ++at_goals[a_[g]], own_[a_[g]] = b_[g];
      if (kind_[g] == On || kind_[g] == In) ++other_goals[a_[g]], has_onin_[a_[g]] = true, carrier_goals_.push_back(g);
    }
    keyed_.assign(items_, none);
    keyed_on_.assign(items_, false);
    for (std::uint32_t x = 0; x < items_; ++x) {
      if (at_goals[x] != 1 || other_goals[x] != 0) own_[x] = none;
      if (at_goals[x] == 0 && other_goals[x] == 1) {
        for (FactId g : goal_facts_[x])
          if (kind_[g] == On || kind_[g] == In) keyed_[x] = b_[g], keyed_on_[x] = kind_[g] == On;
      }
    }
    key_seen_.assign(items_, 0);
    enabled_ = true;
    d_ = std::move(d);
  }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  /// The bound in state @p s (a bit set over the task's facts).
  int operator()(const std::vector<std::uint64_t>& s) {
    decode(s, d_);
    auto& d = d_;
    std::fill(must_rest_.begin(), must_rest_.end(), false);
    must_rest_.resize(items_, false);
    for (FactId g : carrier_goals_)
      if (!test(s, g) && d.place[b_[g]] == none) must_rest_[b_[g]] = true;
    int need = 0;
    for (std::uint32_t x = 0; x < items_; ++x) {
      const int pick = d.held[x] ? 0 : 1;
      if (must_rest_[x]) {
        need += pick + 1 + (has_onin_[x] ? 2 : 0);
      } else if (std::any_of(goal_facts_[x].begin(), goal_facts_[x].end(), [&](FactId g) { return !test(s, g); })) {
        need += pick + 1;
      }
    }
    units_.assign(places_, 0);
    // Carriers y (only goal (at y q)) with a child to come: an item whose only goal is on or in y,
    // resting at another place or held.
    away_.assign(items_, 0);
    for (std::uint32_t x = 0; x < items_; ++x) {
      const auto z = keyed_[x];
      if (z == none || own_[z] == none || d.parent[x] != none) continue;
      if ((d.held[x] ? d.robot : d.place[x]) != own_[z]) away_[z] = static_cast<std::uint8_t>(away_[z] | (keyed_on_[x] ? 3 : 1));
    }
    ++stamp_;
    for (std::uint32_t z = 0; z < items_; ++z) {
      // z rests at its goal place, or must rest somewhere first: at q (the child comes to it) or
      // elsewhere (then z needs another pick-up and release, 2, at least what the unit adds).
      if (away_[z] && (d.place[z] == own_[z] || must_rest_[z])) ++units_[own_[z]], key_seen_[z] = stamp_;
    }
    for (std::uint32_t x = 0; x < items_; ++x) {
      const auto q = own_[x];
      if (q == none) continue;
      auto now = d.held[x] ? d.robot : d.place[x];
      if (d.parent[x] != none) {
        // Riding on y, which must first take a child on (on y, so y must be clear): x leaves y
        // before y gets to q (x is a unit), or y takes x to q and the child comes on its own.
        const auto y = d.parent[x];
        if (!d.on[x] || own_[y] != q || d.parent[y] != none || !(away_[y] & 2) || key_seen_[y] == stamp_) continue;
        key_seen_[y] = stamp_;
        now = d.held[y] ? d.robot : d.place[y];
      }
      if (now != q) ++units_[q];
    }
    int sum = 0, alternate = 0;
    for (std::uint32_t q = 0; q < places_; ++q) {
      const int arrivals = static_cast<int>((units_[q] + arms_ - 1) / arms_);
      if (arrivals == 0) continue;
      sum += arrivals;
      alternate = std::max(alternate, 2 * arrivals - (d.robot == q ? 0 : 1));
    }
    return need + std::max(sum, alternate);
  }

 private:
  enum Kind : std::uint8_t { Other, RobotAt, At, On, In, Holding };
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  struct Decoded {
    std::uint32_t robot = none;
    std::vector<std::uint32_t> place, parent;
    std::vector<bool> held, on;  // on: the parent is below (on), not around (in)
  };
  static bool test(const std::vector<std::uint64_t>& b, FactId f) { return (b[f >> 6] >> (f & 63)) & 1u; }
  [[nodiscard]] std::vector<std::uint64_t> make_bits(const std::vector<FactId>& facts) const {
    std::vector<std::uint64_t> b((t_.fact_count() + 63) / 64, 0);
    for (FactId f : facts) b[f >> 6] |= std::uint64_t{1} << (f & 63);
    return b;
  }
  void decode(const std::vector<std::uint64_t>& s, Decoded& d) const {
    d.robot = none;
    d.place.assign(items_, none), d.parent.assign(items_, none), d.held.assign(items_, false), d.on.assign(items_, false);
    for (std::size_t w = 0; w < s.size(); ++w) {
      for (std::uint64_t bits = s[w]; bits != 0; bits &= bits - 1) {
        const auto f = static_cast<FactId>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        switch (kind_[f]) {
          case RobotAt: d.robot = b_[f]; break;
          case At: d.place[a_[f]] = b_[f]; break;
          case On: d.parent[a_[f]] = b_[f], d.on[a_[f]] = true; break;
          case In: d.parent[a_[f]] = b_[f]; break;
          case Holding: d.held[a_[f]] = true; break;
          case Other: break;
        }
      }
    }
  }
  const Task& t_;
  bool enabled_ = false;
  std::size_t items_ = 0, places_ = 0, arms_ = 0;
  std::vector<std::uint32_t> item_, place_;  // object id -> item / place index
  std::vector<Kind> kind_;
  std::vector<std::uint32_t> a_, b_;         // per fact: the item, and the place or item
  std::vector<std::vector<FactId>> goal_facts_;
  std::vector<std::uint32_t> own_;           // the place of an item's only goal (at x q)
  std::vector<bool> has_onin_;
  std::vector<FactId> carrier_goals_;        // goal facts (on x y) and (in x y)
  std::vector<std::uint32_t> keyed_;         // the carrier of an item's only goal (on/in x z)
  std::vector<bool> keyed_on_;               // that goal is (on x z)
  std::vector<std::uint8_t> away_;           // per carrier: 1 a child to come, 2 one to come on it
  std::vector<std::uint64_t> key_seen_;
  std::uint64_t stamp_ = 0;
  Decoded d_;
  std::vector<bool> must_rest_;
  std::vector<std::size_t> units_;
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
  const std::size_t per_node = sizeof(Node) + init.size() * sizeof(std::uint64_t) + 16 + 48;  // state, its heap block, seen entry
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
    if (nodes.size() * per_node + open.size() * sizeof(Entry) > opt.memory_limit_bytes) return finish(PlanStatus::LimitReached, "memory");
    if ((r.expanded & 63) == 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > opt.time_limit_s)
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

/// @brief Why no plan exists, for people: the goal facts that can never hold (or never together),
/// or that the search exhausted every state reachable from the initial state.
[[nodiscard]] inline std::string unsolvable_reason(const Task& task, const PlanResult& r) {
  if (!task.unreachable_goals.empty()) {
    std::string s;
    for (const auto& g : task.unreachable_goals) {
      if (!s.empty()) s += "; ";
      s += "the goal " + g + (g.find(") and (") != std::string::npos ? " can never hold together" : " can never hold");
    }
    return s;
  }
  if (r.expanded == 0) return "the goal is unreachable even ignoring delete effects";
  return "the search exhausted every reachable state (" + std::to_string(r.stored) + " states)";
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
    const auto paren = norm.find('(');
    if (colon != std::string::npos && paren != std::string::npos && paren > colon) norm = norm.substr(paren);
    const auto it = by_text.find(norm);
    if (it == by_text.end()) {
      ::hifes::detail::fail_parse(source, no, 1, "expected a ground action of the problem, found " + ::hifes::detail::quote(norm));
    }
    out.push_back(it->second);
  }
  return out;
}

}  // namespace hifes::plan
