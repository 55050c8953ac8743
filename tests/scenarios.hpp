// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Demonstrations beyond the paper's four tasks, shared by the tests and the benchmarks.
#include <hifes/sim/paper_tasks.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace test {

/// Deterministic noise in [-1, 1] (the same on every standard library).
inline double hand_noise(std::uint64_t i) {
  std::uint64_t z = i * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / 4503599627370496.0 - 1.0;
}

using hifes::sim::Action;
using hifes::sim::ActionKind;
using hifes::sim::Script;
using hifes::sim::Shape;
using hifes::sim::SimObject;

inline SimObject dish(const char* n, double x, double y) {
  return {n, Shape::Dish, 0.09, 0.02, {x, y, 0.71}};
}
inline SimObject toy(const char* n, double x, double y) { return {n, Shape::Toy, 0.04, 0.10, {x, y, 0.75}}; }
inline SimObject box(const char* n, double x, double y) { return {n, Shape::Box, 0.09, 0.12, {x, y, 0.76}}; }
inline SimObject cup(const char* n, double x, double y) { return {n, Shape::Cup, 0.04, 0.08, {x, y, 0.74}}; }
inline Action move(const char* o, Eigen::Vector3d to, double start, double dur = 3.5) {
  return {ActionKind::Move, o, "", to, start, dur, 0.15};
}
inline Action put_on(const char* o, const char* t, double start, double dur = 2.0) {
  return {ActionKind::PutOn, o, t, {}, start, dur, 0.12};
}
inline Action put_into(const char* o, const char* t, double start, double dur = 2.5) {
  return {ActionKind::PutInto, o, t, {}, start, dur, 0.15};
}

/// Three dishes stacked (b on a, c on b), the stack carried to the shelf.
inline Script stack_of_three(const hifes::sim::PaperTaskOptions& o = {}) {
  Script s = hifes::sim::paper_scene(o);
  s.objects = {dish("dish-a", 0.55, -0.25), dish("dish-b", 0.55, 0.0), dish("dish-c", 0.55, 0.25)};
  s.actions = {put_on("dish-b", "dish-a", 1.0), put_on("dish-c", "dish-b", 4.0),
               move("dish-a", {0.6, 1.15, 1.01}, 7.5, 4.0)};
  s.duration = 13.0;
  if (o.frame_out) s.tracker.frame_outs.push_back({8.5, 10.0});
  return s;
}

/// A penguin put into a box and a dish stacked on another used as a tray; both carriers carried.
inline Script two_carriers(const hifes::sim::PaperTaskOptions& o = {}) {
  Script s = hifes::sim::paper_scene(o);
  s.objects = {toy("red-penguin", 0.45, 0.30), box("orange-box", 0.45, -0.05),
               dish("dish-orange", 0.75, 0.30), dish("dish-green", 0.75, -0.20)};
  s.actions = {put_into("red-penguin", "orange-box", 1.0), put_on("dish-orange", "dish-green", 4.0),
               move("orange-box", {0.50, 1.05, 1.06}, 7.0), move("dish-green", {0.75, 1.35, 1.01}, 11.0)};
  s.duration = 15.5;
  return s;
}

/// A toy carried past a dish, within d_near, to the shelf; the dish stays.
inline Script passing_by(const hifes::sim::PaperTaskOptions& o = {}) {
  Script s = hifes::sim::paper_scene(o);
  s.objects = {toy("toy", 0.55, -0.40), dish("dish", 0.55, 0.0)};
  Action a = move("toy", {0.60, 1.20, 1.05}, 1.0, 4.0);
  a.clearance = 0.0;  // low, so it passes close to the dish
  s.actions = {a};
  s.duration = 6.5;
  return s;
}

/// A penguin put into a box and later taken out to the shelf; the box stays on the table.
inline Script into_and_out(const hifes::sim::PaperTaskOptions& o = {}) {
  Script s = hifes::sim::paper_scene(o);
  s.objects = {toy("red-penguin", 0.55, 0.20), box("orange-box", 0.55, -0.15)};
  s.actions = {put_into("red-penguin", "orange-box", 1.0), move("red-penguin", {0.60, 1.20, 1.05}, 5.5, 3.5)};
  s.duration = 10.5;
  return s;
}

/// T4 with the whole carry of the box inside a frame-out: only K4 can tell that it moved.
inline Script t4_carried_unseen(const hifes::sim::PaperTaskOptions& o = {}) {
  Script s = hifes::sim::paper_task(4, o);
  s.tracker.frame_outs = {{4.6, 9.6}};
  return s;
}

}  // namespace test

namespace test {

/// A long tidying session for benchmarks: @p objects dishes (an even number) in pairs on a large
/// table; each pair, in turn, is stacked, carried to a free spot and unstacked, until
/// @p duration seconds are filled. Drop-outs and noise as the paper tasks, at @p rate_hz.
inline Script long_session(int objects, double duration, double rate_hz = 30.0) {
  Script s;
  s.places.push_back({"table", Eigen::Vector3d(-50, -50, 0.6), Eigen::Vector3d(50, 50, 0.95)});
  s.tracker.rate_hz = rate_hz;
  s.tracker.dropout = 0.02;
  const int pairs = objects / 2;
  std::vector<Eigen::Vector3d> home(static_cast<std::size_t>(objects));
  for (int i = 0; i < objects; ++i) {
    home[static_cast<std::size_t>(i)] = Eigen::Vector3d(0.6 * (i / 2), 0.4 * (i % 2), 0.71);
    s.objects.push_back(
        {"dish-" + std::to_string(i), Shape::Dish, 0.09, 0.02, home[static_cast<std::size_t>(i)]});
  }
  double t = 0.5;
  int round = 0;
  while (t + 9.0 < duration) {
    const int p = round % pairs;
    const std::string lo = "dish-" + std::to_string(2 * p), hi = "dish-" + std::to_string(2 * p + 1);
    const double dy = (round / pairs) % 2 == 0 ? 1.0 : -1.0;  // out and back, turn about
    Action on{ActionKind::PutOn, hi, lo, {}, t, 2.0, 0.12};
    Eigen::Vector3d& h = home[static_cast<std::size_t>(2 * p)];
    h += Eigen::Vector3d(0, dy, 0);
    Action carry{ActionKind::Move, lo, "", h, t + 2.5, 3.0, 0.15};
    Action off{ActionKind::Move, hi, "", h + Eigen::Vector3d(0, 0.4, 0), t + 6.0, 2.5, 0.15};
    s.actions.push_back(on);
    s.actions.push_back(carry);
    s.actions.push_back(off);
    t += 9.0;
    ++round;
  }
  s.duration = duration;
  return s;
}

/// A crowded room: the long session of @p interacting objects (long_session(), seed 7), beside
/// @p still objects that stand apart on a grid 0.5 m apart, 5 m from the session's table, each
/// seen with 1 mm of noise and missed 2 % of its frames (deterministic, hand_noise()). Most
/// pairs never come near each other: what the inference stores per pair scales with the few
/// that do (issue 17's "100 objects x 1 hour").
inline hifes::TrackSequence<double> crowd_session(int interacting, int still, double duration) {
  const auto demo = hifes::sim::generate(long_session(interacting, duration), 7);
  std::vector<std::string> names = demo.track.object_names();
  for (int k = 0; k < still; ++k) names.push_back("still-" + std::to_string(k));
  hifes::TrackSequence<double> seq(names);
  for (const auto& p : demo.track.places()) seq.add_place(p.name, p.min, p.max);
  std::vector<hifes::Observation<double>> row(names.size());
  const std::size_t ni = demo.track.object_count();
  for (std::size_t n = 0; n < demo.track.frame_count(); ++n) {
    const auto f = demo.track.frame(n);
    std::copy(f.begin(), f.end(), row.begin());
    for (int k = 0; k < still; ++k) {
      const std::uint64_t i = (static_cast<std::uint64_t>(n) * 131 + static_cast<std::uint64_t>(k)) * 4;
      auto& o = row[ni + static_cast<std::size_t>(k)];
      if (hand_noise(i) > 0.96) {  // missed: 2 % of the frames
        o = hifes::Observation<double>::unseen();
        continue;
      }
      const Eigen::Vector3d home(0.5 * (k % 20), 5.0 + 0.5 * (k / 20), 0.71);
      o = hifes::Observation<double>::seen(
          home + 0.001 * Eigen::Vector3d(hand_noise(i + 1), hand_noise(i + 2), hand_noise(i + 3)));
    }
    seq.append_frame(f.time(), row);
  }
  return seq;
}

}  // namespace test
