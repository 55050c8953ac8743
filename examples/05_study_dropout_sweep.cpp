// SPDX-License-Identifier: BSD-3-Clause
// A study of the algorithm (docs/study.md): two dishes, the orange one put on the green one and
// the pair carried to the shelf; 0..6 frames masked as the orange dish comes to rest; each of
// K1..K5 switched off in turn. Prints, per rule set, the dropped-frame counts at which the LOAD
// (Eq. 2) is found, and what the fixpoint filled per rule. Exits non-zero if the full method
// misses the LOAD or the goal anywhere.
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

namespace {

double ramp(double t, double a, double b) {
  const double u = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// 15 Hz, 10 s: orange lifted over green and set on it (1-3 s), the pair carried (5-8 s).
hifes::TrackSequence<double> demonstration(std::size_t* rest) {
  hifes::TrackSequence<double> seq({"dish-green", "dish-orange"});
  seq.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
  seq.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
  using Obs = hifes::Observation<double>;
  for (int i = 0; i <= 150; ++i) {
    const double t = i / 15.0, across = ramp(t, 1.4, 2.6), down = ramp(t, 2.4, 3.0),
                 carry = ramp(t, 5.0, 8.0);
    const Eigen::Vector3d lift(0.05 * carry, 1.3 * carry, 0.30 * carry);
    const Eigen::Vector3d green = Eigen::Vector3d(0.55, -0.15, 0.71) + lift;
    const Eigen::Vector3d orange =
        Eigen::Vector3d(0.55, 0.20 - 0.35 * across,
                        0.71 + 0.15 * ramp(t, 1.0, 1.6) * (1 - down) + 0.02 * down) +
        lift;
    const bool covered = across > 0.97 && down > 0.6;
    seq.append_frame(t, {covered ? Obs::unseen() : Obs::seen(green), Obs::seen(orange)});
    if (*rest == 0 && t >= 3.0) *rest = static_cast<std::size_t>(i);
  }
  return seq;
}

}  // namespace

int main() {
  std::size_t rest = 0;
  const auto base = demonstration(&rest);
  int failures = 0;
  std::cout << "rule set      | LOAD found with frames dropped (0..6)\n";
  for (int off = 0; off <= 5; ++off) {
    std::string found;
    for (std::size_t drop = 0; drop <= 6; ++drop) {
      auto seq = base;
      for (std::size_t n = rest; n < rest + drop; ++n) seq.mask_frame(n);  // the tracker lost these frames
      hifes::ObserveOptions o;
      if (off == 1) o.rules.k1 = false;
      if (off == 2) o.rules.k2 = false;
      if (off == 3) o.rules.k3 = false;
      if (off == 4) o.rules.k4 = false;
      if (off == 5) o.rules.k5 = false;
      const auto r = hifes::observe(seq, o);
      const bool load = std::any_of(r.events.begin(), r.events.end(),
                                    [](const hifes::Event& e) { return e.type == hifes::EventType::Load; });
      if (load) found += " " + std::to_string(drop);
      if (off == 0) {
        const std::vector<std::string> goal{"(at dish-green shelf)", "(on dish-orange dish-green)"};
        failures += !load || r.goal_strings() != goal;
      }
    }
    std::cout << (off == 0 ? std::string("K1..K5       ") : "without K" + std::to_string(off) + "   ") << " |"
              << (found.empty() ? " none" : found) << '\n';
  }
  // What the fixpoint filled, pass by pass, for 4 dropped frames.
  auto seq = base;
  for (std::size_t n = rest; n < rest + 4; ++n) seq.mask_frame(n);
  hifes::ObserveOptions o;
  o.hook = [](const hifes::PassRecord& p, const hifes::InferenceState&) {
    if (p.filled > 0)
      std::cout << "round " << p.round << ", " << hifes::to_string(p.rule) << ": " << p.filled << " values\n";
  };
  const auto r = hifes::observe(seq, o);
  std::cout << "bridge " << r.knowledge.filled_by(hifes::Source::Bridge) << ", held "
            << r.knowledge.filled_by(hifes::Source::Held) << '\n';
  return failures == 0 ? 0 : 1;
}
