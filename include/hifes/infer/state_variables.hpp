// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The five state variables of Hi-Fes (paper Sec. IV-A) as types, with provenance per value.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/frame_vector.hpp>
#include <hifes/detail/grow.hpp>
#include <hifes/errors.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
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
  /// @brief Frames @p first .. @p frames - 1, all Unknown; the frames before are released (first()).
  Timeline(std::size_t first, std::size_t frames)
      : values_(first, frames, V{}), sources_(first, frames, unknown_source()) {}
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
    HIFES_REQUIRE(n >= first(), "frame " + std::to_string(n) + " was released (the frames held begin at " +
                                    std::to_string(first()) + ")");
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
  /// @brief Appends a frame whose value is Unknown (s_V: Unrec, as observed).
  void append_unknown() {
    detail::reserve_for(values_, values_.size() + 1);
    detail::reserve_for(sources_, sources_.size() + 1);
    values_.emplace_back();
    sources_.push_back(unknown_source());
  }
  /// @brief Copies the values and sources of the first @p count frames of @p o (both have at
  /// least that many; unchecked).
  void assign_prefix(const Timeline& o, std::size_t count) noexcept {
    for (std::size_t n = std::max(first(), o.first()); n < count; ++n)
      values_[n] = o.values_[n], sources_[n] = o.sources_[n];
  }
  /// @brief Takes the size of @p o and its values and sources from frame @p from on (the frames
  /// before keep theirs; unchecked: from <= size() and from <= o.size()).
  void assign_from(const Timeline& o, std::size_t from) {
    values_.resize(o.values_.size());
    sources_.resize(o.sources_.size());
    const std::size_t n0 = std::max({from, first(), o.first()}), count = o.size() - std::min(n0, o.size());
    std::copy_n(o.values_.data() + (n0 - o.first()), count, values_.data() + (n0 - first()));
    std::copy_n(o.sources_.data() + (n0 - o.first()), count, sources_.data() + (n0 - first()));
  }
  /// @brief The first frame held: the frames before were released (drop_before()).
  [[nodiscard]] std::size_t first() const noexcept { return values_.first(); }
  /// @brief Releases the frames before @p n (an Observer's history; their numbers stay).
  void drop_before(std::size_t n) {
    values_.drop_before(n);
    sources_.drop_before(n);
  }
  /// @brief The values, one per frame.
  [[nodiscard]] const detail::FrameVector<V>& values() const noexcept { return values_; }
  /// @brief The sources, one per frame.
  [[nodiscard]] const detail::FrameVector<Source>& sources() const noexcept { return sources_; }

  /// @brief Equal when every field is equal.
  friend bool operator==(const Timeline& a, const Timeline& b) {
    return a.values_ == b.values_ && a.sources_ == b.sources_;
  }
  /// @brief Not operator==.
  friend bool operator!=(const Timeline& a, const Timeline& b) { return !(a == b); }

 private:
  detail::FrameVector<V> values_;
  detail::FrameVector<Source> sources_;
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

/// @brief The per-pair state variables over a sequence, stored (one value per frame each).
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

class StateSet;

namespace detail {
/// S_C from two objects' s_M and velocities (co_movement_of() in raw_state.hpp, which takes the
/// parameters): the one formula for stored and derived pairs.
HIFES_INLINE CoMovement co_movement_rule(Movement m0, Movement m1, const Eigen::Vector3d& v0,
                                         const Eigen::Vector3d& v1, double e_a, bool as_printed) noexcept
#if HIFES_BODIES
{
  if (m0 == Movement::Unknown || m1 == Movement::Unknown) return CoMovement::Unknown;
  if (m0 == Movement::No && m1 == Movement::No) return CoMovement::Unknown;
  if (m0 != m1) return CoMovement::No;
  const bool differ = (v0 - v1).norm() >= e_a;
  return differ != as_printed ? CoMovement::No : CoMovement::Yes;
}
#else
    ;
#endif
}  // namespace detail

/// @brief A read-only view of one state variable of one pair: a stored Timeline, or, for a pair
/// that is not stored (its two objects never came within d_near), the values derived from the
/// two objects' own states, which are what the track gives there: Far and Independent where both
/// are recognized, Unknown elsewhere, S_C from their observed s_M and velocities. Its interface is
/// Timeline's (read side); values are returned by value.
template <typename V>
class PairTimelineView {
 public:
  /// @brief The state variable's value type.
  using value_type = V;
  /// @brief A view of a stored timeline (@p set may be null).
  explicit PairTimelineView(const Timeline<V>* stored, const StateSet* set = nullptr,
                            ObjectPair pair = {}) noexcept
      : stored_(stored), set_(set), pair_(pair) {}
  /// @brief The number of frames.
  [[nodiscard]] std::size_t size() const noexcept;
  /// @brief The value at frame @p n (unchecked: n < size()).
  [[nodiscard]] V operator[](std::size_t n) const noexcept;
  /// @brief The value at frame @p n. @throws InvalidArgument if n >= size().
  [[nodiscard]] V at(std::size_t n) const {
    HIFES_REQUIRE(n < size(),
                  "frame " + std::to_string(n) + " out of range (" + std::to_string(size()) + " frames)");
    return (*this)[n];
  }
  /// @brief Where the value at frame @p n came from (Observed or Unknown for a derived pair).
  [[nodiscard]] Source source(std::size_t n) const noexcept {
    if (stored_ != nullptr) return stored_->source(n);
    return is_unknown(n) ? Source::Unknown : Source::Observed;
  }
  /// @brief True when the value at @p n is the variable's Unknown.
  [[nodiscard]] bool is_unknown(std::size_t n) const noexcept { return detail::is_unknown_value((*this)[n]); }
  /// @brief True when the value at @p n was filled by a rule (never, for a derived pair).
  [[nodiscard]] bool is_filled(std::size_t n) const noexcept {
    return stored_ != nullptr && stored_->is_filled(n);
  }
  /// @brief True when the values are stored, false when derived.
  [[nodiscard]] bool stored() const noexcept { return stored_ != nullptr; }

 private:
  const Timeline<V>* stored_;
  const StateSet* set_;
  ObjectPair pair_;
};

/// @brief A read-only view of the three state variables of one pair (StateSet::pair()), valid
/// while the StateSet it came from lives where it is (not destroyed, moved or assigned to).
struct PairView {
  ObjectPair pair;                           ///< the two objects
  PairTimelineView<Distance> distance;       ///< S_D per frame
  PairTimelineView<CoMovement> co_movement;  ///< S_C per frame
  PairTimelineView<Hierarchy> hierarchy;     ///< S_H per frame
  /// @brief A view of stored states (a PairStates built by hand, or one a StateSet holds).
  PairView(const PairStates& p) noexcept  // NOLINT(google-explicit-constructor): a view of what it views
      : pair(p.pair), distance(&p.distance), co_movement(&p.co_movement), hierarchy(&p.hierarchy) {}
  /// @brief The derived states of @p p in @p set.
  PairView(const StateSet& set, ObjectPair p) noexcept
      : pair(p), distance(nullptr, &set, p), co_movement(nullptr, &set, p), hierarchy(nullptr, &set, p) {}
  /// @brief True when the pair's values are stored, false when derived from its objects.
  [[nodiscard]] bool stored() const noexcept { return distance.stored(); }
};

namespace detail {
/// The stored pairs of a StateSet: their addresses stay valid while more are stored
/// (StateSet::stored_pair() returns references), and a copy copies every pair.
class PairStore {
 public:
  PairStore() = default;
  PairStore(const PairStore& o) { copy_from(o); }
  PairStore(PairStore&&) noexcept = default;
  PairStore& operator=(const PairStore& o) {
    if (this != &o) {
      pairs_.clear();
      copy_from(o);
    }
    return *this;
  }
  PairStore& operator=(PairStore&&) noexcept = default;
  ~PairStore() = default;
  [[nodiscard]] std::size_t size() const noexcept { return pairs_.size(); }
  PairStates& operator[](std::size_t i) noexcept { return *pairs_[i]; }
  const PairStates& operator[](std::size_t i) const noexcept { return *pairs_[i]; }
  void push_back(PairStates&& p) { pairs_.push_back(std::make_unique<PairStates>(std::move(p))); }

 private:
  void copy_from(const PairStore& o) {
    pairs_.reserve(o.pairs_.size());
    for (const auto& p : o.pairs_) pairs_.push_back(std::make_unique<PairStates>(*p));
  }
  std::vector<std::unique_ptr<PairStates>> pairs_;
};
}  // namespace detail

/// @brief All five state variables of a sequence: per object and per unordered pair.
///
/// Per object every timeline is stored. Per pair only the pairs whose objects come closer than
/// d_near in some frame (compute_raw_states()) and the pairs a rule writes to are stored
/// ("interacting"); every other pair's values are derived from its two objects' states
/// (PairTimelineView), which is what the track gives there and what no rule changes. So a scene
/// of many objects that stay apart costs memory per interacting pair, not per pair, and the
/// values read are the same as if every pair were stored (ObserveOptions::pair_storage).
///
/// Invariants: every timeline has frame_count() values; the stored pairs are listed once each,
/// in pair_index order (stored_at()); the moving velocities are empty (never set) or one list per
/// object.
class StateSet {
 public:
  StateSet() = default;
  /// @brief @p objects objects over the frames at @p times, every value Unknown, no pair stored.
  StateSet(std::size_t objects, std::vector<double> times)
      : times_(std::move(times)), slot_(objects > 1 ? objects * (objects - 1) / 2 : 0, no_slot) {
    objects_.resize(
        objects, ObjectStates{Timeline<Recognizability>(times_.size()), Timeline<Movement>(times_.size())});
  }
  /// @brief The number of objects.
  [[nodiscard]] std::size_t object_count() const noexcept { return objects_.size(); }
  /// @brief The number of frames.
  [[nodiscard]] std::size_t frame_count() const noexcept { return times_.size(); }
  /// @brief The time of every frame (s).
  [[nodiscard]] const std::vector<double>& times() const noexcept { return times_; }
  /// @brief The time of frame @p n (s; unchecked).
  [[nodiscard]] double time(std::size_t n) const noexcept { return times_[n]; }
  /// @brief The first frame whose values are held: those before were released (drop_before();
  /// their times are kept).
  [[nodiscard]] std::size_t first_frame() const noexcept { return first_; }
  /// @brief Releases the values of the frames before @p n (at most frame_count()): an Observer
  /// keeping only the history it may still read. Frame numbers, times and pairs stay; the values
  /// before first_frame() are not to be read.
  void drop_before(std::size_t n) {
    n = std::min(n, times_.size());
    if (n <= first_) return;
    first_ = n;
    for (auto& o : objects_) o.recognizability.drop_before(n), o.movement.drop_before(n);
    for (std::size_t i = 0; i < store_.size(); ++i) {
      store_[i].distance.drop_before(n);
      store_[i].co_movement.drop_before(n);
      store_[i].hierarchy.drop_before(n);
    }
    for (auto& m : moving_) {
      m.erase(m.begin(), std::lower_bound(m.begin(), m.end(), n, [](const MovingVelocity& v, std::size_t f) {
                return v.frame < f;
              }));
    }
  }

  /// @brief The per-object states of @p k. @throws std::out_of_range if k >= object_count().
  [[nodiscard]] ObjectStates& object(ObjectIndex k) { return objects_.at(k); }
  /// @brief The per-object states of @p k. @throws std::out_of_range if k >= object_count().
  [[nodiscard]] const ObjectStates& object(ObjectIndex k) const { return objects_.at(k); }
  /// @brief Every object's states, in object order.
  [[nodiscard]] std::vector<ObjectStates>& objects() noexcept { return objects_; }
  /// @brief Every object's states, in object order.
  [[nodiscard]] const std::vector<ObjectStates>& objects() const noexcept { return objects_; }

  /// @brief The number of unordered pairs, n(n-1)/2.
  [[nodiscard]] std::size_t pair_count() const noexcept { return slot_.size(); }
  /// @brief The states of the pair {a, b}, in either order, stored or derived.
  /// @throws InvalidArgument if a == b; std::out_of_range if either is not an object.
  [[nodiscard]] PairView pair(ObjectIndex a, ObjectIndex b) const { return pair_at(checked_index(a, b)); }
  /// @brief The states of the pair of pair_index() @p index. @throws std::out_of_range beyond pair_count().
  [[nodiscard]] PairView pair_at(std::size_t index) const {
    const std::uint32_t s = slot_.at(index);
    if (s != no_slot) return PairView(store_[s]);
    return PairView(*this, pair_of_index(index));
  }
  /// @brief True when the pair {a, b} is stored (interacting), false when its values are derived.
  [[nodiscard]] bool is_stored(ObjectIndex a, ObjectIndex b) const {
    return slot_.at(checked_index(a, b)) != no_slot;
  }
  /// @brief The stored states of the pair {a, b}, for writing: a derived pair is stored first,
  /// with its derived values. References stay valid as pairs are stored.
  /// @throws InvalidArgument if a == b; std::out_of_range if either is not an object.
  [[nodiscard]] PairStates& stored_pair(ObjectIndex a, ObjectIndex b) {
    const std::size_t index = checked_index(a, b);
    if (slot_[index] == no_slot) store(index);
    return store_[slot_[index]];
  }
  /// @brief The number of stored pairs.
  [[nodiscard]] std::size_t stored_pair_count() const noexcept { return order_.size(); }
  /// @brief The @p i-th stored pair in pair_index order (unchecked: i < stored_pair_count()).
  [[nodiscard]] PairStates& stored_at(std::size_t i) noexcept { return store_[order_[i]]; }
  /// @brief The @p i-th stored pair in pair_index order (unchecked: i < stored_pair_count()).
  [[nodiscard]] const PairStates& stored_at(std::size_t i) const noexcept { return store_[order_[i]]; }

  /// @brief What derived pairs need beyond the objects' states: every object's velocity per frame
  /// (m/s, NaN where unknown), and the S_C threshold e_a and formula (co_movement_of()). Only the
  /// velocities at frames where the object's s_M is observed Yes are kept: S_C needs no other.
  /// Call it after the objects' s_M is observed.
  /// @throws InvalidArgument unless there is one table of frame_count() velocities per object.
  void set_velocities(const std::vector<std::vector<Eigen::Vector3d>>& velocity, double e_a,
                      bool as_printed) {
    HIFES_REQUIRE(velocity.size() == objects_.size(), "expected one velocity table per object (" +
                                                          std::to_string(objects_.size()) + "), got " +
                                                          std::to_string(velocity.size()));
    for (const auto& v : velocity) {
      HIFES_REQUIRE(v.size() == times_.size(), "expected " + std::to_string(times_.size()) +
                                                   " velocities per object, got " + std::to_string(v.size()));
    }
    moving_.assign(objects_.size(), {});
    for (std::size_t k = 0; k < objects_.size(); ++k) {
      for (std::size_t n = 0; n < times_.size(); ++n) {
        if (observed_movement(k, n) == Movement::Yes)
          moving_[k].push_back({static_cast<std::uint32_t>(n), velocity[k][n]});
      }
    }
    e_a_ = e_a;
    as_printed_ = as_printed;
  }
  /// @brief Appends a frame at time @p t (s) with every value Unknown (s_V Unrec), stored pairs
  /// included: for a state built while frames arrive (the Observer's). The caller keeps the
  /// times increasing and sets the new frame's values (and velocities) as compute_raw_states()
  /// would.
  void append_frame(double t) {
    times_.push_back(t);
    for (auto& o : objects_) {
      o.recognizability.append_unknown();
      o.movement.append_unknown();
    }
    for (std::size_t i = 0; i < store_.size(); ++i) {
      store_[i].distance.append_unknown();
      store_[i].co_movement.append_unknown();
      store_[i].hierarchy.append_unknown();
    }
  }
  /// @brief Replaces the velocities of @p k from frame @p from on (set_velocities() for one
  /// object and a last stretch of frames): @p velocity holds frame_count() entries, of which
  /// those from @p from on are read, where s_M is observed Yes.
  /// @throws InvalidArgument unless set_velocities() was called, @p k is an object and
  /// @p velocity has frame_count() entries.
  void set_velocities(ObjectIndex k, std::size_t from, const std::vector<Eigen::Vector3d>& velocity) {
    set_velocities_from(k, from, velocity);
  }
  /// @brief set_velocities(k, from, velocity) from a table of the frames from @p from on.
  void set_velocities(ObjectIndex k, std::size_t from, const detail::FrameVector<Eigen::Vector3d>& velocity) {
    set_velocities_from(k, from, velocity);
  }

 private:
  template <typename Table>
  void set_velocities_from(ObjectIndex k, std::size_t from, const Table& velocity) {
    HIFES_REQUIRE(
        moving_.size() == objects_.size() && k < objects_.size() && velocity.size() == times_.size(),
        "set_velocities(k, from, v): expected set_velocities() first, an object and " +
            std::to_string(times_.size()) + " velocities");
    auto& m = moving_[k];
    m.erase(std::lower_bound(m.begin(), m.end(), from,
                             [](const MovingVelocity& v, std::size_t f) { return v.frame < f; }),
            m.end());
    for (std::size_t n = from; n < times_.size(); ++n) {
      if (observed_movement(k, n) == Movement::Yes) m.push_back({static_cast<std::uint32_t>(n), velocity[n]});
    }
  }

 public:
  /// @brief Takes the velocities of @p k from frame @p from on from @p o (a StateSet of the same
  /// objects and S_C formula, as set_velocities() left them there). @return false, and nothing
  /// changed, when either has no velocities, @p k is not an object of both, or the formulas differ.
  bool copy_velocities_from(const StateSet& o, ObjectIndex k, std::size_t from) {
    if (moving_.size() != objects_.size() || o.moving_.size() != o.objects_.size() || k >= moving_.size() ||
        k >= o.moving_.size() || e_a_ != o.e_a_ || as_printed_ != o.as_printed_)
      return false;
    const auto at = [from](const std::vector<MovingVelocity>& m) {
      return std::lower_bound(m.begin(), m.end(), from,
                              [](const MovingVelocity& v, std::size_t f) { return v.frame < f; });
    };
    auto& m = moving_[k];
    m.erase(at(m), m.end());
    m.insert(m.end(), at(o.moving_[k]), o.moving_[k].end());
    return true;
  }
  /// @brief The velocity of @p k at frame @p n (m/s) where its s_M was observed Yes when
  /// set_velocities() was called; NaN elsewhere (estimate_velocities() gives every frame's).
  [[nodiscard]] Eigen::Vector3d moving_velocity(ObjectIndex k, std::size_t n) const {
    const auto nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    if (k >= moving_.size()) return nan;
    const auto& m = moving_[k];
    const auto it = std::lower_bound(m.begin(), m.end(), n,
                                     [](const MovingVelocity& v, std::size_t f) { return v.frame < f; });
    return it != m.end() && it->frame == n ? it->velocity : nan;
  }

  /// @brief Equal times, and every value and its source equal, for objects and every pair
  /// (stored or derived alike).
  friend bool operator==(const StateSet& a, const StateSet& b) {
    if (a.times_ != b.times_ || a.first_ != b.first_ || a.objects_ != b.objects_ ||
        a.slot_.size() != b.slot_.size())
      return false;
    for (std::size_t i = 0; i < a.slot_.size(); ++i) {
      const PairView pa = a.pair_at(i), pb = b.pair_at(i);
      for (std::size_t n = a.first_; n < a.times_.size(); ++n) {
        if (pa.distance[n] != pb.distance[n] || pa.distance.source(n) != pb.distance.source(n) ||
            pa.co_movement[n] != pb.co_movement[n] || pa.co_movement.source(n) != pb.co_movement.source(n) ||
            pa.hierarchy[n] != pb.hierarchy[n] || pa.hierarchy.source(n) != pb.hierarchy.source(n))
          return false;
      }
    }
    return true;
  }
  /// @brief Not operator==.
  friend bool operator!=(const StateSet& a, const StateSet& b) { return !(a == b); }

 private:
  template <typename V>
  friend class PairTimelineView;
  static constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();

  std::size_t checked_index(ObjectIndex a, ObjectIndex b) const {
    const ObjectPair p = ObjectPair::of(a, b);
    if (p.second >= objects_.size())
      throw std::out_of_range("object " + std::to_string(p.second) + " of a pair out of range (" +
                              std::to_string(objects_.size()) + " objects)");
    return pair_index(p, objects_.size());
  }
  ObjectPair pair_of_index(std::size_t index) const noexcept {
    // Row a (the pairs {a, b > a}) starts at a (2 no - a - 1) / 2: the largest such start <= index.
    const std::size_t no = objects_.size();
    const auto start = [no](std::size_t a) { return a * (2 * no - a - 1) / 2; };
    const double m = static_cast<double>(2 * no - 1);
    const double guess = (m - std::sqrt(std::max(0.0, m * m - 8.0 * static_cast<double>(index)))) / 2.0;
    ObjectIndex a =
        std::min<std::size_t>(static_cast<std::size_t>(std::max(0.0, guess)), no > 1 ? no - 2 : 0);
    while (a > 0 && start(a) > index) --a;
    while (a + 2 < no && start(a + 1) <= index) ++a;
    return ObjectPair{a, a + 1 + (index - start(a))};
  }
  // Derived values (PairTimelineView): what compute_raw_states() gives a pair never Near.
  bool both_seen(ObjectPair p, std::size_t n) const noexcept {
    return objects_[p.first].recognizability[n] == Recognizability::Rec &&
           objects_[p.second].recognizability[n] == Recognizability::Rec;
  }
  Movement observed_movement(ObjectIndex k, std::size_t n) const noexcept {
    const auto& m = objects_[k].movement;
    return m.source(n) == Source::Observed ? m[n] : Movement::Unknown;
  }
  CoMovement derived_co_movement(ObjectPair p, std::size_t n) const noexcept {
    if (moving_.empty()) return CoMovement::Unknown;  // a StateSet built by hand, without velocities
    const Movement m0 = observed_movement(p.first, n), m1 = observed_movement(p.second, n);
    if (m0 != Movement::Yes || m1 != Movement::Yes)  // the formula without the velocities
      return detail::co_movement_rule(m0, m1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), e_a_,
                                      as_printed_);
    return detail::co_movement_rule(m0, m1, moving_velocity(p.first, n), moving_velocity(p.second, n), e_a_,
                                    as_printed_);
  }
  void store(std::size_t index) {
    const ObjectPair p = pair_of_index(index);
    const std::size_t nf = times_.size();
    PairStates ps{p, Timeline<Distance>(first_, nf), Timeline<CoMovement>(first_, nf),
                  Timeline<Hierarchy>(first_, nf)};
    const PairView derived(*this, p);
    for (std::size_t n = first_; n < nf; ++n) {
      ps.distance.observe(n, derived.distance[n]);
      ps.co_movement.observe(n, derived.co_movement[n]);
      ps.hierarchy.observe(n, derived.hierarchy[n]);
    }
    HIFES_REQUIRE(store_.size() < no_slot, "too many stored pairs");
    slot_[index] = static_cast<std::uint32_t>(store_.size());
    store_.push_back(std::move(ps));
    const auto at = std::lower_bound(
        order_.begin(), order_.end(), index,
        [this](std::uint32_t s, std::size_t i) { return pair_index(store_[s].pair, objects_.size()) < i; });
    order_.insert(at, slot_[index]);
  }

  std::vector<double> times_;
  std::size_t first_ = 0;  // the first frame whose values are held (drop_before())
  std::vector<ObjectStates> objects_;
  std::vector<std::uint32_t> slot_;   // per pair_index: its index in store_, or no_slot (derived)
  detail::PairStore store_;           // the stored pairs, in the order they were stored
  std::vector<std::uint32_t> order_;  // indices into store_, in pair_index order
  struct MovingVelocity {
    std::uint32_t frame;
    Eigen::Vector3d velocity;
  };
  std::vector<std::vector<MovingVelocity>> moving_;  // per object, where s_M is observed Yes: for derived S_C
  double e_a_ = 0.10;
  bool as_printed_ = false;
};

template <typename V>
std::size_t PairTimelineView<V>::size() const noexcept {
  return stored_ != nullptr ? stored_->size() : set_ != nullptr ? set_->frame_count() : 0;
}

template <typename V>
V PairTimelineView<V>::operator[](std::size_t n) const noexcept {
  if (stored_ != nullptr) return (*stored_)[n];
  if constexpr (std::is_same_v<V, Distance>) {
    return set_->both_seen(pair_, n) ? Distance::Far : Distance::Unknown;
  } else if constexpr (std::is_same_v<V, Hierarchy>) {
    return set_->both_seen(pair_, n) ? Hierarchy::independent() : Hierarchy::unknown();
  } else {
    static_assert(std::is_same_v<V, CoMovement>, "a pair's state variables are S_D, S_C and S_H");
    return set_->derived_co_movement(pair_, n);
  }
}

}  // namespace hifes
