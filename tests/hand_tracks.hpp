// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Hand-written tracks, built frame by frame without the generator (its assumptions are not
// shared): two objects, one brought onto, over or into the other, then carried to the shelf,
// at any rate, size, height and speed, with chosen missed frames.
#include "helpers.hpp"
#include "scenarios.hpp"

#include <hifes/sim/script_io.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace test {

/// What a person would state: the goal and the usages, as sorted PDDL facts.
struct Outcome {
  std::vector<std::string> goals, usages;
  friend bool operator==(const Outcome& a, const Outcome& b) {
    return a.goals == b.goals && a.usages == b.usages;
  }
  friend std::ostream& operator<<(std::ostream& o, const Outcome& x) {
    return o << join(x.goals) << " | " << join(x.usages);
  }
};

/// observe() with @p o (the track's own # param lines apply), as an Outcome.
template <typename S>
Outcome outcome(const S& seq, const hifes::ObserveOptions& o = {}) {
  const auto r = hifes::observe(seq, o);
  return {r.goal_strings(), r.usage_strings()};
}

/// A generator script from its text.
inline hifes::sim::Script script(const std::string& text) {
  std::istringstream in(text);
  return hifes::sim::read_script(in, "test.script");
}

/// The generator's table-and-shelf scene, as script lines.
inline const char* const scene =
    "# hifes-script 1\n"
    "view 0.1 -0.8 0.5 1.2 1.8 1.8\n"
    "place table 0.25 -0.55 0.65 0.95 0.55 0.95\n"
    "place shelf 0.30 0.85 0.95 0.95 1.55 1.30\n";

/// A smooth step from 0 to 1 over [a, b].
inline double ramp(double t, double a, double b) {
  const double u = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/// How the upper object comes to the lower one.
enum class Bring { On, Over, Into };

struct HandScene {
  double hz = 15.0;
  std::string lower = "dish-green", upper = "dish-orange";
  double table = 0.70;         // table top (m)
  double lower_height = 0.02;  // the lower object's height
  double upper_height = 0.02;  // the upper object's height
  Bring bring = Bring::On;
  /// For On: how much higher the upper object rests than it rested before (its resting centre
  /// rises by this); the lower object's height for a plain stack, a few mm for nested dishes.
  double rise = 0.02;
  double come = 2.0;              // seconds the hand takes to bring the upper object (1 s start)
  int dropped = 0;                // frames in which both are missed, from the upper's rest on
  double noise = 0.001;           // m, per axis
  bool carry = true;              // then the lower one is carried to the shelf with the other
  bool lower_hidden = true;       // On / Over: the lower one is hidden once the upper one is on it
  bool lift_off = false;          // instead of the carry: the upper one is lifted off, to the side
  double lift = 0.15;             // how high the hand lifts the upper object on its way (0: a slide)
  double upper_from = 0.0;        // the upper object starts this much higher (m): taken from a shelf
  bool visible_fraction = false;  // report visible fractions (Into: the upper partly hidden)
  bool miss_at_stop = false;      // the upper object is missed for 2 frames as it comes to rest
  double duration = 10.0;
};

/// The track of @p sc; the lower object starts at (0.55, -0.15), the upper one at (0.55, 0.20).
inline Seq hand_track(const HandScene& sc, std::size_t* rest_frame = nullptr) {
  Seq s({sc.lower, sc.upper});
  s.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
  s.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
  const double zl = sc.table + 0.5 * sc.lower_height, zu0 = sc.table + 0.5 * sc.upper_height;
  double zu1 = zu0 + sc.rise;              // On
  if (sc.bring == Bring::Over) zu1 = zu0;  // turned over the lower one: it rests on the table again
  if (sc.bring == Bring::Into) zu1 = sc.table + 0.5 * sc.upper_height + 0.005;  // on the box's floor
  const Eigen::Vector3d l0(0.55, -0.15, zl), u0(0.55, 0.20, zu0 + sc.upper_from);
  const Eigen::Vector3d shelf(0.60, 1.15, 1.01 + 0.5 * sc.lower_height);
  const double t_rest = 1.0 + sc.come;
  const int frames = static_cast<int>(sc.duration * sc.hz) + 1;
  std::size_t rest = 0;
  int drop_left = -1;
  for (int i = 0; i < frames; ++i) {
    const double t = i / sc.hz;
    // the upper object: up, across, down onto / over / into the lower one
    const double up = ramp(t, 1.0, 1.0 + 0.3 * sc.come),
                 across = ramp(t, 1.0 + 0.2 * sc.come, 1.0 + 0.8 * sc.come),
                 down = ramp(t, 1.0 + 0.7 * sc.come, t_rest);
    Eigen::Vector3d u =
        u0 + across * (Eigen::Vector3d(l0.x(), l0.y(), 0) - Eigen::Vector3d(u0.x(), u0.y(), 0));
    u.z() = (1.0 - down) * (u0.z() + sc.lift * up) + down * zu1;
    const double c = sc.carry && !sc.lift_off ? ramp(t, 5.0, 8.0) : 0.0;
    const Eigen::Vector3d l = l0 + c * (shelf - l0);
    if (c > 0.0) u += l - l0;
    if (sc.lift_off && t >= 5.0) {  // from 5 s: up 0.15 m, across to (0.75, 0.25), down to the table
      const double lu = ramp(t, 5.0, 5.6), la = ramp(t, 5.4, 6.6), ld = ramp(t, 6.4, 7.0);
      u.x() += 0.20 * la, u.y() += 0.40 * la;
      u.z() = (1.0 - ld) * (zu1 + 0.15 * lu) + ld * zu0;
      if (sc.bring == Bring::Over) u.z() = (1.0 - ld) * (zu1 + 0.15 * lu) + ld * zu1;
    }
    const double horiz = (u - l).head<2>().norm();
    bool lower_seen = true, upper_seen = true;
    std::optional<double> lower_vf, upper_vf;
    if (sc.bring == Bring::On || sc.bring == Bring::Over) {
      // hidden under the upper one once it is within 1 cm sideways and 2 cm above its rest
      lower_seen = !(sc.lower_hidden && horiz < 0.01 && (u.z() - l.z()) - (zu1 - zl) < 0.02);
    } else {
      upper_vf = horiz < 0.01 && (u.z() - l.z()) - (zu1 - zl) < 0.03 ? 0.5 : 1.0;  // partly below the rim
      lower_vf = 1.0;
    }
    if (rest == 0 && t >= t_rest) {
      rest = static_cast<std::size_t>(i);
      drop_left = sc.dropped;
    }
    if (drop_left > 0) {
      lower_seen = upper_seen = false;
      --drop_left;
    }
    if (sc.miss_at_stop && t >= t_rest - 1.0 / sc.hz && t < t_rest + 1.5 / sc.hz) upper_seen = false;
    const auto noisy = [&](const Eigen::Vector3d& p, std::uint64_t k) {
      return Eigen::Vector3d(
          p + sc.noise * Eigen::Vector3d(hand_noise(6 * static_cast<std::uint64_t>(i) + 3 * k),
                                         hand_noise(6 * static_cast<std::uint64_t>(i) + 3 * k + 1),
                                         hand_noise(6 * static_cast<std::uint64_t>(i) + 3 * k + 2)));
    };
    Obs lo = lower_seen ? Obs::seen(noisy(l, 0)) : Obs::unseen();
    Obs hi = upper_seen ? Obs::seen(noisy(u, 1)) : Obs::unseen();
    if (sc.visible_fraction) {
      if (lo.recognized) lo.visible_fraction = lower_vf.value_or(1.0);
      if (hi.recognized) hi.visible_fraction = upper_vf.value_or(1.0);
    }
    s.append_frame(t, {lo, hi});
  }
  if (rest_frame != nullptr) *rest_frame = rest;
  return s;
}

/// How stack_track() builds its stack.
struct StackScene {
  double hz = 30.0;
  std::vector<std::size_t>
      order;             // the objects' order in the track (indices into the names; empty: as named)
  double height = 0.02;  // each item's thickness (m)
  double noise = 0.001;  // m, per axis
  bool bottom_seen =
      false;           // the bottom one stays seen under the next (a tray larger than what is put on it)
  bool carry = false;  // then the whole stack is carried to the shelf, by the bottom one
};

/// A stack built where the first item lies, written by hand: @p names[0] stays on the table;
/// from 1 s, every 3 s the next item is lifted, brought across and put on the one before, which
/// is hidden from then on (the camera looks from above; StackScene::bottom_seen keeps the first
/// one seen). The items start 0.25 m apart on the table. With StackScene::carry, the stack is then
/// carried to the shelf in 3 s.
inline Seq stack_track(const std::vector<std::string>& names, const StackScene& sc = {}) {
  const std::size_t n = names.size();
  std::vector<std::size_t> order = sc.order;
  if (order.empty())
    for (std::size_t k = 0; k < n; ++k) order.push_back(k);
  std::vector<std::string> listed;
  for (auto k : order) listed.push_back(names[k]);
  Seq s(listed);
  s.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
  s.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
  const double table = 0.70, built = 3.0 * static_cast<double>(n - 1) + 1.0;
  std::vector<Eigen::Vector3d> start;
  for (std::size_t k = 0; k < n; ++k)
    start.emplace_back(0.55, -0.40 + 0.25 * static_cast<double>(k), table + 0.5 * sc.height);
  const Eigen::Vector3d shelf(0.60, 1.15, 1.01 + 0.5 * sc.height);
  const double duration = built + (sc.carry ? 5.0 : 2.0);
  const int frames = static_cast<int>(duration * sc.hz) + 1;
  for (int i = 0; i < frames; ++i) {
    const double t = i / sc.hz;
    std::vector<Eigen::Vector3d> at(start);
    std::vector<bool> seen(n, true);
    for (std::size_t k = 1; k < n; ++k) {
      const double t0 = 1.0 + 3.0 * static_cast<double>(k - 1);
      const double up = ramp(t, t0, t0 + 0.6), across = ramp(t, t0 + 0.4, t0 + 1.6),
                   down = ramp(t, t0 + 1.4, t0 + 2.0);
      const Eigen::Vector3d rest = start[0] + Eigen::Vector3d(0, 0, sc.height * static_cast<double>(k));
      Eigen::Vector3d p = start[k] + across * (rest - start[k]);
      p.z() = (1.0 - down) * (start[k].z() + 0.15 * up) + down * rest.z();
      at[k] = p;
      // the one below is hidden once this one is within 1 cm sideways and 2 cm above its rest
      if ((p - rest).head<2>().norm() < 0.01 && p.z() - rest.z() < 0.02 && (k > 1 || !sc.bottom_seen))
        seen[k - 1] = false;
    }
    if (sc.carry) {  // up 0.3 m, across to the shelf, down onto it
      const double c = ramp(t, built + 0.5, built + 3.5);
      Eigen::Vector3d d = c * (shelf - start[0]);
      d.z() += 0.3 * std::sin(3.14159265358979 * c);
      for (auto& p : at) p += d;
    }
    std::vector<Obs> f;
    for (auto k : order) {
      const auto h = [&](std::uint64_t c) {
        return hand_noise(3 * (static_cast<std::uint64_t>(i) * n + k) + c);
      };
      f.push_back(seen[k] ? Obs::seen(at[k] + sc.noise * Eigen::Vector3d(h(0), h(1), h(2))) : Obs::unseen());
    }
    s.append_frame(t, f);
  }
  return s;
}

/// @p seq rebuilt frame by frame with @p edit(frame, time, observations) applied to each frame
/// (its time and observations may be changed): units and order mistakes made to order.
template <typename F>
Seq edited(const Seq& seq, F&& edit) {
  Seq s(seq.object_names());
  for (const auto& p : seq.places()) s.add_place(p.name, p.min, p.max);
  for (std::size_t n = 0; n < seq.frame_count(); ++n) {
    const auto fr = seq.frame(n);
    std::vector<Obs> f(fr.begin(), fr.end());
    double t = seq.time(n);
    edit(n, t, f);
    s.append_frame(t, f);
  }
  return s;
}

}  // namespace test
