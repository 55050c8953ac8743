// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The five state variables of Hi-Fes (paper Sec. IV-A) as types, with provenance per value.

#include <hifes/errors.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Index of an object in its TrackSequence.
using ObjectIndex = std::size_t;

/// @brief s_V^k: whether the tracker detected object k. Never unknown: it is the observation.
enum class Recognizability : std::uint8_t { Unrec, Rec };
/// @brief s_M^k: whether object k moves.
enum class Movement : std::uint8_t { Unknown, No, Yes };
/// @brief S_D: whether a pair is closer than d_near.
enum class Distance : std::uint8_t { Unknown, Near, Far };
/// @brief S_C: whether both objects of a pair move with similar velocities.
enum class CoMovement : std::uint8_t { Unknown, No, Yes };
/// @brief The kind of S_H, the visual hierarchy of a pair.
enum class HierarchyKind : std::uint8_t { Unknown, Independent, OneWay, Mutual };

/// @brief S_H: the visual hierarchy. For OneWay, @c front is the object in front (hiding the other).
struct Hierarchy {
  HierarchyKind kind = HierarchyKind::Unknown;  ///< Unknown, Independent, One-way or Mutual
  std::uint32_t front = 0;                      ///< meaningful only when kind == OneWay

  /// @brief Not known (the value of an unfilled frame).
  [[nodiscard]] static constexpr Hierarchy unknown() noexcept { return {}; }
  /// @brief Both objects seen, neither hiding the other.
  [[nodiscard]] static constexpr Hierarchy independent() noexcept { return {HierarchyKind::Independent, 0}; }
  /// @brief Each hides part of the other.
  [[nodiscard]] static constexpr Hierarchy mutual() noexcept { return {HierarchyKind::Mutual, 0}; }
  /// @brief One-way with @p front_object in front.
  [[nodiscard]] static Hierarchy one_way(ObjectIndex front_object) noexcept {
    return {HierarchyKind::OneWay, static_cast<std::uint32_t>(front_object)};
  }
  /// @brief True when this is One-way (either object in front).
  [[nodiscard]] constexpr bool is_one_way() const noexcept { return kind == HierarchyKind::OneWay; }
  /// @brief True when this is One-way with @p k in front.
  [[nodiscard]] constexpr bool is_one_way(ObjectIndex k) const noexcept {
    return kind == HierarchyKind::OneWay && front == k;
  }
  /// @brief Equal kind, and for One-way the same front object.
  friend constexpr bool operator==(Hierarchy a, Hierarchy b) noexcept {
    return a.kind == b.kind && (a.kind != HierarchyKind::OneWay || a.front == b.front);
  }
  /// @brief Not operator==.
  friend constexpr bool operator!=(Hierarchy a, Hierarchy b) noexcept { return !(a == b); }
};

/// @brief Where a value came from: observed (computed from the track), filled by a rule, or
/// Unknown (neither the track nor any rule gave it).
///
/// K1..K6 are the rules; Bridge and Held are the two extensions of K1 that write (K1's look-back
/// over missed frames, A2; a missed object held where it was last seen, A4), each with its own
/// switch in Extensions, so that switching K3 off leaves no S_D = Near that K1 wrote.
enum class Source : std::uint8_t { Observed, K1, K2, K3, K4, K5, K6, Bridge, Held, Unknown };

/// @brief The rules and extensions that fill values, in Source order (KnowledgeReport::filled).
inline constexpr int filling_sources = 8;
/// @brief Index of a filling source in KnowledgeReport::filled (K1 -> 0 ... Held -> 7).
[[nodiscard]] constexpr std::size_t fill_index(Source s) noexcept { return static_cast<std::size_t>(s) - 1; }

/// @brief The name of a Source as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(Source s) noexcept {
  switch (s) {
    case Source::Observed: return "observed";
    case Source::K1: return "K1";
    case Source::K2: return "K2";
    case Source::K3: return "K3";
    case Source::K4: return "K4";
    case Source::K5: return "K5";
    case Source::K6: return "K6";
    case Source::Bridge: return "bridge";
    case Source::Held: return "held";
    case Source::Unknown: return "unknown";
  }
  return "?";
}
/// @brief The name of a Recognizability as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(Recognizability v) noexcept {
  return v == Recognizability::Rec ? "Rec" : "Unrec";
}
/// @brief The name of a Movement as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(Movement v) noexcept {
  return v == Movement::Yes ? "Yes" : v == Movement::No ? "No" : "Unknown";
}
/// @brief The name of a CoMovement as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(CoMovement v) noexcept {
  return v == CoMovement::Yes ? "Yes" : v == CoMovement::No ? "No" : "Unknown";
}
/// @brief The name of a Distance as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(Distance v) noexcept {
  return v == Distance::Near ? "Near" : v == Distance::Far ? "Far" : "Unknown";
}
/// @brief The name of a HierarchyKind as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(HierarchyKind v) noexcept {
  switch (v) {
    case HierarchyKind::Unknown: return "Unknown";
    case HierarchyKind::Independent: return "Independent";
    case HierarchyKind::OneWay: return "One-way";
    case HierarchyKind::Mutual: return "Mutual";
  }
  return "?";
}

namespace detail {
template <typename V>
constexpr bool is_unknown_value(const V& v) noexcept {
  return v == V{};
}
// Recognizability is the observation itself and has no Unknown.
constexpr bool is_unknown_value(const Recognizability&) noexcept { return false; }
}  // namespace detail

/// @brief A value of a state variable per frame, each with its Source.
///
/// The value-initialised V is that variable's Unknown. fill() writes only an Unknown value, which
/// is what makes every knowledge pass monotone: a value, once known, never changes.
template <typename V>
class Timeline {
 public:
  /// @brief The state variable's value type.
  using value_type = V;
  Timeline() = default;
  /// @brief @p frames values, all Unknown (s_V: all Unrec, as observed).
  explicit Timeline(std::size_t frames) : values_(frames), sources_(frames, unknown_source()) {}
  /// @brief The source of a value never set: Unknown, or Observed for s_V (which has no Unknown).
  [[nodiscard]] static constexpr Source unknown_source() noexcept {
    return detail::is_unknown_value(V{}) ? Source::Unknown : Source::Observed;
  }

  /// @brief The number of frames.
  [[nodiscard]] std::size_t size() const noexcept { return values_.size(); }
  /// @brief The value at frame @p n (unchecked: n < size()).
  [[nodiscard]] const V& operator[](std::size_t n) const noexcept { return values_[n]; }
  /// @brief The value at frame @p n. @throws InvalidArgument if n >= size().
  [[nodiscard]] const V& at(std::size_t n) const {
    HIFES_REQUIRE(n < values_.size(), "frame " + std::to_string(n) + " out of range (" +
                                          std::to_string(values_.size()) + " frames)");
    return values_[n];
  }
  /// @brief Where the value at frame @p n came from: Observed, the rule that filled it, or
  /// Source::Unknown where the value is Unknown.
  [[nodiscard]] Source source(std::size_t n) const noexcept { return sources_[n]; }
  /// @brief True when the value at @p n is the variable's Unknown.
  [[nodiscard]] bool is_unknown(std::size_t n) const noexcept { return detail::is_unknown_value(values_[n]); }
  /// @brief True when the value at @p n was filled by a rule.
  [[nodiscard]] bool is_filled(std::size_t n) const noexcept {
    return sources_[n] != Source::Observed && sources_[n] != Source::Unknown;
  }

  /// @brief Sets an observed value (used by the raw computation).
  void observe(std::size_t n, const V& v) noexcept {
    values_[n] = v;
    sources_[n] = detail::is_unknown_value(v) ? Source::Unknown : Source::Observed;
  }
  /// @brief Fills @p v by rule @p rule if the value at @p n is Unknown. @return whether it wrote.
  bool fill(std::size_t n, const V& v, Source rule) noexcept {
    if (!is_unknown(n) || detail::is_unknown_value(v)) return false;
    values_[n] = v;
    sources_[n] = rule;
    return true;
  }
  /// @brief The values, one per frame.
  [[nodiscard]] const std::vector<V>& values() const noexcept { return values_; }
  /// @brief The sources, one per frame.
  [[nodiscard]] const std::vector<Source>& sources() const noexcept { return sources_; }

  /// @brief Equal when every field is equal.
  friend bool operator==(const Timeline& a, const Timeline& b) {
    return a.values_ == b.values_ && a.sources_ == b.sources_;
  }
  /// @brief Not operator==.
  friend bool operator!=(const Timeline& a, const Timeline& b) { return !(a == b); }

 private:
  std::vector<V> values_;
  std::vector<Source> sources_;
};

/// @brief An unordered pair of distinct objects, stored with first < second.
struct ObjectPair {
  ObjectIndex first = 0;   ///< the lower index
  ObjectIndex second = 1;  ///< the higher index
  /// @brief The pair {a, b}. @throws InvalidArgument if a == b.
  [[nodiscard]] static ObjectPair of(ObjectIndex a, ObjectIndex b) {
    HIFES_REQUIRE(a != b, "a pair needs two distinct objects, got " + std::to_string(a) + " twice");
    return a < b ? ObjectPair{a, b} : ObjectPair{b, a};
  }
  /// @brief The member that is not @p k.
  [[nodiscard]] constexpr ObjectIndex other(ObjectIndex k) const noexcept {
    return k == first ? second : first;
  }
  /// @brief True when @p k is one of the two.
  [[nodiscard]] constexpr bool contains(ObjectIndex k) const noexcept { return k == first || k == second; }
  /// @brief Equal when every field is equal.
  friend constexpr bool operator==(ObjectPair a, ObjectPair b) noexcept {
    return a.first == b.first && a.second == b.second;
  }
  /// @brief Not operator==.
  friend constexpr bool operator!=(ObjectPair a, ObjectPair b) noexcept { return !(a == b); }
};

/// @brief Dense index of an unordered pair among n objects: 0 .. n(n-1)/2 - 1.
[[nodiscard]] constexpr std::size_t pair_index(ObjectPair p, std::size_t n) noexcept {
  return p.first * (2 * n - p.first - 1) / 2 + (p.second - p.first - 1);
}

/// @brief The per-object state variables over a sequence.
struct ObjectStates {
  Timeline<Recognizability> recognizability;  ///< s_V per frame (observed, never filled)
  Timeline<Movement> movement;                ///< s_M per frame
  /// @brief Equal when every field is equal.
  friend bool operator==(const ObjectStates& a, const ObjectStates& b) {
    return a.recognizability == b.recognizability && a.movement == b.movement;
  }
  /// @brief Not operator==.
  friend bool operator!=(const ObjectStates& a, const ObjectStates& b) { return !(a == b); }
};

/// @brief The per-pair state variables over a sequence.
struct PairStates {
  ObjectPair pair;                   ///< the two objects
  Timeline<Distance> distance;       ///< S_D per frame
  Timeline<CoMovement> co_movement;  ///< S_C per frame
  Timeline<Hierarchy> hierarchy;     ///< S_H per frame
  /// @brief Equal when every field is equal.
  friend bool operator==(const PairStates& a, const PairStates& b) {
    return a.pair == b.pair && a.distance == b.distance && a.co_movement == b.co_movement &&
           a.hierarchy == b.hierarchy;
  }
  /// @brief Not operator==.
  friend bool operator!=(const PairStates& a, const PairStates& b) { return !(a == b); }
};

/// @brief All five state variables of a sequence: per object and per unordered pair.
///
/// Invariant: every timeline has frame_count() values; pairs() lists every unordered pair once,
/// in pair_index order.
class StateSet {
 public:
  StateSet() = default;
  /// @brief Every timeline of @p objects objects and their pairs over the frames at @p times, all Unknown.
  StateSet(std::size_t objects, std::vector<double> times) : times_(std::move(times)) {
    objects_.resize(
        objects, ObjectStates{Timeline<Recognizability>(times_.size()), Timeline<Movement>(times_.size())});
    pairs_.reserve(objects * (objects > 0 ? objects - 1 : 0) / 2);
    for (ObjectIndex a = 0; a < objects; ++a) {
      for (ObjectIndex b = a + 1; b < objects; ++b) {
        pairs_.push_back(PairStates{ObjectPair{a, b}, Timeline<Distance>(times_.size()),
                                    Timeline<CoMovement>(times_.size()), Timeline<Hierarchy>(times_.size())});
      }
    }
  }
  /// @brief The number of objects.
  [[nodiscard]] std::size_t object_count() const noexcept { return objects_.size(); }
  /// @brief The number of frames.
  [[nodiscard]] std::size_t frame_count() const noexcept { return times_.size(); }
  /// @brief The time of every frame (s).
  [[nodiscard]] const std::vector<double>& times() const noexcept { return times_; }
  /// @brief The time of frame @p n (s; unchecked).
  [[nodiscard]] double time(std::size_t n) const noexcept { return times_[n]; }

  /// @brief The per-object states of @p k. @throws std::out_of_range if k >= object_count().
  [[nodiscard]] ObjectStates& object(ObjectIndex k) { return objects_.at(k); }
  /// @brief The per-object states of @p k. @throws std::out_of_range if k >= object_count().
  [[nodiscard]] const ObjectStates& object(ObjectIndex k) const { return objects_.at(k); }
  /// @brief The states of the pair {a, b}, in either order. @throws InvalidArgument if a == b.
  [[nodiscard]] PairStates& pair(ObjectIndex a, ObjectIndex b) {
    return pairs_.at(pair_index(ObjectPair::of(a, b), objects_.size()));
  }
  /// @brief The states of the pair {a, b}, in either order. @throws InvalidArgument if a == b.
  [[nodiscard]] const PairStates& pair(ObjectIndex a, ObjectIndex b) const {
    return pairs_.at(pair_index(ObjectPair::of(a, b), objects_.size()));
  }
  /// @brief Every pair, in pair_index() order.
  [[nodiscard]] std::vector<PairStates>& pairs() noexcept { return pairs_; }
  /// @brief Every pair, in pair_index() order.
  [[nodiscard]] const std::vector<PairStates>& pairs() const noexcept { return pairs_; }
  /// @brief Every object's states, in object order.
  [[nodiscard]] std::vector<ObjectStates>& objects() noexcept { return objects_; }
  /// @brief Every object's states, in object order.
  [[nodiscard]] const std::vector<ObjectStates>& objects() const noexcept { return objects_; }

  /// @brief Equal times, and every value and its source equal.
  friend bool operator==(const StateSet& a, const StateSet& b) {
    return a.times_ == b.times_ && a.objects_ == b.objects_ && a.pairs_ == b.pairs_;
  }
  /// @brief Not operator==.
  friend bool operator!=(const StateSet& a, const StateSet& b) { return !(a == b); }

 private:
  std::vector<double> times_;
  std::vector<ObjectStates> objects_;
  std::vector<PairStates> pairs_;
};

}  // namespace hifes
