// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small builders for hand-made sequences in tests.
#include <hifes/infer.hpp>
#include <hifes/report.hpp>
#include <hifes/sim.hpp>
#include <hifes/track.hpp>

#include "catch.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace test {

using Seq = hifes::TrackSequence<double>;
using Obs = hifes::Observation<double>;
using V3 = Eigen::Vector3d;

inline Seq parse(const std::string& text, const std::string& name = "t.csv") {
  std::istringstream in(text);
  return hifes::read_track<double>(in, name);
}

/// The what() of the ParseError that reading @p text throws ("" if none is thrown).
inline std::string parse_error(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const hifes::ParseError& e) {
    return e.what();
  }
  return "";
}

/// A frame builder: rec(p) or gone.
inline Obs at(double x, double y, double z) { return Obs::seen(V3(x, y, z)); }
inline Obs gone() { return Obs::unseen(); }

/// Evenly timed frames at @p hz from a per-frame function.
template <typename F>
Seq frames(std::vector<std::string> names, int count, double hz, F&& f) {
  Seq s(names);
  for (int i = 0; i < count; ++i) s.append_frame(i / hz, f(i, i / hz));
  return s;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

/// The goals and usages of @p r are the generator's truth for @p d.
inline bool matches_truth(const hifes::ObserveResult& r, const hifes::sim::Demonstration& d) {
  return r.goal_strings() == d.truth.goals && r.usage_strings() == d.truth.usages;
}

/// Seeds of the slow seed sweeps (rendered tasks, arm motions): 20, or HIFES_SWEEP_SEEDS where
/// set (the sanitizer build of tests/run.sh runs 3; the Release build runs all 20).
inline int sweep_seeds() {
  const char* s = std::getenv("HIFES_SWEEP_SEEDS");
  return s != nullptr ? std::max(1, std::atoi(s)) : 20;
}

/// Equal positions, where NaN equals NaN (an estimate not yet known in both).
inline bool same_position(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return ((a.array() == b.array()) || (a.array().isNaN() && b.array().isNaN())).all();
}

/// The share of @p n samples a sampling test takes: all of them in the Release run, seeds/20 of
/// them (at least one) where HIFES_SWEEP_SEEDS makes the sweeps shorter (the sanitizer build).
inline int sweep_share(int n) { return std::max(1, n * sweep_seeds() / 20); }

/// The whole file at @p path as bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace test
