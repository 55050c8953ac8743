// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Tidying problems of any size for the planner's tests and benchmarks.
#include <hifes/plan/tidy_domain.hpp>

#include <algorithm>
#include <string>

namespace test {

enum class Family { Independent, Stacked, Container, Pairs };

inline const char* family_name(Family f) {
  return f == Family::Independent ? "independent"
         : f == Family::Stacked   ? "stacked"
         : f == Family::Container ? "container"
                                  : "pairs";
}

inline constexpr Family all_families[] = {Family::Independent, Family::Stacked, Family::Container,
                                          Family::Pairs};

/// n objects on the table, robot at the table, goal on the shelf:
/// - Independent: n dishes, no usage learned, each to the shelf;
/// - Stacked: n dishes, all learned trays (as-mat, as-tray), one stack d1 <- d2 <- ... on the shelf;
/// - Container: a learned container (as-storage, as-container) and n-1 toys, all toys in it, it on the shelf;
/// - Pairs: n/2 learned trays, each with a dish of its own to put on it, every tray then on the shelf.
/// Objects are declared dish-1, dish-2, ... (numeric order); string_order declares them sorted as
/// strings (dish-1, dish-10, dish-11, ..., dish-2), as hifes's emitter writes them.
inline hifes::pddl::Problem tidy_family(Family f, int n, hifes::Hands hands = hifes::Hands::OneObject,
                                        bool string_order = false) {
  using hifes::pddl::Atom;
  hifes::pddl::Problem p;
  p.name = std::string(family_name(f)) + "-" + std::to_string(n);
  p.domain = "hifes-tidy";
  p.objects = {{"aero", "robot", {}, {}}, {"table", "place", {}, {}}, {"shelf", "place", {}, {}}};
  if (hands == hifes::Hands::OneObject)
    p.objects.push_back({"arm", "arm", {}, {}});
  else
    p.objects.push_back({"left-arm", "arm", {}, {}}), p.objects.push_back({"right-arm", "arm", {}, {}});
  p.init.push_back({"robot-at", {"aero", "table"}, {}, ""});
  for (const auto& o : p.objects)
    if (o.type == "arm") p.init.push_back({"free", {o.name}, {}, ""});
  const auto item = [&](const std::string& name) {
    p.objects.push_back({name, "item", {}, {}});
    p.init.push_back({"at", {name, "table"}, {}, ""});
    p.init.push_back({"stands", {name, "table"}, {}, ""});
    p.init.push_back({"clear", {name}, {}, ""});
    p.init.push_back({"liftable", {name}, {}, ""});
  };
  if (f == Family::Pairs) {
    for (int i = 1; i <= n / 2; ++i) {
      const std::string tray = "tray-" + std::to_string(i), dish = "dish-" + std::to_string(i);
      item(tray), item(dish);
      p.init.push_back({"as-mat", {tray}, {}, ""});
      p.init.push_back({"as-tray", {tray}, {}, ""});
      p.goal.push_back({"on", {dish, tray}, {}, ""});
      p.goal.push_back({"at", {tray, "shelf"}, {}, ""});
    }
  } else if (f == Family::Container) {
    item("box");
    p.init.push_back({"as-storage", {"box"}, {}, ""});
    p.init.push_back({"as-container", {"box"}, {}, ""});
    p.goal.push_back({"at", {"box", "shelf"}, {}, ""});
    for (int i = 1; i < n; ++i) {
      const std::string t = "toy-" + std::to_string(i);
      item(t);
      p.goal.push_back({"in", {t, "box"}, {}, ""});
    }
  } else {
    for (int i = 1; i <= n; ++i) {
      const std::string d = "dish-" + std::to_string(i);
      item(d);
      if (f == Family::Independent) {
        p.goal.push_back({"at", {d, "shelf"}, {}, ""});
      } else {
        p.init.push_back({"as-mat", {d}, {}, ""});
        p.init.push_back({"as-tray", {d}, {}, ""});
        if (i == 1)
          p.goal.push_back({"at", {d, "shelf"}, {}, ""});
        else
          p.goal.push_back({"on", {d, "dish-" + std::to_string(i - 1)}, {}, ""});
      }
    }
  }
  if (string_order) {
    std::sort(p.objects.begin(), p.objects.end(),
              [](const auto& a, const auto& b) { return a.name < b.name; });
    std::sort(p.init.begin(), p.init.end());
    std::sort(p.goal.begin(), p.goal.end());
  }
  return p;
}

/// The optimal plan length of each family, in closed form. One object at a time: each item is
/// picked up and released once (2n), and each carry to the shelf but the last needs a trip back
/// (independent: n carries, 2n - 1 moves; pairs: n/2 trays, n - 1 moves; a stack or a full
/// container is one carry, 1 move). Two hands halve the carries: ceil(c / 2) trips.
inline int optimal_length(Family f, int n, hifes::Hands hands = hifes::Hands::OneObject) {
  const int carries = f == Family::Independent ? n : f == Family::Pairs ? n / 2 : 1;
  const int trips = hands == hifes::Hands::TwoObjects ? (carries + 1) / 2 : carries;
  return 2 * n + 2 * trips - 1;
}

}  // namespace test
