// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The planner's state space and heuristics (`<hifes/plan/planner.hpp>` has the overview).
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

#include <hifes/plan/grounding.hpp>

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

namespace hifes::plan::detail {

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
    for (ActionId a = 0; a < t_.actions.size(); ++a)
      unsat_[a] = static_cast<std::uint32_t>(t_.actions[a].pre.size());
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
            if (std::binary_search(t_.goal.begin(), t_.goal.end(), f))
              --goals_left, result = std::max(result, level);
          }
        }
      }
      ready.clear();
    }
    return result;
  }
  /// The landmark heuristic with uniform cost partitioning (see the file comment).
  double landmarks(const Bits& s) {
    const bool found = find_landmarks(s);
    if (!found) {
      actions_.clear();
      return std::numeric_limits<double>::infinity();
    }
    add_required_again(s);
    const double h = uniform_partition();
    const double disjoint = disjoint_count();
    actions_.clear();
    return std::max(h, disjoint);
  }
  /// Fact landmarks (sets of facts of which one must become true), found by regression from
  /// the goal to depth `max_depth`; each gives the action landmark (in lms_) of its facts'
  /// possible first achievers. False when a needed fact has no achiever (no plan from @p s).
  bool find_landmarks(const Bits& s) {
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
      first_achievers(s, facts, l);
      if (l.empty()) return false;  // a needed fact has no achiever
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
    return true;
  }
  /// The achievers of a fact of @p facts that can come first from @p s, sorted, into @p l: not
  /// those that need a fact false in s that only actions needing a fact of F can add (so F
  /// would already be true).
  void first_achievers(const Bits& s, const std::vector<FactId>& facts, std::vector<ActionId>& l) const {
    const auto in_facts = [&](FactId f) { return std::binary_search(facts.begin(), facts.end(), f); };
    for (FactId f : facts) {
      for (ActionId a : achievers_[f]) {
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
  }
  /// Required again: a goal fact true in @p s that every action of some landmark deletes will
  /// be false at some point, so it must be achieved again afterwards.
  void add_required_again(const Bits& s) {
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
  }
  /// Uniform cost partitioning: each action's cost split equally among the landmarks that
  /// contain it, each landmark counting its cheapest share.
  double uniform_partition() {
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
    return h;
  }
  /// Pairwise-disjoint landmarks each need an action of their own: pick them greedily, smallest
  /// first. Uniform partitioning loses much where a large landmark overlaps small ones.
  double disjoint_count() {
    std::vector<const std::vector<ActionId>*> order = lms_;
    std::stable_sort(order.begin(), order.end(),
                     [](const auto* x, const auto* y) { return x->size() < y->size(); });
    double disjoint = 0.0;
    for (const auto* l : order) {
      if (std::any_of(l->begin(), l->end(), [&](ActionId a) { return count_[a] != 0; })) continue;
      for (ActionId a : *l) count_[a] = 1;
      disjoint += 1.0;
    }
    for (const auto* l : order)
      for (ActionId a : *l) count_[a] = 0;
    return disjoint;
  }
  // --- symmetry ---------------------------------------------------------------------------
  [[nodiscard]] bool symmetric() const noexcept { return symmetric_; }
  /// Colours of all objects after refinement in state s (objects alone in their class keep a
  /// colour of their own).
  std::vector<std::uint64_t> colours(const Bits& s) const {
    const std::size_t no = t_.objects.size();
    std::vector<std::uint64_t> c(no), n(no);
    for (std::uint32_t o = 0; o < no; ++o)
      c[o] = mix(t_.object_class[o] == o && !in_class(o) ? 1000003u + o : 7u, t_.object_class[o]);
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
          for (std::size_t i = 0; i < args.size(); ++i)
            h = mix(h, args[i] == o ? 0x5bd1e995u + i : c[args[i]]);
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
/// it (every such action needs (at y p)), or, when y is mat-only, stand at one (place-on-mat needs
/// (stands y p): at p, or on a mat-only item that stands there); if y does not now, it needs a
/// release first, and, when its own goal is on or in another item, one more pick-up and release
/// after that, unless y is mat-only and its goal is on a mat-only item (released there, it stands).
/// These are actions moving that item, so they add up over items.
///
/// Trips: units must arrive at a place q. A unit is an item whose only goal is (at x q), or the
/// set of items whose only goal is on or in the same item z whose only goal, (at z q), holds, when the item
/// (or one of the set) is not at q and not on or in anything (it rests at another place, or is held). A unit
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
      if (ty == "item")
        item_[o] = static_cast<std::uint32_t>(items_++);
      else if (ty == "place")
        place_[o] = static_cast<std::uint32_t>(places_++);
      else if (ty == "arm")
        ++arms_;
      else if (ty == "robot")
        ++robots;
    }
    if (robots != 1 || arms_ == 0) return;
    kind_.assign(t.fact_count(), Other), a_.assign(t.fact_count(), none), b_.assign(t.fact_count(), none);
    for (FactId f = 0; f < t.fact_count(); ++f) {
      const auto& p = t.fact_predicate[f];
      const auto& x = t.fact_args[f];
      if (p == "robot-at")
        kind_[f] = RobotAt, b_[f] = place_[x[1]];
      else if (p == "at")
        kind_[f] = At, a_[f] = item_[x[0]], b_[f] = place_[x[1]];
      else if (p == "on")
        kind_[f] = On, a_[f] = item_[x[0]], b_[f] = item_[x[1]];
      else if (p == "in")
        kind_[f] = In, a_[f] = item_[x[0]], b_[f] = item_[x[1]];
      else if (p == "holding")
        kind_[f] = Holding, a_[f] = item_[x[1]];
      else if (p == "stands")
        kind_[f] = Stands, a_[f] = item_[x[0]];
    }
    // The mat-only items: putting something on one needs it to stand at a place (place-on-mat),
    // not to rest there directly. mat-only is static, so not among the task's facts: the items
    // some place-on-mat puts something on.
    mat_only_.assign(items_, false);
    std::map<std::string, std::uint32_t> id;
    for (std::uint32_t o = 0; o < no; ++o) id.emplace(t.objects[o], o);
    for (const auto& a : t.actions) {
      if (a.name != "place-on-mat" || a.args.size() != 5) continue;
      const auto it = id.find(a.args[3]);
      if (it != id.end() && item_[it->second] != none) mat_only_[item_[it->second]] = true;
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
      if (kind_[g] == On || kind_[g] == In)
        ++other_goals[a_[g]], has_onin_[a_[g]] = true, carrier_goals_.push_back(g);
    }
    // An item to go on a mat-only item may be released there and stand at once: no release
    // elsewhere first (a stack of mats is built from the bottom up).
    onto_mat_.assign(items_, false);
    for (FactId g : t.goal)
      if (kind_[g] == On && mat_only_[a_[g]] && mat_only_[b_[g]]) onto_mat_[a_[g]] = true;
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
      if (!test(s, g) && d.place[b_[g]] == none && !(mat_only_[b_[g]] && d.stands[b_[g]]))
        must_rest_[b_[g]] = true;
    int need = 0;
    for (std::uint32_t x = 0; x < items_; ++x) {
      const int pick = d.held[x] ? 0 : 1;
      if (must_rest_[x]) {
        need += pick + 1 + (has_onin_[x] && !onto_mat_[x] ? 2 : 0);
      } else if (std::any_of(goal_facts_[x].begin(), goal_facts_[x].end(),
                             [&](FactId g) { return !test(s, g); })) {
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
      if ((d.held[x] ? d.robot : d.place[x]) != own_[z])
        away_[z] = static_cast<std::uint8_t>(away_[z] | (keyed_on_[x] ? 3 : 1));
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
        if (!d.on[x] || own_[y] != q || d.parent[y] != none || !(away_[y] & 2) || key_seen_[y] == stamp_)
          continue;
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
  enum Kind : std::uint8_t { Other, RobotAt, At, On, In, Holding, Stands };
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  struct Decoded {
    std::uint32_t robot = none;
    std::vector<std::uint32_t> place, parent;
    std::vector<bool> held, on;  // on: the parent is below (on), not around (in)
    std::vector<bool> stands;    // (stands x p) for some place p
  };
  static bool test(const std::vector<std::uint64_t>& b, FactId f) { return (b[f >> 6] >> (f & 63)) & 1u; }
  [[nodiscard]] std::vector<std::uint64_t> make_bits(const std::vector<FactId>& facts) const {
    std::vector<std::uint64_t> b((t_.fact_count() + 63) / 64, 0);
    for (FactId f : facts) b[f >> 6] |= std::uint64_t{1} << (f & 63);
    return b;
  }
  void decode(const std::vector<std::uint64_t>& s, Decoded& d) const {
    d.robot = none;
    d.place.assign(items_, none), d.parent.assign(items_, none), d.held.assign(items_, false),
        d.on.assign(items_, false), d.stands.assign(items_, false);
    for (std::size_t w = 0; w < s.size(); ++w) {
      for (std::uint64_t bits = s[w]; bits != 0; bits &= bits - 1) {
        const auto f = static_cast<FactId>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
        switch (kind_[f]) {
          case RobotAt: d.robot = b_[f]; break;
          case At: d.place[a_[f]] = b_[f]; break;
          case On: d.parent[a_[f]] = b_[f], d.on[a_[f]] = true; break;
          case In: d.parent[a_[f]] = b_[f]; break;
          case Holding: d.held[a_[f]] = true; break;
          case Stands: d.stands[a_[f]] = true; break;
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
  std::vector<std::uint32_t> a_, b_;  // per fact: the item, and the place or item
  std::vector<std::vector<FactId>> goal_facts_;
  std::vector<std::uint32_t> own_;  // the place of an item's only goal (at x q)
  std::vector<bool> has_onin_;
  std::vector<bool> mat_only_, onto_mat_;  // per item: static mat-only; its goal is on a mat-only item
  std::vector<FactId> carrier_goals_;      // goal facts (on x y) and (in x y)
  std::vector<std::uint32_t> keyed_;       // the carrier of an item's only goal (on/in x z)
  std::vector<bool> keyed_on_;             // that goal is (on x z)
  std::vector<std::uint8_t> away_;         // per carrier: 1 a child to come, 2 one to come on it
  std::vector<std::uint64_t> key_seen_;
  std::uint64_t stamp_ = 0;
  Decoded d_;
  std::vector<bool> must_rest_;
  std::vector<std::size_t> units_;
};

}  // namespace hifes::plan::detail
