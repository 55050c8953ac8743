// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The event extractors of the paper's Sec. IV-B: Eq. 1 (start, stop), Eq. 2 (LOAD, put on)
/// and Eq. 3 (BOX, put into).

#include <hifes/detail/extern_template.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/infer/state_variables.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <tuple>
#include <vector>

namespace hifes {

/// @brief The kind of an event.
enum class EventType : std::uint8_t { Start, Stop, Load, Box };

/// @brief The name of an EventType as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(EventType t) noexcept {
  switch (t) {
    case EventType::Start: return "start";
    case EventType::Stop: return "stop";
    case EventType::Load: return "load";
    case EventType::Box: return "box";
  }
  return "?";
}

/// @brief An event at a frame: @c object starts, stops, is put on (Load) or into (Box) @c other.
struct Event {
  EventType type = EventType::Start;  ///< start, stop, put on (Load) or put into (Box)
  ObjectIndex object = 0;             ///< the object that started, stopped, or was put
  std::optional<ObjectIndex> other;   ///< the object below (Load) or around (Box); none for start/stop
  std::size_t frame = 0;  ///< the frame of the event (for Load and Box: the frame the object stopped)
  double time = 0.0;      ///< the time of that frame (s)

  /// @brief Equal type, objects and frame (the time follows from the frame).
  friend bool operator==(const Event& a, const Event& b) {
    return a.type == b.type && a.object == b.object && a.other == b.other && a.frame == b.frame;
  }
};

/// @brief Eq. 1: T_start = { T_n | s_M(T_{n-1}) = No, s_M(T_n) = Yes }.
[[nodiscard]] HIFES_INLINE std::vector<std::size_t> start_frames(const Timeline<Movement>& m)
#if HIFES_BODIES
{
  std::vector<std::size_t> out;
  for (std::size_t n = 1; n < m.size(); ++n) {
    if (m[n - 1] == Movement::No && m[n] == Movement::Yes) out.push_back(n);
  }
  return out;
}
#else
    ;
#endif

/// @brief Eq. 1 for stops: T_stop = { T_n | s_M(T_{n-1}) = Yes, s_M(T_n) = No }.
[[nodiscard]] HIFES_INLINE std::vector<std::size_t> stop_frames(const Timeline<Movement>& m)
#if HIFES_BODIES
{
  std::vector<std::size_t> out;
  for (std::size_t n = 1; n < m.size(); ++n) {
    if (m[n - 1] == Movement::Yes && m[n] == Movement::No) out.push_back(n);
  }
  return out;
}
#else
    ;
#endif

namespace detail {
/// Raises @p reach (if not null) to frame @p n: the reach of a computation is the last frame it
/// reads, frame_count() when it would read on past the last frame (Observer: a result is final
/// when everything it read is).
inline void read_up_to(std::size_t* reach, std::size_t n) noexcept {
  if (reach != nullptr && n > *reach) *reach = n;
}
}  // namespace detail

/// @brief Eq. 2 for one pair at a stop frame n of k: S_D(n) = Near, S_H(n) = One-way(k) and
/// S_C(n-1) != Yes (k put ON j).
/// With @p at, S_D and S_H are read at frame @p at instead (see judged_frame()).
[[nodiscard]] HIFES_INLINE bool is_load(const PairView& p, ObjectIndex k, std::size_t n,
                                        std::optional<std::size_t> at = std::nullopt)
#if HIFES_BODIES
{
  const std::size_t m = at.value_or(n);
  return n >= 1 && p.distance[m] == Distance::Near && p.hierarchy[m].is_one_way(k) &&
         p.co_movement[n - 1] != CoMovement::Yes;
}
#else
    ;
#endif

/// @brief The frame at which a stop at @p n is judged for pair @p p: @p n, or, where S_D or S_H
/// is Unknown there (a missed frame), the first frame within gap_max where both are known
/// again (A2: a miss is short); @p n if there is none.
/// With @p reach (not null), raised to the last frame read (frame_count() if the reading would
/// go on past the last frame: the answer may change as frames are added).
[[nodiscard]] HIFES_INLINE std::size_t judged_frame(const StateSet& st, const PairView& p, std::size_t n,
                                                    double gap_max, std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto known = [&](std::size_t m) {
    return p.distance[m] != Distance::Unknown && p.hierarchy[m] != Hierarchy::unknown();
  };
  std::size_t m = n;
  for (; m < st.frame_count() && st.time(m) - st.time(n) <= gap_max; ++m) {
    if (known(m)) {
      detail::read_up_to(reach, m);
      return m;
    }
  }
  detail::read_up_to(reach, m);  // the first frame past gap_max, or frame_count()
  return n;
}
#else
    ;
#endif

/// @brief Extensions::late_hiding: for a stop of @p k at @p n judged at @p at where the pair is
/// Near and both are seen (S_H Independent), the first frame within gap_max of @p n, while @p k
/// stays at rest (s_M not Yes), at which the pair is Near and One-way: k came to rest on or in
/// the other just after its speed fell below v_thr (a slow, careful placing), and the hiding
/// began there. nullopt if there is none. @p reach as judged_frame().
[[nodiscard]] HIFES_INLINE std::optional<std::size_t> late_hiding(const StateSet& st, const PairView& p,
                                                                  ObjectIndex k, std::size_t n,
                                                                  std::size_t at, double gap_max,
                                                                  std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  if (p.distance[at] != Distance::Near || p.hierarchy[at] != Hierarchy::independent()) return std::nullopt;
  const auto& mk = st.object(k).movement;
  std::size_t m = at + 1;
  for (; m < st.frame_count() && st.time(m) - st.time(n) <= gap_max && mk[m] != Movement::Yes; ++m) {
    if (p.distance[m] == Distance::Near && p.hierarchy[m].is_one_way()) {
      detail::read_up_to(reach, m);
      return m;
    }
  }
  detail::read_up_to(reach, m);  // the first frame past the window, k's next motion, or frame_count()
  return std::nullopt;
}
#else
    ;
#endif

/// @brief Eq. 3 for one pair at a stop frame n of k: S_D(n) = Near, S_H(n) = One-way(the other)
/// and S_C(n-1) != Yes (k put INTO the other).
/// With @p at, S_D and S_H are read at frame @p at instead (see judged_frame()).
[[nodiscard]] HIFES_INLINE bool is_box(const PairView& p, ObjectIndex k, std::size_t n,
                                       std::optional<std::size_t> at = std::nullopt)
#if HIFES_BODIES
{
  const std::size_t m = at.value_or(n);
  return n >= 1 && p.distance[m] == Distance::Near && p.hierarchy[m].is_one_way(p.pair.other(k)) &&
         p.co_movement[n - 1] != CoMovement::Yes;
}
#else
    ;
#endif

namespace detail {
/// The median position of k over the frames from @p from on (at most 15) in which it is seen
/// and still: where it comes to rest.
HIFES_INLINE std::optional<Eigen::Vector3d> rest_position_from(const InferenceState& s, ObjectIndex k,
                                                               std::size_t from, std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto& m = s.states.object(k).movement;
  std::vector<double> x, y, z;
  std::size_t n = from;
  for (; n < s.frame_count() && m[n] == Movement::No && x.size() < 15; ++n) {
    if (!s.rec(k, n)) continue;
    x.push_back(s.position[k][n].x()), y.push_back(s.position[k][n].y()), z.push_back(s.position[k][n].z());
  }
  read_up_to(reach, x.size() < 15 ? n : n - 1);  // n: the frame that ended it, or frame_count()
  if (x.empty()) return std::nullopt;
  const auto med = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return Eigen::Vector3d(med(x), med(y), med(z));
}
#else
    ;
#endif

/// Confirmation of a visible support by what follows: the next time j moves after frame @p m,
/// more than a_disp, k moves with it from its start (no start of its own before j's), co-moving
/// (S_C = Yes where both move) and keeping its offset to j within a_disp / 2 wherever both are
/// seen: k rode on j, as on a tray.
HIFES_INLINE bool carried_on(const InferenceState& s, ObjectIndex k, ObjectIndex j, std::size_t m,
                             std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const std::size_t nf = s.frame_count();
  const auto& mj = s.states.object(j).movement;
  const auto& mk = s.states.object(k).movement;
  const auto& sc = s.states.pair(k, j).co_movement;
  std::size_t f = m;
  while (f < nf && mj[f] != Movement::Yes) {
    if (mk[f] == Movement::Yes && f + 1 < nf && mj[f + 1] != Movement::Yes) {
      read_up_to(reach, f + 1);
      return false;  // k moved on its own first
    }
    ++f;
  }
  read_up_to(reach, f);
  if (f == nf || !(s.rec(k, m) && s.rec(j, m))) return false;
  const Eigen::Vector3d off0 = s.position[k][m] - s.position[j][m];
  int together = 0;
  double moved = 0.0;
  std::size_t t = f;
  for (; t < nf && mj[t] != Movement::No; ++t) {
    if (!(s.rec(k, t) && s.rec(j, t))) continue;
    if ((s.position[k][t] - s.position[j][t] - off0).norm() > 0.5 * s.params.a_disp) {
      read_up_to(reach, t);
      return false;
    }
    together += sc[t] == CoMovement::Yes;
    moved = std::max(moved, (s.position[j][t] - s.position[j][m]).norm());
  }
  read_up_to(reach, t);
  return together >= 3 && moved > s.params.a_disp;
}
#else
    ;
#endif

/// Visible support (Extensions::visible_support): k, coming to rest at stop n, rests on top of
/// j while both are seen: Near, its centre within d_near / 2 of j's sideways and at least
/// support_gap above j's, and it rose by at least support_gap from where it rested before
/// (a put-on from j's level) or j rests higher than k did before (a put-on from below), or, put
/// on from above, the two are then carried together (carried_on()). Both at rest: the medians
/// of their still, seen frames from n on. Not when k already rested so on j before this motion
/// began (@p before).
HIFES_INLINE bool is_support(const InferenceState& s, ObjectIndex k, ObjectIndex j, std::size_t n,
                             std::size_t before, std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto& p = s.states.pair(k, j);
  if (n < 1 || p.co_movement[n - 1] == CoMovement::Yes) return false;
  // judged where both are seen: at n, or (a missed frame) the first such frame within gap_max
  std::size_t m = n;
  while (m < s.frame_count() && !(s.rec(k, m) && s.rec(j, m)) &&
         s.states.time(m) - s.states.time(n) <= s.params.gap_max)
    ++m;
  read_up_to(reach, m);
  if (m == s.frame_count() || !(s.rec(k, m) && s.rec(j, m)) || (m != n && !s.ext.judged_frame)) return false;
  if (p.distance[m] != Distance::Near || p.hierarchy[m].is_one_way()) return false;
  const auto pk = rest_position_from(s, k, m, reach), pj = rest_position_from(s, j, m, reach);
  if (!pk || !pj) return false;
  const double gap = s.params.support_gap;
  const auto on_top = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - b).head<2>().norm() < 0.5 * s.params.d_near && a.z() - b.z() >= gap &&
           (a - b).norm() < s.params.d_near;
  };
  if (!on_top(*pk, *pj)) return false;
  if (s.rec(k, before) && s.rec(j, before) && on_top(s.position[k][before], s.position[j][before]))
    return false;
  const auto was = rest_height_before(s, k, n);
  if (was && (pk->z() - *was >= gap || pj->z() > *was + gap)) return true;
  return carried_on(s, k, j, m, reach);
}
#else
    ;
#endif

/// The first frame classify_stop(s, k, @p n) reads (not before s.first_frame()): the frame before
/// k's motion that ends at n began, and where k rested before it.
HIFES_INLINE std::size_t stop_reads_from(const InferenceState& s, ObjectIndex k, std::size_t n)
#if HIFES_BODIES
{
  const auto& m = s.states.object(k).movement;
  const std::size_t lo = s.first_frame();
  std::size_t began = std::min(n, s.frame_count());
  while (began > lo && m[began - 1] != Movement::No) --began;
  return std::min(began > 0 ? began - 1 : 0, rest_reads_from(s, k, n));
}
#else
    ;
#endif

/// What a stop is besides a stop: put on (Eq. 2) or into (Eq. 3) another object.
struct StopKind {
  std::optional<ObjectIndex> load, box;  ///< the object k was put on / into, if any
};

/// The stop of k at frame n, classified as extract_events() does; with @p reach (not null),
/// raised to the last frame the classification reads (frame_count() if it would read on past the
/// last frame). Everything it reads lies in [before k's motion, reach].
HIFES_INLINE StopKind classify_stop(const InferenceState& s, ObjectIndex k, std::size_t n,
                                    std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  read_up_to(reach, n);
  const std::size_t no = s.object_count();
  const auto& m = s.states.object(k).movement;
  // The frame before k's motion that ends here began (for partial occlusion, below).
  std::size_t began = n;
  while (began > 0 && m[began - 1] != Movement::No) --began;
  const std::size_t before = began > 0 ? began - 1 : 0;
  std::optional<ObjectIndex> load, box, support;
  double best_load = 0.0, best_box = 0.0, best_support = 0.0;
  for (ObjectIndex j = 0; j < no; ++j) {
    // A pair that is not stored never comes within d_near: no LOAD, BOX or support.
    if (j == k || !s.states.is_stored(k, j)) continue;
    const auto& pj = s.states.pair(k, j);
    std::optional<std::size_t> at =
        s.ext.judged_frame
            ? std::optional<std::size_t>(judged_frame(s.states, pj, n, s.params.gap_max, reach))
            : std::nullopt;
    if (s.ext.late_hiding)
      if (const auto late = late_hiding(s.states, pj, k, n, at.value_or(n), s.params.gap_max, reach))
        at = late;
    const double d = s.has_estimates() ? (s.estimate(k, n) - s.estimate(j, n)).norm() : 0.0;
    // A One-way seen through partial occlusion (both recognized) is a put-on or put-into only
    // if the pair was not already so before k's motion began: two objects carried together,
    // one partly hiding the other, and set down, are not put onto or into each other again.
    const std::size_t jm = at.value_or(n);
    const bool partial = pj.hierarchy.source(jm) == Source::Observed;
    const bool was = partial && pj.hierarchy[before] == pj.hierarchy[jm];
    if (!was && is_load(pj, k, n, at) && (!load || d < best_load)) load = j, best_load = d;
    // Put on an object that stays visible (no occlusion to see): the resting heights tell.
    if (s.ext.visible_support && detail::is_support(s, k, j, n, before, reach) &&
        (!support || d < best_support)) {
      support = j, best_support = d;
    }
    if (!was && is_box(pj, k, n, at) && (!box || d < best_box)) box = j, best_box = d;
  }
  if (!load && !box) load = support;
  return {load, box};
}
#else
    ;
#endif
}  // namespace detail

namespace detail {
/// The events an Observer's last evaluation found, with the last frame each one's decision read
/// (what extract_events_from() keeps from one evaluation to the next).
struct EventCache {
  std::vector<Event> events;  ///< as extract_events() gives them
  std::vector<std::size_t>
      reach;  ///< per event: the last frame it read (classify_stop(); a start: its frame)
};

/// extract_events() of @p s, where @p s holds before frame @p from what the state that @p cache
/// was extracted from holds there (the Observer's evaluations: the frames before the knowledge's
/// start are final): the cached events that read only frames before @p from are kept, the others
/// found anew (the transitions from @p from on, and the stops before it whose classification
/// read on past it). @p cache then holds these events. @p from = 0: all found anew.
/// Why a kept event is right: a start or stop at n < from reads s_M at n - 1 and n; a LOAD or BOX,
/// the stored pairs' values and the estimates up to its reach; and a pair stored since was never
/// Near before from, which every LOAD, BOX and support needs at a frame it reads.
/// @p object_from (if not null): per object, a frame at or before @p from before which its s_M is
/// final (Settled::reset: an open unseen run K4 fills whole when it ends): its transitions are
/// found anew from there, and a stop of an object stored with it is classified anew if it read
/// from there on.
HIFES_INLINE std::vector<Event> extract_events_from(const InferenceState& s, EventCache& cache,
                                                    std::size_t from,
                                                    const std::vector<std::size_t>* object_from = nullptr)
#if HIFES_BODIES
{
  const std::size_t no = s.object_count();
  if (object_from != nullptr && object_from->size() != no) object_from = nullptr;
  // own[k]: k's transitions before it kept; keep[k]: k's stops that read only frames before it kept
  std::vector<std::size_t> own(no, from), keep(no, from);
  if (object_from != nullptr) {
    for (ObjectIndex k = 0; k < no; ++k) own[k] = keep[k] = std::min(from, (*object_from)[k]);
    for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
      const auto [a, b] = s.states.stored_at(i).pair;
      keep[a] = std::min(keep[a], own[b]);
      keep[b] = std::min(keep[b], own[a]);
    }
  }
  std::vector<Event> kept, found;
  std::vector<std::size_t> kept_reach, found_reach;
  const auto stop = [&](ObjectIndex k, std::size_t n) {
    const double t = s.states.time(n);
    std::size_t reach = n;
    const StopKind kind = classify_stop(s, k, n, &reach);
    found.push_back({EventType::Stop, k, std::nullopt, n, t});
    if (kind.load) found.push_back({EventType::Load, k, kind.load, n, t});
    if (kind.box) found.push_back({EventType::Box, k, kind.box, n, t});
    found_reach.resize(found.size(), reach);
  };
  if (from > 0 && cache.reach.size() == cache.events.size()) {
    for (std::size_t i = 0; i < cache.events.size(); ++i) {
      const Event& e = cache.events[i];
      if (e.frame >= own[e.object]) continue;  // found anew below
      if (cache.reach[i] < (e.type == EventType::Start ? own[e.object] : keep[e.object])) {
        kept.push_back(e);
        kept_reach.push_back(cache.reach[i]);
      } else if (e.type == EventType::Stop) {
        stop(e.object, e.frame);  // classified anew, with its LOAD or BOX
      }
    }
  } else {
    std::fill(own.begin(), own.end(), 0);
  }
  for (ObjectIndex k = 0; k < s.object_count(); ++k) {
    const auto& m = s.states.object(k).movement;
    for (std::size_t n = std::max<std::size_t>(own[k], 1); n < m.size(); ++n) {
      if (m[n - 1] == Movement::No && m[n] == Movement::Yes) {
        found.push_back({EventType::Start, k, std::nullopt, n, s.states.time(n)});
        found_reach.push_back(n);
      } else if (m[n - 1] == Movement::Yes && m[n] == Movement::No) {
        stop(k, n);
      }
    }
  }
  // Sorted by frame, type, object: a unique key (one transition per object and frame, one LOAD
  // and one BOX per stop), so the order is extract_events()'s.
  const auto before = [](const Event& a, const Event& b) {
    return std::tie(a.frame, a.type, a.object) < std::tie(b.frame, b.type, b.object);
  };
  std::vector<std::size_t> order(found.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return before(found[a], found[b]); });
  std::vector<Event> out;
  out.reserve(kept.size() + found.size());
  cache.reach.clear();
  cache.reach.reserve(out.capacity());
  std::size_t i = 0;
  for (const std::size_t j : order) {
    while (i < kept.size() && before(kept[i], found[j])) {
      out.push_back(kept[i]);
      cache.reach.push_back(kept_reach[i++]);
    }
    out.push_back(found[j]);
    cache.reach.push_back(found_reach[j]);
  }
  for (; i < kept.size(); ++i) {
    out.push_back(kept[i]);
    cache.reach.push_back(kept_reach[i]);
  }
  cache.events = out;
  return out;
}
#else
    ;
#endif
}  // namespace detail

/// @brief All events of a state after the knowledge passes, sorted by frame, then type, then object.
///
/// For N objects a stop of k is a LOAD onto the nearest j (by estimate) that satisfies Eq. 2, and
/// a BOX into the nearest j that satisfies Eq. 3: the one object hiding k (an object has at most
/// one occluder), or one seen to hide k partly (raw One-way from partial occlusion). With
/// Extensions::judged_frame both are read, where the stop frame's S_D or S_H is Unknown, at the
/// first frame within gap_max where both are known. A stop that is a LOAD or a BOX is reported
/// both as the stop and as that event.
/// @pre estimate_positions() has run on @p s (run_knowledge() does it).
[[nodiscard]] HIFES_INLINE std::vector<Event> extract_events(const InferenceState& s)
#if HIFES_BODIES
{
  detail::EventCache none;
  return detail::extract_events_from(s, none, 0);
}
#else
    ;
#endif

}  // namespace hifes
