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

#include <hifes/detail/extern_template.hpp>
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

HIFES_INLINE std::uint64_t mix(std::uint64_t h, std::uint64_t v)
#if HIFES_BODIES
{
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h *= 0xbf58476d1ce4e5b9ULL;
  return h ^ (h >> 31);
}
#else
    ;
#endif

/// Colour refinement's step: @p seed folded with the sorted signature @p sig (sorted in place).
HIFES_INLINE std::uint64_t fold_sorted(std::uint64_t seed, std::vector<std::uint64_t>& sig)
#if HIFES_BODIES
{
  std::sort(sig.begin(), sig.end());
  for (auto x : sig) seed = mix(seed, x);
  return seed;
}
#else
    ;
#endif

/// The number of distinct colours.
HIFES_INLINE std::size_t distinct_colours(std::vector<std::uint64_t> c)
#if HIFES_BODIES
{
  std::sort(c.begin(), c.end());
  return static_cast<std::size_t>(std::unique(c.begin(), c.end()) - c.begin());
}
#else
    ;
#endif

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

HIFES_INLINE void instantiate(const Schema::A& a, const std::vector<std::uint32_t>& binding,
                              std::vector<std::uint32_t>& out)
#if HIFES_BODIES
{
  out.clear();
  out.push_back(a.pred);
  for (auto x : a.args) out.push_back(x & object_bit ? x & ~object_bit : binding[x]);
}
#else
    ;
#endif

/// True when swapping objects x and y maps every fact of @p s touching them into @p s.
HIFES_INLINE bool swap_preserves(const FactSet& s,
                                 const std::vector<std::vector<const std::vector<std::uint32_t>*>>& touching,
                                 std::uint32_t x, std::uint32_t y, std::size_t& budget)
#if HIFES_BODIES
{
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
#else
    ;
#endif

/// Interchangeable objects: colour refinement over the init and goal facts (at most 32 rounds)
/// proposes classes, and
/// a transposition is kept only when it maps the init and the goal onto themselves (checked on the
/// facts touching the two objects). Transpositions that hold compose, so each object is checked
/// against one representative of each group found so far in its colour. Constants are never merged.
HIFES_INLINE std::vector<std::uint32_t> interchangeable(std::size_t n, const std::vector<std::string>& types,
                                                        const std::vector<bool>& constant,
                                                        const FactSet& init, const FactSet& goal,
                                                        std::size_t budget)
#if HIFES_BODIES
{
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
#else
    ;
#endif

/// True when @p d has exactly the actions of hifes's tidying domain (names, parameter types,
/// preconditions and effects up to the names of the variables).
HIFES_INLINE bool is_tidy_domain(const pddl::Domain& d)
#if HIFES_BODIES
{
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
#else
    ;
#endif

#if HIFES_BODIES
/// The work of ground(), one phase a function, in the order ground() calls them. Objects,
/// predicates, facts and schemas are numbered first; then bindings are enumerated, the fluent
/// facts they mention interned, relaxed reachability decides which actions are live, and the
/// reached facts, the actions, the goal and its mutexes are built in canonical order.
class Grounder {
 public:
  Grounder(const pddl::Domain& domain, const pddl::Problem& problem, const GroundingLimits& limits)
      : domain_(domain), problem_(problem), limits_(limits) {}

  Task run() {
    const bool tidy = is_tidy_domain(domain_);
    if (tidy) check_stands();
    number_objects();
    number_predicates();
    ground_facts();
    number_schemas();
    for (std::uint32_t si = 0; si < schemas_.size(); ++si) enumerate(si);
    reach();
    number_reached_facts();
    build_actions();
    build_goal();
    goal_mutexes();
    t_.object_class = interchangeable(t_.objects.size(), t_.object_type, constant_, init_all_, goal_all_,
                                      limits_.max_symmetry_checks);
    t_.structure = tidy ? TaskStructure::Tidy : TaskStructure::General;
    return std::move(t_);
  }

 private:
  using Key = std::vector<std::uint32_t>;
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  // Objects in name order (constants first when names tie, which the reader does not allow).
  void number_objects() {
    std::vector<std::pair<std::string, std::pair<std::string, bool>>> objs;
    for (const auto& c : domain_.constants) objs.push_back({c.name, {c.type, true}});
    for (const auto& o : problem_.objects) objs.push_back({o.name, {o.type, false}});
    std::sort(objs.begin(), objs.end());
    for (const auto& [name, tc] : objs) {
      index_.emplace(name, static_cast<std::uint32_t>(t_.objects.size()));
      t_.objects.push_back(name), t_.object_type.push_back(tc.first), constant_.push_back(tc.second);
    }
  }

  // Predicates in name order; fluent = in some effect.
  void number_predicates() {
    std::set<std::string> fluent_names;
    for (const auto& a : domain_.actions) {
      for (const auto& x : a.add) fluent_names.insert(x.predicate);
      for (const auto& x : a.del) fluent_names.insert(x.predicate);
    }
    for (const auto& p : domain_.predicates) preds_.push_back(p.name);
    for (const auto& at : problem_.init) preds_.push_back(at.predicate);
    for (const auto& at : problem_.goal) preds_.push_back(at.predicate);
    std::sort(preds_.begin(), preds_.end());
    preds_.erase(std::unique(preds_.begin(), preds_.end()), preds_.end());
    fluent_.resize(preds_.size());
    for (std::size_t i = 0; i < preds_.size(); ++i) fluent_[i] = fluent_names.count(preds_[i]) > 0;
  }

  std::uint32_t pred_rank(const std::string& p) const {
    return static_cast<std::uint32_t>(std::lower_bound(preds_.begin(), preds_.end(), p) - preds_.begin());
  }

  // On the tidying domain every (at o p) of the initial state comes with (stands o p), as every
  // action that sets the one sets the other: without it, o could not be stacked on (a problem
  // written for the domain before `stands` was added would plan longer, silently).
  void check_stands() const {
    std::set<std::vector<std::string>> stands;
    for (const auto& at : problem_.init)
      if (at.predicate == "stands") stands.insert(at.args);
    for (const auto& at : problem_.init) {
      if (at.predicate != "at" || stands.count(at.args)) continue;
      const std::string fact =
          "(at " + (at.args.empty() ? "" : at.args[0]) + (at.args.size() > 1 ? " " + at.args[1] : "") + ")";
      ::hifes::detail::fail_parse(problem_.source.empty() ? "<problem>" : problem_.source, at.where.line,
                                  at.where.column,
                                  "expected (stands o p) beside each (at o p) of the initial state of a "
                                  "hifes-tidy problem, found " +
                                      fact + " alone");
    }
  }

  Key ground_atom(const pddl::Atom& at) const {
    Key k{pred_rank(at.predicate)};
    for (const auto& x : at.args) {
      const auto it = index_.find(x);
      if (it == index_.end()) {  // the reader checks this; a Problem built in code may not
        ::hifes::detail::fail_parse(
            problem_.source.empty() ? "<problem>" : problem_.source, at.where.line, at.where.column,
            "expected a declared object, found '" + x + "' in (" + at.predicate + " ...)");
      }
      k.push_back(it->second);
    }
    return k;
  }

  void ground_facts() {
    for (const auto& at : problem_.init) {
      auto k = ground_atom(at);
      init_all_.insert(k);
      (fluent_[k[0]] ? init_fluent_ : static_true_).insert(std::move(k));
    }
    for (const auto& at : problem_.goal) goal_all_.insert(ground_atom(at));
  }

  // Schemas in name order, their atoms numbered: a parameter by its position, a constant by its
  // object with object_bit; static preconditions by the level of the last parameter they need.
  void number_schemas() {
    std::vector<const pddl::Action*> order;
    for (const auto& a : domain_.actions) order.push_back(&a);
    std::sort(order.begin(), order.end(), [](const auto* x, const auto* y) { return x->name < y->name; });
    for (const auto* a : order) {
      Schema s;
      s.action = a;
      std::map<std::string, std::uint32_t> pos;
      for (std::size_t i = 0; i < a->params.size(); ++i)
        pos[a->params[i].name] = static_cast<std::uint32_t>(i);
      const auto number = [&](const pddl::Atom& at) {
        Schema::A x{pred_rank(at.predicate), {}};
        for (const auto& y : at.args) {
          const auto it = pos.find(y);
          if (it == pos.end() && !index_.count(y))
            fail_grounding(domain_, a, "expected a parameter or a constant, found '" + y + "'");
          x.args.push_back(it != pos.end() ? it->second : index_.at(y) | object_bit);
        }
        return x;
      };
      s.static_at.resize(a->params.size() + 1);
      for (const auto& pre : a->precondition) {
        auto x = number(pre);
        if (fluent_[x.pred]) {
          s.fluent_pre.push_back(std::move(x));
          continue;
        }
        std::size_t last = 0;
        for (auto y : x.args)
          if (!(y & object_bit)) last = std::max<std::size_t>(last, y + 1);
        s.static_at[last].push_back(std::move(x));
      }
      for (const auto& e : a->add) s.add.push_back(number(e));
      for (const auto& e : a->del) s.del.push_back(number(e));
      schemas_.push_back(std::move(s));
    }
  }

  // The bindings of schema @p si whose static preconditions hold, depth first with an explicit
  // stack, appended to protos_ as (schema, first argument's offset in proto_args_). Counts the
  // bindings examined, the ground actions and their atoms against the limits as it goes.
  void enumerate(std::uint32_t si) {
    const auto& s = schemas_[si];
    const auto* a = s.action;
    const std::size_t np = a->params.size();
    std::vector<std::vector<std::uint32_t>> cand(np);
    for (std::size_t i = 0; i < np; ++i)
      for (std::uint32_t o = 0; o < t_.objects.size(); ++o)
        if (domain_.is_a(t_.object_type[o], a->params[i].type)) cand[i].push_back(o);
    const std::size_t per_action = s.fluent_pre.size() + s.add.size() + s.del.size() + np;
    std::vector<std::uint32_t> binding(np);
    const auto ok_at = [&](std::size_t level) {
      for (const auto& pre : s.static_at[level]) {
        instantiate(pre, binding, buf_);
        if (!static_true_.count(buf_)) return false;
      }
      return true;
    };
    if (!ok_at(0)) return;
    std::vector<std::size_t> next(np + 1, 0);  // next candidate to try at each level
    std::size_t level = 0;
    while (true) {
      if (level == np) {
        admit(a, per_action);
        protos_.emplace_back(si, proto_args_.size());
        proto_args_.insert(proto_args_.end(), binding.begin(), binding.end());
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
      if (++work_ > limits_.max_bindings)
        fail_grounding_limit(domain_, problem_, a,
                             "expected at most " + std::to_string(limits_.max_bindings) +
                                 " parameter bindings to examine (GroundingLimits::max_bindings), "
                                 "found more; refusing to ground");
      binding[level] = cand[level][next[level]++];
      if (ok_at(level + 1)) ++level;
    }
  }

  // One more ground action of @p a with @p per_action atoms, within the limits.
  void admit(const pddl::Action* a, std::size_t per_action) {
    if (protos_.size() >= limits_.max_actions)
      fail_grounding_limit(
          domain_, problem_, a,
          "expected at most " + std::to_string(limits_.max_actions) +
              " ground actions (GroundingLimits::max_actions), found more; refusing to ground");
    atoms_ += per_action;
    if (atoms_ > limits_.max_atoms)
      fail_grounding_limit(domain_, problem_, a,
                           "expected at most " + std::to_string(limits_.max_atoms) +
                               " atoms in the ground actions (GroundingLimits::max_atoms), found "
                               "more; refusing to ground");
  }

  std::uint32_t intern(const Key& k) {
    const auto it = mentioned_.find(k);
    if (it != mentioned_.end()) return it->second;
    if (mentioned_.size() >= limits_.max_facts)
      fail_grounding_limit(domain_, problem_, nullptr,
                           "expected at most " + std::to_string(limits_.max_facts) +
                               " facts (GroundingLimits::max_facts), found more; refusing to ground");
    const auto id = static_cast<std::uint32_t>(mentioned_.size());
    key_of_.push_back(&mentioned_.emplace(k, id).first->first);
    return id;
  }
  std::uint32_t lookup(const Key& k) const {
    const auto it = mentioned_.find(k);
    return it == mentioned_.end() ? none : it->second;
  }
  // The arguments of proto @p i.
  void binding_of(std::uint32_t i, std::vector<std::uint32_t>& binding) const {
    const auto& [si, off] = protos_[i];
    binding.assign(
        proto_args_.begin() + static_cast<std::ptrdiff_t>(off),
        proto_args_.begin() + static_cast<std::ptrdiff_t>(off + schemas_[si].action->params.size()));
  }

  // Fluent facts mentioned by the protos (and the init), then relaxed reachability by counters.
  void reach() {
    for (const auto& k : init_fluent_) intern(k);
    pre_off_ = {0};
    add_off_ = {0};
    std::vector<std::uint32_t> binding;
    for (std::uint32_t i = 0; i < protos_.size(); ++i) {
      const auto& s = schemas_[protos_[i].first];
      binding_of(i, binding);
      for (const auto& x : s.fluent_pre) instantiate(x, binding, buf_), pre_ids_.push_back(intern(buf_));
      for (const auto& x : s.add) instantiate(x, binding, buf_), add_ids_.push_back(intern(buf_));
      pre_off_.push_back(static_cast<std::uint32_t>(pre_ids_.size()));
      add_off_.push_back(static_cast<std::uint32_t>(add_ids_.size()));
    }
    const std::size_t nf = mentioned_.size();
    std::vector<std::uint32_t> unsat(protos_.size());
    std::vector<std::vector<std::uint32_t>> users(nf);
    reached_.assign(nf, false), live_.assign(protos_.size(), false);
    std::vector<std::uint32_t> queue;
    for (const auto& k : init_fluent_) reached_[lookup(k)] = true, queue.push_back(lookup(k));
    std::vector<std::uint32_t> ready;
    for (std::uint32_t i = 0; i < protos_.size(); ++i) {
      std::vector<std::uint32_t> pre(pre_ids_.begin() + pre_off_[i], pre_ids_.begin() + pre_off_[i + 1]);
      std::sort(pre.begin(), pre.end());
      pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
      unsat[i] = static_cast<std::uint32_t>(pre.size());
      for (auto f : pre) users[f].push_back(i);
      if (pre.empty()) ready.push_back(i);
    }
    const auto fire = [&](std::uint32_t i) {
      live_[i] = true;
      for (auto j = add_off_[i]; j < add_off_[i + 1]; ++j)
        if (!reached_[add_ids_[j]]) reached_[add_ids_[j]] = true, queue.push_back(add_ids_[j]);
    };
    for (auto i : ready) fire(i);
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (auto i : users[queue[q]])
        if (--unsat[i] == 0) fire(i);
  }

  // Reached facts get canonical ids: sorted by (predicate, arguments).
  void number_reached_facts() {
    std::vector<std::uint32_t> reached_list;
    for (std::uint32_t f = 0; f < mentioned_.size(); ++f)
      if (reached_[f]) reached_list.push_back(f);
    std::sort(reached_list.begin(), reached_list.end(),
              [&](auto x, auto y) { return *key_of_[x] < *key_of_[y]; });
    canon_.assign(mentioned_.size(), none);
    for (std::size_t i = 0; i < reached_list.size(); ++i) {
      const auto& k = *key_of_[reached_list[i]];
      canon_[reached_list[i]] = static_cast<FactId>(i);
      t_.fact_predicate.push_back(preds_[k[0]]);
      t_.fact_args.emplace_back(k.begin() + 1, k.end());
    }
  }

  static void uniq(std::vector<FactId>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }

  // The live protos as ground actions in canonical facts; adds win over deletes of the same fact
  // (PDDL), and an action that changes nothing is dropped. Then the initial state.
  void build_actions() {
    std::vector<std::uint32_t> binding;
    for (std::uint32_t i = 0; i < protos_.size(); ++i) {
      if (!live_[i]) continue;
      const auto& s = schemas_[protos_[i].first];
      GroundAction g;
      g.name = s.action->name;
      binding_of(i, binding);
      for (auto o : binding) g.args.push_back(t_.objects[o]);
      for (auto j = pre_off_[i]; j < pre_off_[i + 1]; ++j) g.pre.push_back(canon_[pre_ids_[j]]);
      for (auto j = add_off_[i]; j < add_off_[i + 1]; ++j) g.add.push_back(canon_[add_ids_[j]]);
      for (const auto& x : s.del) {
        instantiate(x, binding, buf_);
        const auto f = lookup(buf_);
        if (f != none && canon_[f] != none) g.del.push_back(canon_[f]);
      }
      uniq(g.pre), uniq(g.add), uniq(g.del);
      std::vector<FactId> del;
      std::set_difference(g.del.begin(), g.del.end(), g.add.begin(), g.add.end(), std::back_inserter(del));
      g.del = std::move(del);
      const bool adds_new = std::any_of(g.add.begin(), g.add.end(), [&](FactId f) {
        return !std::binary_search(g.pre.begin(), g.pre.end(), f);
      });
      if (!adds_new && g.del.empty()) continue;  // changes nothing
      t_.actions.push_back(std::move(g));
    }
    for (const auto& k : init_fluent_) t_.init.push_back(canon_[lookup(k)]);
    uniq(t_.init);
  }

  // The goal, in canonical order; facts no action can reach make the task trivially unsolvable.
  void build_goal() {
    std::vector<Key> goal_keys(goal_all_.begin(), goal_all_.end());
    std::sort(goal_keys.begin(), goal_keys.end());
    const auto text = [&](const Key& k) {
      std::string s = "(" + preds_[k[0]];
      for (std::size_t i = 1; i < k.size(); ++i) s += " " + t_.objects[k[i]];
      return s + ")";
    };
    for (const auto& k : goal_keys) {
      const bool ok =
          fluent_[k[0]] ? lookup(k) != none && canon_[lookup(k)] != none : static_true_.count(k) > 0;
      if (!ok) {
        t_.trivially_unsolvable = true;
        t_.unreachable_goals.push_back(text(k));
      } else if (fluent_[k[0]]) {
        t_.goal.push_back(canon_[lookup(k)]);
      }
    }
    uniq(t_.goal);
  }

  // Two goal facts that no state reachable from the init has together (an inductive mutex: not
  // both in the init, and every action that adds one deletes the other or needs the one it adds).
  void goal_mutexes() {
    if (t_.trivially_unsolvable || t_.goal.size() > 2000) return;
    std::vector<std::vector<ActionId>> adders(t_.fact_count());
    for (ActionId a = 0; a < t_.actions.size(); ++a)
      for (FactId f : t_.actions[a].add)
        if (std::binary_search(t_.goal.begin(), t_.goal.end(), f)) adders[f].push_back(a);
    const auto keeps_out = [&](FactId p, FactId q) {  // every adder of p leaves q false
      return std::all_of(adders[p].begin(), adders[p].end(), [&](ActionId a) {
        const auto& g = t_.actions[a];
        if (std::binary_search(g.add.begin(), g.add.end(), q)) return false;
        return std::binary_search(g.del.begin(), g.del.end(), q) ||
               std::binary_search(g.pre.begin(), g.pre.end(), p);
      });
    };
    std::size_t checks = 0;
    for (std::size_t i = 0; i < t_.goal.size() && checks < limits_.max_symmetry_checks; ++i) {
      for (std::size_t j = i + 1; j < t_.goal.size() && checks < limits_.max_symmetry_checks; ++j) {
        const FactId p = t_.goal[i], q = t_.goal[j];
        checks += adders[p].size() + adders[q].size() + 1;
        const bool both = std::binary_search(t_.init.begin(), t_.init.end(), p) &&
                          std::binary_search(t_.init.begin(), t_.init.end(), q);
        if (!both && keeps_out(p, q) && keeps_out(q, p)) {
          t_.trivially_unsolvable = true;
          t_.unreachable_goals.push_back(t_.fact_text(p) + " and " + t_.fact_text(q));
        }
      }
    }
  }

  const pddl::Domain& domain_;
  const pddl::Problem& problem_;
  const GroundingLimits& limits_;
  Task t_;
  std::map<std::string, std::uint32_t> index_;  // object name -> id
  std::vector<bool> constant_;                  // per object: a domain constant
  std::vector<std::string> preds_;              // predicate names, sorted
  std::vector<bool> fluent_;                    // per predicate: in some effect
  FactSet static_true_, init_fluent_, init_all_, goal_all_;
  std::vector<Schema> schemas_;
  std::vector<std::pair<std::uint32_t, std::size_t>> protos_;  // (schema, offset in proto_args_)
  std::vector<std::uint32_t> proto_args_;
  std::size_t work_ = 0, atoms_ = 0;  // bindings examined, atoms of the ground actions
  std::vector<std::uint32_t> buf_;
  std::unordered_map<Key, std::uint32_t, IdsHash> mentioned_;  // fluent fact -> interned id
  std::vector<const Key*> key_of_;
  std::vector<std::uint32_t> pre_off_, pre_ids_, add_off_, add_ids_;  // per proto, interned ids
  std::vector<bool> reached_, live_;
  std::vector<FactId> canon_;  // interned id -> canonical fact id (none: not reached)
};
#endif

}  // namespace detail

/// @brief Grounds @p problem of @p domain: binds parameters by type, checks static preconditions,
/// keeps the actions reachable in the delete relaxation, and drops actions that change nothing.
///
/// Work is bounded before memory is spent: bindings are enumerated depth first without recursion,
/// each binding examined counts against GroundingLimits::max_bindings, and the ground actions and
/// their atoms are counted before they are built. The result is canonical (see Task).
/// @throws ParseError at the action's `file:line:column` when it exceeds @p limits.
[[nodiscard]] HIFES_INLINE Task ground(const pddl::Domain& domain, const pddl::Problem& problem,
                                       const GroundingLimits& limits = {})
#if HIFES_BODIES
{
  return detail::Grounder(domain, problem, limits).run();
}
#else
    ;
#endif

/// @brief Reads the domain file @p domain_path and the problem file @p problem_path (each within
/// input_limits::pddl) and grounds them: the task `hifes plan` and `hifes validate` work on.
/// @throws InvalidArgument for a file that cannot be read, ParseError at `file:line:column` of a
/// malformed one, LimitError beyond the input or grounding limits.
[[nodiscard]] HIFES_INLINE Task read_task(const std::string& domain_path, const std::string& problem_path,
                                          const GroundingLimits& limits = {})
#if HIFES_BODIES
{
  const auto domain = pddl::parse_domain(read_text_file(domain_path, input_limits::pddl), domain_path);
  return ground(domain,
                pddl::parse_problem(read_text_file(problem_path, input_limits::pddl), domain, problem_path),
                limits);
}
#else
    ;
#endif

}  // namespace hifes::plan
