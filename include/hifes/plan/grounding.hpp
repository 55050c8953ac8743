// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Grounding a PDDL task for the planner (`<hifes/plan/planner.hpp>` has the overview).
///
/// Grounding is canonical (objects, facts and actions in name order), so nothing depends on the
/// order of the input; its work is counted and refused over GroundingLimits. Goal facts that can
/// never hold, or never together, make the task unsolvable before search.
///
/// Symmetry: objects that can be swapped without changing the initial state (static facts
/// included) or the goal are interchangeable. States are hashed by a colour refinement that
/// forgets which of the interchangeable objects is which, and two states are merged only after a
/// check that an explicit permutation maps one onto the other, so the reduction is exact and the
/// plan found is optimal. The search stores concrete states, so the plan needs no mapping back.

#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/input.hpp>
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

/// @brief Index of a ground fact in a Task.
using FactId = std::uint32_t;
/// @brief Index of a ground action in Task::actions.
using ActionId = std::uint32_t;

/// @brief A ground action: its name and arguments, and fact ids (fluents only).
struct GroundAction {
  std::string name;               ///< the action schema's name
  std::vector<std::string> args;  ///< the objects bound to its parameters, in order
  std::vector<FactId> pre;        ///< preconditions
  std::vector<FactId> add;        ///< facts it adds
  std::vector<FactId> del;        ///< facts it deletes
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
  std::size_t max_actions = 500'000;            ///< ground actions (before the reachability pass)
  std::size_t max_facts = 500'000;              ///< distinct fluent facts mentioned
  std::size_t max_bindings = 10'000'000;        ///< partial parameter bindings examined, all actions
  std::size_t max_atoms = 8'000'000;            ///< precondition and effect atoms of all ground actions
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
  std::vector<std::string> objects;                   ///< constants and objects, in name order
  std::vector<std::string> object_type;               ///< the declared type of each object
  std::vector<std::string> fact_predicate;            ///< predicate of each fluent fact
  std::vector<std::vector<std::uint32_t>> fact_args;  ///< object ids of each fluent fact
  std::vector<GroundAction> actions;                  ///< every ground action that can ever apply
  std::vector<FactId> init;                           ///< the facts true at the start
  std::vector<FactId> goal;                           ///< the facts to make true
  bool trivially_unsolvable = false;  ///< shown unsolvable before search (see unreachable_goals)
  /// Why it is trivially unsolvable: goal facts that are static-false or unreachable even ignoring
  /// delete effects, "(in a b)", or two goal facts that can never hold together, "(a) and (b)".
  std::vector<std::string> unreachable_goals;
  std::vector<std::uint32_t> object_class;  ///< interchangeable objects share a class id
  TaskStructure structure =
      TaskStructure::General;  ///< the shape of the task, for the tidying bound (General when not recognised)

  /// @brief The number of ground facts.
  [[nodiscard]] std::size_t fact_count() const noexcept { return fact_predicate.size(); }
  /// @brief Fact @p f as PDDL text, "(on a b)".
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

[[noreturn]] inline void fail_grounding(const pddl::Domain& d, const pddl::Action* a,
                                        const std::string& what) {
  if (a)
    ::hifes::detail::fail_parse(d.source.empty() ? "<domain>" : d.source, a->where.line, a->where.column,
                                what);
  ::hifes::detail::fail_precondition("ground", what);
}

/// A GroundingLimits ceiling reached: a LimitError at the action (or the problem) that reached it.
[[noreturn]] inline void fail_grounding_limit(const pddl::Domain& d, const pddl::Problem& p,
                                              const pddl::Action* a, const std::string& what) {
  if (a)
    ::hifes::detail::fail_limit(d.source.empty() ? "<domain>" : d.source, a->where.line, a->where.column,
                                what);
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

inline void instantiate(const Schema::A& a, const std::vector<std::uint32_t>& binding,
                        std::vector<std::uint32_t>& out) {
  out.clear();
  out.push_back(a.pred);
  for (auto x : a.args) out.push_back(x & object_bit ? x & ~object_bit : binding[x]);
}

/// True when swapping objects x and y maps every fact of @p s touching them into @p s.
inline bool swap_preserves(const FactSet& s,
                           const std::vector<std::vector<const std::vector<std::uint32_t>*>>& touching,
                           std::uint32_t x, std::uint32_t y, std::size_t& budget) {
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
inline std::vector<std::uint32_t> interchangeable(std::size_t n, const std::vector<std::string>& types,
                                                  const std::vector<bool>& constant, const FactSet& init,
                                                  const FactSet& goal, std::size_t budget) {
  std::vector<std::vector<const std::vector<std::uint32_t>*>> touch_init(n), touch_goal(n);
  for (const auto& f : init)
    for (std::size_t i = 1; i < f.size(); ++i)
      if (touch_init[f[i]].empty() || touch_init[f[i]].back() != &f) touch_init[f[i]].push_back(&f);
  for (const auto& f : goal)
    for (std::size_t i = 1; i < f.size(); ++i)
      if (touch_goal[f[i]].empty() || touch_goal[f[i]].back() != &f) touch_goal[f[i]].push_back(&f);
  // Colour refinement (1-dimensional Weisfeiler-Leman) to a fixpoint, at most n rounds.
  std::vector<std::uint64_t> colour(n), next(n);
  for (std::uint32_t o = 0; o < n; ++o)
    colour[o] = constant[o] ? mix(0xc0ffee, o) : std::hash<std::string>{}(types[o]);
  std::size_t classes = 0;
  std::vector<std::uint64_t> sig;
  for (std::size_t round = 0; round < 32; ++round) {  // enough to split what the check would refuse
    for (std::uint32_t o = 0; o < n; ++o) {
      sig.clear();
      for (int g = 0; g < 2; ++g) {
        for (const auto* f : (g ? touch_goal : touch_init)[o]) {
          std::uint64_t h = mix(static_cast<std::uint64_t>(g) + 1, (*f)[0]);
          for (std::size_t i = 1; i < f->size(); ++i)
            h = mix(h, (*f)[i] == o ? 0x5bd1e995u + i : colour[(*f)[i]]);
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
      if (swap_preserves(init, touch_init, rep, o, budget) &&
          swap_preserves(goal, touch_goal, rep, o, budget)) {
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
    const auto it = std::find_if(d.actions.begin(), d.actions.end(),
                                 [&](const pddl::Action& a) { return a.name == t.name; });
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
[[nodiscard]] inline Task ground(const pddl::Domain& domain, const pddl::Problem& problem,
                                 const GroundingLimits& limits = {}) {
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
        ::hifes::detail::fail_parse(
            problem.source.empty() ? "<problem>" : problem.source, at.where.line, at.where.column,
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
        if (it == pos.end() && !index.count(y))
          detail::fail_grounding(domain, a, "expected a parameter or a constant, found '" + y + "'");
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
          detail::fail_grounding_limit(
              domain, problem, a,
              "expected at most " + std::to_string(limits.max_actions) +
                  " ground actions (GroundingLimits::max_actions), found more; refusing to ground");
        atoms += per_action;
        if (atoms > limits.max_atoms)
          detail::fail_grounding_limit(domain, problem, a,
                                       "expected at most " + std::to_string(limits.max_atoms) +
                                           " atoms in the ground actions (GroundingLimits::max_atoms), found "
                                           "more; refusing to ground");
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
        detail::fail_grounding_limit(domain, problem, a,
                                     "expected at most " + std::to_string(limits.max_bindings) +
                                         " parameter bindings to examine (GroundingLimits::max_bindings), "
                                         "found more; refusing to ground");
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
      detail::fail_grounding_limit(domain, problem, nullptr,
                                   "expected at most " + std::to_string(limits.max_facts) +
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
  std::sort(reached_list.begin(), reached_list.end(),
            [&](auto x, auto y) { return *key_of[x] < *key_of[y]; });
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
    binding.assign(
        proto_args.begin() + static_cast<std::ptrdiff_t>(protos[i].second),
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
    const bool adds_new = std::any_of(g.add.begin(), g.add.end(), [&](FactId f) {
      return !std::binary_search(g.pre.begin(), g.pre.end(), f);
    });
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
        return std::binary_search(g.del.begin(), g.del.end(), q) ||
               std::binary_search(g.pre.begin(), g.pre.end(), p);
      });
    };
    std::size_t checks = 0;
    for (std::size_t i = 0; i < t.goal.size() && checks < limits.max_symmetry_checks; ++i) {
      for (std::size_t j = i + 1; j < t.goal.size() && checks < limits.max_symmetry_checks; ++j) {
        const FactId p = t.goal[i], q = t.goal[j];
        checks += adders[p].size() + adders[q].size() + 1;
        const bool both = std::binary_search(t.init.begin(), t.init.end(), p) &&
                          std::binary_search(t.init.begin(), t.init.end(), q);
        if (!both && keeps_out(p, q) && keeps_out(q, p)) {
          t.trivially_unsolvable = true;
          t.unreachable_goals.push_back(t.fact_text(p) + " and " + t.fact_text(q));
        }
      }
    }
  }
  t.object_class =
      detail::interchangeable(no, t.object_type, constant, init_all, goal_all, limits.max_symmetry_checks);
  t.structure = detail::is_tidy_domain(domain) ? TaskStructure::Tidy : TaskStructure::General;
  return t;
}

/// @brief Reads the domain file @p domain_path and the problem file @p problem_path (each within
/// input_limits::pddl) and grounds them: the task `hifes plan` and `hifes validate` work on.
/// @throws InvalidArgument for a file that cannot be read, ParseError at `file:line:column` of a
/// malformed one, LimitError beyond the input or grounding limits.
[[nodiscard]] inline Task read_task(const std::string& domain_path, const std::string& problem_path,
                                    const GroundingLimits& limits = {}) {
  const auto domain = pddl::parse_domain(read_text_file(domain_path, input_limits::pddl), domain_path);
  return ground(domain,
                pddl::parse_problem(read_text_file(problem_path, input_limits::pddl), domain, problem_path),
                limits);
}

}  // namespace hifes::plan
