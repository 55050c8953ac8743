// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The switches of every departure from the paper's text that the inference makes: the
/// readings of its ambiguous parts and the extensions past it (docs/algorithm.md, "Departures").

namespace hifes {

/// @brief One switch per departure from the paper's text (docs/algorithm.md lists each with the
/// paper's words, why, and the test that pins it). The defaults are hifes's method; none() is
/// the paper's text where it is explicit and its closest reading where it is not.
///
/// The detection gate (ObserveOptions::gate) and K6 (KnowledgeSwitches::k6) have their own
/// switches; ObserveOptions::paper() turns them off together with these.
struct Extensions {
  /// Raw S_H from the tracker's `visible_fraction` (partial occlusion, Sec. V-C): a Near pair of
  /// which one is partly hidden is observed One-way(the whole one), both partly hidden Mutual.
  bool partial_occlusion = true;
  /// K1 looks back over frames in which the front object was missed (at most gap_max, A2) for
  /// the Near frame before the run; it fills One-way in those frames where the hidden object is
  /// unseen (source Bridge), and S_D = Near where it is seen (source Bridge). K3 carries the rest.
  bool k1_bridge = true;
  /// K1 judges "close" against the last seen position of an object that was merely missed
  /// first (unseen, unhidden, still within gap_max; A4: it did not move unseen); the Near this
  /// gives is written with source Held.
  bool k1_held = true;
  /// K1 starts no run in which the hidden object is seen again within gap_max (a missed
  /// detection, A2's "nearby time", not a hiding).
  bool k1_missed = true;
  /// K1 starts no run that, within gap_max, ends with the hidden object seen and the front one
  /// not (a swap: the box missed while the penguin goes in); the swapped reading takes it.
  bool k1_swap = true;
  /// K1's N-object choice: of the objects that could hide the vanishing one, the nearest of those
  /// not under it (centre lower by support_gap or more: a tray cannot hide the plate on it from a
  /// camera above the table), the nearest of all only when every one is under it.
  bool k1_above = true;
  /// K4 also gives Yes when the object moved both at the frame before and at the frame after the
  /// run (a short miss in mid-motion, A4), whatever the displacement across it.
  bool k4_through = true;
  /// Eq. 2 and Eq. 3 read S_D and S_H at the first frame within gap_max of the stop where both
  /// are known (judged_frame()), where they are Unknown at the stop itself (a missed frame).
  bool judged_frame = true;
  /// Eq. 2 and Eq. 3 read S_D and S_H at the first frame within gap_max of the stop, while the
  /// object stays at rest, where the pair becomes One-way, when at the stop it was Near with both
  /// seen: a slow placing whose last centimetres fall below v_thr (late_hiding()).
  bool late_hiding = true;
  /// A LOAD of a container that comes to rest at its previous resting height, over an object
  /// that fits under it, is a cover: (in object container), not (on container object).
  bool covers = true;
  /// Visible support (Sec. V-C: "not completely hidden when it is stacked"): an object that comes
  /// to rest on top of another that stays visible (resting heights; Parameters::support_gap) is
  /// put on it, without any occlusion. A LOAD (Eq. 2) like one seen through a hiding.
  bool visible_support = true;
  /// A relation that ends within gap_max of its start is a missed detection and shows no usage.
  bool transient = true;
  /// A relation ends only when its object, moving on its own, also changes its offset to the
  /// carrier by more than a_disp (S_C flickers while two objects are carried as one). Off: it
  /// ends at the first frame the object moves while S_C != Yes (the reading notes' sentence).
  bool moves_away = true;
  /// A relation also ends when its carrier moves away without the object: the object is seen, in
  /// that motion, with its offset to the carrier changed by more than a_disp (a cup lifted off
  /// the ball it covered, which is seen again where it was).
  bool carrier_leaves = true;
  /// As-tray / as-container: where S_C(load, carrier) is Unknown because the load is hidden, the
  /// load moves with the carrier if it moves with its occluder (S_C = Yes: K5) and that one with
  /// the carrier, down a stack (a dish hidden under the dish on it, on a carried tray).
  bool hidden_load = true;
  /// S_C as the formula of Sec. IV-D-1 is printed (No when both move with ||v0 - v1|| < E_a,
  /// Yes when they differ by at least E_a). Off in both modes: the paper's prose ("co-movement")
  /// and its results need the opposite, which hifes computes (docs/algorithm.md).
  bool co_movement_as_printed = false;

  /// @brief Every departure off: the paper's text, and its closest reading where it is terse.
  [[nodiscard]] static constexpr Extensions none() noexcept {
    Extensions e;
    e.partial_occlusion = false;
    e.k1_bridge = false;
    e.k1_held = false;
    e.k1_missed = false;
    e.k1_swap = false;
    e.k1_above = false;
    e.k4_through = false;
    e.judged_frame = false;
    e.late_hiding = false;
    e.covers = false;
    e.visible_support = false;
    e.transient = false;
    e.moves_away = false;
    e.carrier_leaves = false;
    e.hidden_load = false;
    e.co_movement_as_printed = false;
    return e;
  }

  /// @brief Equal when every field is equal.
  friend constexpr bool operator==(const Extensions& a, const Extensions& b) noexcept {
    return a.partial_occlusion == b.partial_occlusion && a.k1_bridge == b.k1_bridge &&
           a.k1_held == b.k1_held && a.k1_missed == b.k1_missed && a.k1_swap == b.k1_swap &&
           a.k1_above == b.k1_above && a.hidden_load == b.hidden_load && a.late_hiding == b.late_hiding &&
           a.k4_through == b.k4_through && a.judged_frame == b.judged_frame && a.covers == b.covers &&
           a.visible_support == b.visible_support && a.transient == b.transient &&
           a.moves_away == b.moves_away && a.carrier_leaves == b.carrier_leaves &&
           a.co_movement_as_printed == b.co_movement_as_printed;
  }
  /// @brief Not operator==.
  friend constexpr bool operator!=(const Extensions& a, const Extensions& b) noexcept { return !(a == b); }

  /// @brief Sets the switch named @p name ("partial_occlusion", "k1_bridge", ...; dashes or
  /// underscores). @return false when there is no such switch.
  bool set(const char* name, bool on) noexcept {
    const auto eq = [](const char* a, const char* b) {
      for (; *a != '\0' && *b != '\0'; ++a, ++b) {
        const char ca = *a == '-' ? '_' : *a, cb = *b == '-' ? '_' : *b;
        if (ca != cb) return false;
      }
      return *a == *b;
    };
    bool* slot = eq(name, "partial_occlusion")        ? &partial_occlusion
                 : eq(name, "k1_bridge")              ? &k1_bridge
                 : eq(name, "k1_held")                ? &k1_held
                 : eq(name, "k1_missed")              ? &k1_missed
                 : eq(name, "k1_swap")                ? &k1_swap
                 : eq(name, "k1_above")               ? &k1_above
                 : eq(name, "k4_through")             ? &k4_through
                 : eq(name, "judged_frame")           ? &judged_frame
                 : eq(name, "late_hiding")            ? &late_hiding
                 : eq(name, "covers")                 ? &covers
                 : eq(name, "visible_support")        ? &visible_support
                 : eq(name, "transient")              ? &transient
                 : eq(name, "moves_away")             ? &moves_away
                 : eq(name, "carrier_leaves")         ? &carrier_leaves
                 : eq(name, "hidden_load")            ? &hidden_load
                 : eq(name, "co_movement_as_printed") ? &co_movement_as_printed
                                                      : nullptr;
    if (slot == nullptr) return false;
    *slot = on;
    return true;
  }
  /// @brief The names set() knows, for messages.
  static constexpr const char* names =
      "partial-occlusion, k1-bridge, k1-held, k1-missed, k1-swap, k1-above, k4-through, judged-frame, "
      "late-hiding, covers, visible-support, transient, moves-away, carrier-leaves, hidden-load, "
      "co-movement-as-printed";
};

}  // namespace hifes
