// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Tidying problems of any size for the planner's tests and benchmarks.
#include <hifes/reproduce.hpp>

#include <string>

namespace test {

enum class Family { Independent, Stacked, Container };

inline const char* family_name(Family f) {
  return f == Family::Independent ? "independent" : f == Family::Stacked ? "stacked" : "container";
}

/// n objects on the table, robot at the table, goal on the shelf:
/// - Independent: n dishes, no usage learned, each to the shelf;
/// - Stacked: n dishes, all learned trays (as-mat, as-tray), one stack d1 <- d2 <- ... on the shelf;
/// - Container: a learned container (as-storage, as-container) and n-1 toys, all toys in it, it on the shelf.
inline hifes::pddl::Problem tidy_family(Family f, int n, hifes::Hands hands = hifes::Hands::OneObject) {
  using hifes::pddl::Atom;
  hifes::pddl::Problem p;
  p.name = std::string(family_name(f)) + "-" + std::to_string(n);
  p.domain = "hifes-tidy";
  p.objects = {{"aero", "robot", {}, {}}, {"table", "place", {}, {}}, {"shelf", "place", {}, {}}};
  if (hands == hifes::Hands::OneObject) p.objects.push_back({"arm", "arm", {}, {}});
  else p.objects.push_back({"left-arm", "arm", {}, {}}), p.objects.push_back({"right-arm", "arm", {}, {}});
  p.init.push_back({"robot-at", {"aero", "table"}, {}, ""});
  for (const auto& o : p.objects)
    if (o.type == "arm") p.init.push_back({"free", {o.name}, {}, ""});
  const auto item = [&](const std::string& name) {
    p.objects.push_back({name, "item", {}, {}});
    p.init.push_back({"at", {name, "table"}, {}, ""});
    p.init.push_back({"clear", {name}, {}, ""});
    p.init.push_back({"liftable", {name}, {}, ""});
  };
  if (f == Family::Container) {
    item("box");
    p.init.push_back({"as-storage", {"box"}, {}, ""});
    p.init.push_back({"as-container", {"box"}, {}, ""});
    p.goal.push_back({"at", {"box", "shelf"}, {}, ""});
    for (int i = 1; i < n; ++i) {
      const std::string t = "toy-" + std::to_string(i);
      item(t);
      p.goal.push_back({"in", {t, "box"}, {}, ""});
    }
    return p;
  }
  for (int i = 1; i <= n; ++i) {
    const std::string d = "dish-" + std::to_string(i);
    item(d);
    if (f == Family::Independent) {
      p.goal.push_back({"at", {d, "shelf"}, {}, ""});
    } else {
      p.init.push_back({"as-mat", {d}, {}, ""});
      p.init.push_back({"as-tray", {d}, {}, ""});
      if (i == 1) p.goal.push_back({"at", {d, "shelf"}, {}, ""});
      else p.goal.push_back({"on", {d, "dish-" + std::to_string(i - 1)}, {}, ""});
    }
  }
  return p;
}

/// The optimal plan length of each family (one object at a time).
inline int optimal_length(Family f, int n) {
  return f == Family::Independent ? 4 * n - 1 : 2 * n + 1;
}

}  // namespace test
