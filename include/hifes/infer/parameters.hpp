// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The inference parameters (d_near, v_thr, e_a, a_disp, ...) with their documented defaults.

#include <hifes/detail/text.hpp>
#include <hifes/errors.hpp>

#include <cmath>
#include <map>
#include <string>

namespace hifes {

/// @brief Parameters of the raw state computation and of the knowledge rules (docs/algorithm.md).
///
/// The defaults are the paper's D_near and values that hold on 10-30 Hz tracks with 2-3 mm noise
/// (tests/test_raw_state.cpp pins them). A track file may set any of them with `# param NAME VALUE`.
struct Parameters {
  /// D_near: a pair closer than this (metres, centre to centre) is Near. Paper: 120 mm.
  double d_near = 0.12;
  /// v_thr: an object whose speed is at least this (m/s) moves.
  double v_thr = 0.08;
  /// E_a: two moving objects whose velocity difference is at least this (m/s) do not co-move.
  double e_a = 0.10;
  /// A (here a_disp): K4/K5 count an object as moved across a gap when it moved more than this (m).
  double a_disp = 0.08;
  /// Half-width (s) of the window of the least-squares velocity estimate.
  double v_window = 0.3;
  /// Partial occlusion: of two Near recognized objects, one that reports a visible fraction below
  /// this is partly hidden: both below is Mutual, one below is One-way(the other). Only used when
  /// the track has visible_fraction.
  double mutual_below = 0.9;
  /// A2's "nearby time" (s): K1 looks back over frames where both objects of the pair are
  /// unrecognized (a missed detection of both) for at most this long to find the Near frame.
  double gap_max = 0.5;
  /// Container moved over an object (an extension): a LOAD whose object comes to rest less than
  /// this (m) above the height it rested at before it was picked up went over the other object,
  /// not onto it: (in other object), not (on object other).
  double cover_rise = 0.01;
  /// Container moved over an object: it fits under the container only when, both resting on one
  /// level, the container's centre is at least this (m) higher than the object's (the container
  /// is at least twice this taller). Equal dishes nested into each other are not a cover.
  double cover_fit = 0.004;
  /// Visible support (Extensions::visible_support): an object rests on another when its centre is
  /// at least this (m) above the other's, and it rose at least this from its previous rest.
  double support_gap = 0.01;
  /// Detection gate (gate.hpp): the fastest a hand carries an object (m/s); a detection farther
  /// than gate_speed x elapsed time + gate_slack from the last accepted one, within gap_max, is dropped.
  double gate_speed = 3.0;
  /// Detection gate: position slack (m) added to the speed bound, for noise.
  double gate_slack = 0.05;
  /// Detection gate: a run of detections at most this long (s), with at least gate_isolation
  /// unseen on each side, away from where the object was last and next seen, is dropped.
  double gate_blip = 0.2;
  /// Detection gate: the unseen time (s) on each side that makes a short run isolated.
  double gate_isolation = 1.0;
  /// Detection gate: a detection closer than this (m) to another object's detection in the same
  /// frame, while its own last accepted one is farther than d_near, is the other's blob: dropped.
  double gate_coincide = 0.015;

  /// @brief The parameter names a track file or a flag may set.
  static constexpr const char* names =
      "d_near, v_thr, e_a, a_disp (or a), v_window, mutual_below, gap_max, cover_rise, cover_fit, "
      "support_gap, gate_speed, "
      "gate_slack, gate_blip, gate_isolation, gate_coincide";

  /// @brief The parameter named @p name (as set() knows it), or nullptr for an unknown name.
  [[nodiscard]] double* find(const std::string& name) noexcept { return slot(*this, name); }
  /// @brief The value of the parameter named @p name. @throws InvalidArgument on an unknown name.
  [[nodiscard]] double get(const std::string& name) const {
    const double* p = slot(*this, name);
    if (p == nullptr) unknown(name);
    return *p;
  }

  /// @brief Sets the parameter @p name. @throws InvalidArgument on an unknown name or a bad value.
  void set(const std::string& name, double value) {
    double* slot = find(name);
    if (slot == nullptr) unknown(name);
    const double old = *slot;
    *slot = value;
    try {
      validate();
    } catch (...) {
      *slot = old;  // a refused value leaves the parameters as they were
      throw;
    }
  }

  /// @brief Applies every (name, value) of @p params, as read from a track file.
  void apply(const std::map<std::string, double>& params) {
    for (const auto& [k, v] : params) set(k, v);
  }

  /// @brief The member named @p name of @p p (const or not), or nullptr (find() and get()).
  template <typename P>
  static auto slot(P& p, const std::string& name) noexcept -> decltype(&p.d_near) {
    if (name == "d_near") return &p.d_near;
    if (name == "v_thr") return &p.v_thr;
    if (name == "e_a") return &p.e_a;
    if (name == "a_disp" || name == "a") return &p.a_disp;
    if (name == "v_window") return &p.v_window;
    if (name == "mutual_below") return &p.mutual_below;
    if (name == "gap_max") return &p.gap_max;
    if (name == "cover_rise") return &p.cover_rise;
    if (name == "cover_fit") return &p.cover_fit;
    if (name == "support_gap") return &p.support_gap;
    if (name == "gate_speed") return &p.gate_speed;
    if (name == "gate_slack") return &p.gate_slack;
    if (name == "gate_blip") return &p.gate_blip;
    if (name == "gate_isolation") return &p.gate_isolation;
    if (name == "gate_coincide") return &p.gate_coincide;
    return nullptr;
  }

  /// @brief Throws InvalidArgument naming @p name and the known parameters.
  [[noreturn]] static void unknown(const std::string& name) {
    detail::fail_precondition("Parameters::set",
                              "unknown parameter '" + name.substr(0, 64) + "' (known: " + names + ")");
  }

  /// @brief Equal when every parameter is equal.
  friend bool operator==(const Parameters& a, const Parameters& b) noexcept {
    return a.d_near == b.d_near && a.v_thr == b.v_thr && a.e_a == b.e_a && a.a_disp == b.a_disp &&
           a.v_window == b.v_window && a.mutual_below == b.mutual_below && a.gap_max == b.gap_max &&
           a.cover_rise == b.cover_rise && a.cover_fit == b.cover_fit && a.support_gap == b.support_gap &&
           a.gate_speed == b.gate_speed && a.gate_slack == b.gate_slack && a.gate_blip == b.gate_blip &&
           a.gate_isolation == b.gate_isolation && a.gate_coincide == b.gate_coincide;
  }
  /// @brief Not operator==.
  friend bool operator!=(const Parameters& a, const Parameters& b) noexcept { return !(a == b); }

  /// @brief @throws InvalidArgument unless every parameter is finite and in its range.
  void validate() const {
    const auto pos = [](double v, double hi) { return std::isfinite(v) && v > 0.0 && v <= hi; };
    HIFES_REQUIRE(pos(d_near, 100.0),
                  "d_near must be in (0, 100] m, got " + ::hifes::detail::format_number(d_near));
    HIFES_REQUIRE(pos(v_thr, 100.0),
                  "v_thr must be in (0, 100] m/s, got " + ::hifes::detail::format_number(v_thr));
    HIFES_REQUIRE(pos(e_a, 100.0), "e_a must be in (0, 100] m/s, got " + ::hifes::detail::format_number(e_a));
    HIFES_REQUIRE(pos(a_disp, 100.0),
                  "a_disp must be in (0, 100] m, got " + ::hifes::detail::format_number(a_disp));
    HIFES_REQUIRE(pos(v_window, 60.0),
                  "v_window must be in (0, 60] s, got " + ::hifes::detail::format_number(v_window));
    HIFES_REQUIRE(std::isfinite(mutual_below) && mutual_below >= 0.0 && mutual_below <= 1.0,
                  "mutual_below must be in [0, 1], got " + ::hifes::detail::format_number(mutual_below));
    HIFES_REQUIRE(std::isfinite(gap_max) && gap_max >= 0.0 && gap_max <= 60.0,
                  "gap_max must be in [0, 60] s, got " + ::hifes::detail::format_number(gap_max));
    HIFES_REQUIRE(std::isfinite(cover_rise) && cover_rise >= 0.0 && cover_rise <= 10.0,
                  "cover_rise must be in [0, 10] m, got " + ::hifes::detail::format_number(cover_rise));
    HIFES_REQUIRE(std::isfinite(cover_fit) && cover_fit >= 0.0 && cover_fit <= 10.0,
                  "cover_fit must be in [0, 10] m, got " + ::hifes::detail::format_number(cover_fit));
    HIFES_REQUIRE(pos(support_gap, 10.0),
                  "support_gap must be in (0, 10] m, got " + ::hifes::detail::format_number(support_gap));
    HIFES_REQUIRE(pos(gate_speed, 1000.0),
                  "gate_speed must be in (0, 1000] m/s, got " + ::hifes::detail::format_number(gate_speed));
    HIFES_REQUIRE(std::isfinite(gate_slack) && gate_slack >= 0.0 && gate_slack <= 100.0,
                  "gate_slack must be in [0, 100] m, got " + ::hifes::detail::format_number(gate_slack));
    HIFES_REQUIRE(std::isfinite(gate_blip) && gate_blip >= 0.0 && gate_blip <= 60.0,
                  "gate_blip must be in [0, 60] s, got " + ::hifes::detail::format_number(gate_blip));
    HIFES_REQUIRE(pos(gate_isolation, 3600.0), "gate_isolation must be in (0, 3600] s, got " +
                                                   ::hifes::detail::format_number(gate_isolation));
    HIFES_REQUIRE(std::isfinite(gate_coincide) && gate_coincide >= 0.0 && gate_coincide <= 1.0,
                  "gate_coincide must be in [0, 1] m, got " + ::hifes::detail::format_number(gate_coincide));
  }
};

}  // namespace hifes
