// SPDX-License-Identifier: BSD-3-Clause
// 01: feed tracks from code, as a live tracker would, and observe.
// A toy is carried into a box that hides it, and the box is carried to the shelf: the penguin is
// unseen from the moment it is inside, yet Hi-Fes learns (in toy box) and the box's usages.
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include <cmath>
#include <iostream>

int main() {
  hifes::TrackSequence<double> seq({"toy", "box"});
  seq.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
  seq.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
  using Obs = hifes::Observation<double>;
  const auto smooth = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x * x * (3 - 2 * x); };
  for (int i = 0; i <= 165; ++i) {  // 15 Hz, 11 s
    const double t = i / 15.0;
    const double in = smooth((t - 1.0) / 2.0), carry = smooth((t - 5.0) / 3.0);
    const Eigen::Vector3d box(0.55, -0.15 + 1.3 * carry, 0.76 + 0.3 * carry);
    Eigen::Vector3d toy(0.55, 0.20 - 0.35 * in, 0.75 + 0.15 * std::sin(M_PI * in));
    if (t > 3.0) toy = box + Eigen::Vector3d(0, 0, -0.005);
    const bool inside = in > 0.95;  // below the rim: the camera cannot see it
    seq.append_frame(t, {inside ? Obs::unseen() : Obs::seen(toy), Obs::seen(box)});
  }
  const auto r = hifes::observe(seq);
  std::cout << "goals:";
  for (const auto& g : r.goal_strings()) std::cout << ' ' << g;
  std::cout << "\nusages:";
  for (const auto& u : r.usage_strings()) std::cout << ' ' << u;
  std::cout << '\n';
  const bool right = r.goal_strings() == std::vector<std::string>{"(at box shelf)", "(in toy box)"} &&
                     r.usage_strings() == std::vector<std::string>{"(as-container box)", "(as-storage box)"};
  return right ? 0 : 1;
}
