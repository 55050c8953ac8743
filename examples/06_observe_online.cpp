// SPDX-License-Identifier: BSD-3-Clause
// 06: observe while the demonstration happens. A cup is put on a tray, and the tray carried to
// the shelf with it; the frames are pushed into a hifes::Observer one at a time, as a tracker
// delivers them; each event is printed once no later frame can change it, with how long after
// it that was, and so is the goal so far whenever it changes. At the end the observer's result
// is observe() of the whole stream.
#include <hifes/infer.hpp>
#include <hifes/track.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

int main() {
  hifes::TrackSequence<double> header({"cup", "tray"});
  header.add_place("table", {0.25, -0.55, 0.65}, {0.95, 0.55, 0.95});
  header.add_place("shelf", {0.30, 0.85, 0.95}, {0.95, 1.55, 1.30});
  hifes::Observer<double> obs(header);
  const auto& names = header.object_names();
  const auto print = [&](const std::vector<hifes::CertainEvent>& events) {
    for (const auto& c : events) {
      const auto& e = c.event;
      std::printf("%5.2f s  %-5s %s%s%s   (certain at %.2f s, %.1f s later)\n", e.time,
                  hifes::to_string(e.type), names[e.object].c_str(), e.other ? " -> " : "",
                  e.other ? names[*e.other].c_str() : "", c.certain_time, c.latency());
    }
  };
  bool on_early = false;  // the goal so far shows the cup on the tray while the demonstration goes on
  const auto print_goals = [&] {
    if (!obs.changes().goals) return;
    const auto goals = hifes::goal_strings(names, obs.goals());
    std::printf("goal so far, at %.2f s:", obs.track().time(*obs.goal_frame()));
    for (const auto& g : goals) std::printf(" %s", g.c_str());
    std::printf("\n");
    if (!obs.finished()) on_early |= std::count(goals.begin(), goals.end(), "(on cup tray)") == 1;
  };
  using Obs = hifes::Observation<double>;
  const auto ease = [](double a, double b, double t) {
    const double x = t <= a ? 0.0 : t >= b ? 1.0 : (t - a) / (b - a);
    return x * x * (3 - 2 * x);
  };
  bool put_on_early = false;        // the put-on is known while the demonstration goes on
  for (int i = 0; i <= 200; ++i) {  // 20 Hz, 10 s
    const double t = i / 20.0;
    // The cup is lifted onto the tray (1-3 s), resting 3 cm higher than before; the tray is then
    // carried to the shelf with the cup on it (5-8 s). Both stay in view.
    const double onto = ease(1.0, 3.0, t), away = ease(5.0, 8.0, t);
    const Eigen::Vector3d tray(0.60, -0.10 + 1.2 * away, 0.71 + 0.35 * away);
    const Eigen::Vector3d cup(0.40 + 0.20 * onto, 0.30 - 0.40 * onto + 1.2 * away,
                              0.75 + 0.03 * onto + 0.12 * std::sin(M_PI * onto) + 0.35 * away);
    const auto events = obs.push(t, {Obs::seen(cup), Obs::seen(tray)});
    for (const auto& c : events) put_on_early |= c.event.type == hifes::EventType::Load;
    print(events);
    print_goals();
  }
  print(obs.finish());  // the rest, certain at the last frame
  print_goals();
  const auto& r = obs.result();
  std::printf("goals:");
  for (const auto& g : r.goal_strings()) std::printf(" %s", g.c_str());
  std::printf("\n");
  const bool same = r.events == hifes::observe(obs.track()).events;
  const std::vector<std::string> goals{"(at tray shelf)", "(on cup tray)"};
  return same && put_on_early && on_early && r.goal_strings() == goals ? 0 : 1;
}
