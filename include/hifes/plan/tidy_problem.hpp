// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The reproduction phase (paper Sec. III-A, V): the tidying domain, the PDDL problem from
/// learned goals and usages plus an initial state, and plans in the paper's form.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/plan/pddl.hpp>
#include <hifes/plan/planner.hpp>
#include <hifes/plan/tidy_domain.hpp>
#include <hifes/track/sequence.hpp>
#include <hifes/version.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace hifes {

/// @brief A state to plan from: where each item rests, what is on or in what, where the robot is.
struct TidyState {
  std::map<std::string, std::string> at;   ///< item -> place
  std::map<std::string, std::string> on;   ///< item -> the item below it
  std::map<std::string, std::string> in;   ///< item -> the item around it
  std::string robot_at;                    ///< a place
  std::map<std::string, std::string> why;  ///< fact text -> where it came from (comments)
};

/// @brief Options of the problem.
struct ReproduceOptions {
  Hands hands = Hands::OneObject;  ///< one object per hand, or two hands
  std::string robot = "aero";      ///< the robot's name in the problem
};

/// @brief The state of the demonstration's first frame: each object at the place containing it
/// (estimated positions, so an object hidden at the start takes its occluder's), the robot at the
/// place holding most objects (the first such place on a tie). An object hidden from the start
/// by another (K6) starts in it when it was first seen at or above the other's centre (taken out
/// of it); otherwise (it was under the other) at its place.
/// @throws InvalidArgument when an object lies in no place.
template <typename Scalar>
[[nodiscard]] TidyState first_frame_state(const ObserveResult& r, const TrackSequence<Scalar>& seq) {
  TidyState s;
  std::map<std::string, int> count;
  for (std::size_t k = 0; k < r.objects.size(); ++k) {
    const Eigen::Vector3d p = r.state.estimate(k, 0);
    const Place<Scalar>* place = nullptr;
    for (const auto& pl : seq.places()) {
      if ((p.array() >= pl.min.template cast<double>().array()).all() &&
          (p.array() <= pl.max.template cast<double>().array()).all()) {
        place = &pl;
        break;
      }
    }
    if (!place) {
      detail::fail_precondition(
          "first_frame_state", "object '" + r.objects[k] + "' is in no place at the first frame (" +
                                   detail::format_number(p.x()) + ", " + detail::format_number(p.y()) + ", " +
                                   detail::format_number(p.z()) + ")");
    }
    char buf[160];
    // Hidden at the start by an object it was later taken out of (K6): in it.
    const std::uint32_t o = r.state.occluder[k][0];
    if (o != no_object && !r.state.rec(k, 0) && r.state.states.pair(k, o).hierarchy.source(0) == Source::K6) {
      std::size_t f = 0;
      while (f < r.state.frame_count() && !r.state.rec(k, f)) ++f;
      if (f < r.state.frame_count() && r.state.position[k][f].z() >= r.state.estimate(o, f).z()) {
        std::snprintf(buf, sizeof buf,
                      "hidden by %s from the start until %.2f s (K6), then seen coming out of it",
                      r.objects[o].c_str(), r.state.states.time(f));
        s.in[r.objects[k]] = r.objects[o];
        s.why["(in " + r.objects[k] + " " + r.objects[o] + ")"] = buf;
        continue;
      }
    }
    s.at[r.objects[k]] = place->name;
    ++count[place->name];
    std::snprintf(buf, sizeof buf, "first frame: at (%.3f, %.3f, %.3f) m, inside %s", p.x(), p.y(), p.z(),
                  place->name.c_str());
    s.why["(at " + r.objects[k] + " " + place->name + ")"] = buf;
  }
  int best = -1;
  for (const auto& pl : seq.places()) {
    if (count[pl.name] > best) best = count[pl.name], s.robot_at = pl.name;
  }
  s.why["(robot-at aero " + s.robot_at + ")"] = "the place with the most objects at the first frame";
  return s;
}

namespace detail {

// The usages of @p r by kind, and for each usage fact the first relation that showed it, as the
// problem's comments say it.
struct LearnedUsages {
  std::map<UsageKind, std::set<std::string>> by_kind;
  std::map<std::string, std::string> why;  // "(as-mat tray)" -> "learned: cup put on tray at 3.2 s"
  explicit LearnedUsages(const ObserveResult& r) {
    for (const auto& u : r.task.usages) {
      const std::string name = r.objects[u.object];
      by_kind[u.kind].insert(name);
      const auto& rel = r.task.relations[u.relation];
      const std::string f = std::string("(") + to_string(u.kind) + " " + name + ")";
      if (!why.count(f)) {
        why[f] = std::string("learned: ") + r.objects[rel.object] +
                 (rel.kind == RelationKind::On ? " put on " : " put into ") + name + " at " +
                 format_rounded(r.state.states.time(rel.start_frame), 2) + " s" +
                 (u.kind == UsageKind::Tray || u.kind == UsageKind::Container
                      ? ", carried together from " + format_rounded(r.state.states.time(u.frame), 2) + " s"
                      : "");
      }
    }
  }
};

// Appends the fact (pred args...) to @p v, with where it came from as its comment.
inline void add_fact(std::vector<pddl::Atom>& v, std::string pred, std::vector<std::string> args,
                     std::string why) {
  v.push_back({std::move(pred), std::move(args), {}, std::move(why)});
}

// The facts of each item in the initial state: clear, liftable (nothing rests on or in it, or it
// was used as a tray or container), its usages, and mat-only / storage-only.
HIFES_INLINE void add_item_facts(LearnedUsages& learned, const std::set<std::string>& items,
                                 const std::set<std::string>& loaded, const std::set<std::string>& filled,
                                 std::vector<pddl::Atom>& init)
#if HIFES_BODIES
{
  auto& usage = learned.by_kind;
  const auto fact = [&init](std::string pred, const std::string& o, std::string why) {
    add_fact(init, std::move(pred), {o}, std::move(why));
  };
  for (const auto& o : items) {
    if (!loaded.count(o)) fact("clear", o, "nothing rests on it");
    const bool lift = (!loaded.count(o) || usage[UsageKind::Tray].count(o)) &&
                      (!filled.count(o) || usage[UsageKind::Container].count(o));
    if (lift) fact("liftable", o, "it can be picked up");
    for (auto kind : {UsageKind::Mat, UsageKind::Storage, UsageKind::Tray, UsageKind::Container}) {
      if (usage[kind].count(o))
        fact(to_string(kind), o, learned.why[std::string("(") + to_string(kind) + " " + o + ")"]);
    }
    if (usage[UsageKind::Mat].count(o) && !usage[UsageKind::Tray].count(o))
      fact("mat-only", o, "as-mat without as-tray");
    if (usage[UsageKind::Storage].count(o) && !usage[UsageKind::Container].count(o))
      fact("storage-only", o, "as-storage without as-container");
  }
}
#else
    ;
#endif

// The `stands` facts of the initial state: an item at a place stands there, and so does an item
// on a mat-only item that stands there (the domain's place-on-mat keeps this; a tray, which can
// be carried with its load, gives its load no place).
HIFES_INLINE void add_stands_facts(LearnedUsages& learned, const TidyState& start,
                                   std::vector<pddl::Atom>& init)
#if HIFES_BODIES
{
  const auto& mats = learned.by_kind[UsageKind::Mat];
  const auto& trays = learned.by_kind[UsageKind::Tray];
  const auto mat_only = [&](const std::string& o) { return mats.count(o) != 0 && trays.count(o) == 0; };
  std::map<std::string, std::string> stands(start.at.begin(), start.at.end());
  // Down each chain of mat-only supports to an item at a place; a cycle (which the planner's
  // invariants refuse) ends after as many steps as there are items.
  for (const auto& [o, below] : start.on) {
    std::string u = below;
    for (std::size_t steps = 0; steps <= start.on.size(); ++steps) {
      if (!mat_only(u)) break;
      if (const auto at = start.at.find(u); at != start.at.end()) {
        stands.emplace(o, at->second);
        break;
      }
      const auto next = start.on.find(u);
      if (next == start.on.end()) break;
      u = next->second;
    }
  }
  for (const auto& [o, pl] : stands)
    add_fact(init, "stands", {o, pl},
             start.at.count(o) ? "it rests there" : "on a stack of mats that rests there");
}
#else
    ;
#endif

// hifes's own symbols, the robot and its arms, never clash with the track's names: "aero"
// becomes "aero-1" when an object or a place is called aero, and so for the arms.
HIFES_INLINE std::pair<std::string, std::vector<std::string>> own_symbols(const std::set<std::string>& items,
                                                                          const std::set<std::string>& places,
                                                                          const ReproduceOptions& opt)
#if HIFES_BODIES
{
  std::set<std::string> taken = items;
  taken.insert(places.begin(), places.end());
  const auto own = [&](const std::string& base) {
    std::string n = base;
    for (int i = 1; taken.count(n); ++i) n = base + "-" + std::to_string(i);
    taken.insert(n);
    return n;
  };
  std::string robot = own(opt.robot);
  std::vector<std::string> arms;
  if (opt.hands == Hands::OneObject)
    arms.push_back(own("arm"));
  else
    arms.push_back(own("left-arm")), arms.push_back(own("right-arm"));
  return {robot, arms};
}
#else
    ;
#endif

}  // namespace detail

/// @brief The PDDL problem: @p learned goals and usages from @p r, planned from @p start.
/// Facts are sorted; each carries a comment saying where it came from.
/// @throws InvalidArgument if @p start names an unknown item or place.
template <typename Scalar>
[[nodiscard]] pddl::Problem tidy_problem(const ObserveResult& r, const TrackSequence<Scalar>& seq,
                                         const TidyState& start, const ReproduceOptions& opt = {}) {
  pddl::Problem p;
  p.name = "hifes-reproduce";
  p.domain = "hifes-tidy";
  p.comment =
      "Written by hifes " + std::string(version_string) + " from a demonstration of " +
      std::to_string(seq.frame_count()) +
      " frames.\nGoals and usages are what Hi-Fes learned; the initial state is given in the comments.";
  const std::set<std::string> items(r.objects.begin(), r.objects.end());
  std::set<std::string> places;
  for (const auto& pl : seq.places()) places.insert(pl.name);
  const auto check_item = [&](const std::string& o) {
    if (!items.count(o))
      detail::fail_precondition("tidy_problem", "unknown item '" + o + "' in the initial state");
  };
  const auto check_place = [&](const std::string& pl) {
    if (!places.count(pl))
      detail::fail_precondition("tidy_problem", "unknown place '" + pl + "' in the initial state");
  };
  const auto [robot, arms] = detail::own_symbols(items, places, opt);
  p.objects.push_back({robot, "robot", {}, {}});
  for (const auto& a : arms) p.objects.push_back({a, "arm", {}, {}});
  for (const auto& pl : places) p.objects.push_back({pl, "place", {}, {}});
  for (const auto& o : items) p.objects.push_back({o, "item", {}, {}});
  const auto fact = detail::add_fact;
  const auto why = [&](const std::string& f, const std::string& dflt) {
    const auto it = start.why.find(f);
    return it == start.why.end() ? dflt : it->second;
  };
  check_place(start.robot_at);
  fact(p.init, "robot-at", {robot, start.robot_at}, why("(robot-at aero " + start.robot_at + ")", "given"));
  for (const auto& a : arms)
    fact(p.init, "free", {a},
         opt.hands == Hands::OneObject ? "Aero holds one object with both hands" : "one object per hand");
  std::set<std::string> loaded;  // something rests on it
  std::set<std::string> filled;  // something is in it
  for (const auto& [o, pl] : start.at) {
    check_item(o), check_place(pl);
    fact(p.init, "at", {o, pl}, why("(at " + o + " " + pl + ")", "given"));
  }
  for (const auto& [o, u] : start.on) {
    check_item(o), check_item(u);
    fact(p.init, "on", {o, u}, why("(on " + o + " " + u + ")", "given"));
    loaded.insert(u);
  }
  for (const auto& [o, u] : start.in) {
    check_item(o), check_item(u);
    fact(p.init, "in", {o, u}, why("(in " + o + " " + u + ")", "given"));
    filled.insert(u);
  }
  detail::LearnedUsages learned(r);  // for both: the usage facts and what stands where
  detail::add_item_facts(learned, items, loaded, filled, p.init);
  detail::add_stands_facts(learned, start, p.init);
  for (const auto& g : r.task.goals) {
    const std::string o = r.objects[g.object];
    if (g.kind == GoalKind::At) {
      fact(p.goal, "at", {o, g.place}, "learned: where it was at the end of the demonstration");
    } else {
      const auto& rel = r.task.relations[*g.relation];
      fact(p.goal, g.kind == GoalKind::On ? "on" : "in", {o, r.objects[*g.other]},
           std::string("learned: ") + (g.kind == GoalKind::On ? "put on" : "put into") + " at " +
               detail::format_rounded(r.state.states.time(rel.start_frame), 2) + " s, held to the end");
    }
  }
  std::sort(p.init.begin(), p.init.end());
  std::sort(p.goal.begin(), p.goal.end());
  return p;
}

/// @brief Why the learned task of @p r cannot be reached by the tidying domain's actions, or
/// nullopt when every goal fact of @p task can be reached, ignoring delete effects (a plan may
/// still not exist then, which the search tells). For each unreachable goal the message names the
/// usage its action needs: `(on o u)` needs `(as-mat u)`, `(in o u)` needs `(as-storage u)`.
[[nodiscard]] HIFES_INLINE std::optional<std::string> why_unplannable(const plan::Task& task,
                                                                      const ObserveResult& r)
#if HIFES_BODIES
{
  if (task.unreachable_goals.empty()) return std::nullopt;
  const auto usages = r.usage_strings();
  const auto has = [&](const std::string& fact) {
    return std::find(usages.begin(), usages.end(), fact) != usages.end();
  };
  std::string msg;
  for (const auto& g : task.unreachable_goals) {
    if (g.find(") and (") != std::string::npos) {  // two goal facts that exclude each other
      msg += (msg.empty() ? "" : "; ") + std::string("the learned goals ") + g + " can never hold together";
      continue;
    }
    std::istringstream words(g.substr(1, g.size() - 2));
    std::string pred, o, u;
    words >> pred >> o >> u;
    msg += msg.empty() ? "" : "; ";
    msg +=
        "the learned goal " + g + " cannot be reached by the tidying domain's actions from the initial state";
    const char* needs = pred == "on" ? "as-mat" : pred == "in" ? "as-storage" : nullptr;
    if (needs != nullptr && !has(std::string("(") + needs + " " + u + ")")) {
      msg += std::string(": it needs (") + needs + " " + u + "), which the demonstration did not show";
    }
  }
  return msg;
}
#else
    ;
#endif

/// @brief A plan step in the paper's form: "(HOLD AERO DISH-GREEN ARM TABLE)".
[[nodiscard]] HIFES_INLINE std::string paper_form(const plan::GroundAction& a)
#if HIFES_BODIES
{
  std::string s = a.text();
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}
#else
    ;
#endif

}  // namespace hifes
