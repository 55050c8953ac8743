// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The event extractors of the paper's Sec. IV-B: Eq. 1 (start, stop), Eq. 2 (LOAD, put on)
/// and Eq. 3 (BOX, put into).

#include <hifes/knowledge.hpp>
#include <hifes/state_variables.hpp>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <tuple>
#include <vector>

namespace hifes {

/// @brief The kind of an event.
enum class EventType : std::uint8_t { Start, Stop, Load, Box };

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
  EventType type = EventType::Start;
  ObjectIndex object = 0;
  std::optional<ObjectIndex> other;  ///< the object below (Load) or around (Box); none for start/stop
  std::size_t frame = 0;
  double time = 0.0;

  friend bool operator==(const Event& a, const Event& b) {
    return a.type == b.type && a.object == b.object && a.other == b.other && a.frame == b.frame;
  }
};

/// @brief Eq. 1: T_start = { T_n | s_M(T_{n-1}) = No, s_M(T_n) = Yes }.
[[nodiscard]] inline std::vector<std::size_t> start_frames(const Timeline<Movement>& m) {
  std::vector<std::size_t> out;
  for (std::size_t n = 1; n < m.size(); ++n) {
    if (m[n - 1] == Movement::No && m[n] == Movement::Yes) out.push_back(n);
  }
  return out;
}

/// @brief Eq. 1 for stops: T_stop = { T_n | s_M(T_{n-1}) = Yes, s_M(T_n) = No }.
[[nodiscard]] inline std::vector<std::size_t> stop_frames(const Timeline<Movement>& m) {
  std::vector<std::size_t> out;
  for (std::size_t n = 1; n < m.size(); ++n) {
    if (m[n - 1] == Movement::Yes && m[n] == Movement::No) out.push_back(n);
  }
  return out;
}

/// @brief Eq. 2 for one pair at a stop frame n of k: S_D(n) = Near, S_H(n) = One-way(k) and
/// S_C(n-1) != Yes (k put ON j).
/// With @p at, S_D and S_H are read at frame @p at instead (see judged_frame()).
[[nodiscard]] inline bool is_load(const PairStates& p, ObjectIndex k, std::size_t n, std::optional<std::size_t> at = std::nullopt) {
  const std::size_t m = at.value_or(n);
  return n >= 1 && p.distance[m] == Distance::Near && p.hierarchy[m].is_one_way(k) && p.co_movement[n - 1] != CoMovement::Yes;
}

/// @brief The frame at which a stop at @p n is judged for pair @p p: @p n, or, where S_D or S_H
/// is Unknown there (a missed frame), the first frame within gap_max where both are known
/// again (A2: a miss is short); @p n if there is none.
[[nodiscard]] inline std::size_t judged_frame(const StateSet& st, const PairStates& p, std::size_t n, double gap_max) {
  const auto known = [&](std::size_t m) { return p.distance[m] != Distance::Unknown && p.hierarchy[m] != Hierarchy::unknown(); };
  for (std::size_t m = n; m < st.frame_count() && st.time(m) - st.time(n) <= gap_max; ++m) {
    if (known(m)) return m;
  }
  return n;
}

/// @brief Eq. 3 for one pair at a stop frame n of k: S_D(n) = Near, S_H(n) = One-way(the other)
/// and S_C(n-1) != Yes (k put INTO the other).
/// With @p at, S_D and S_H are read at frame @p at instead (see judged_frame()).
[[nodiscard]] inline bool is_box(const PairStates& p, ObjectIndex k, std::size_t n, std::optional<std::size_t> at = std::nullopt) {
  const std::size_t m = at.value_or(n);
  return n >= 1 && p.distance[m] == Distance::Near && p.hierarchy[m].is_one_way(p.pair.other(k)) &&
         p.co_movement[n - 1] != CoMovement::Yes;
}

/// @brief All events of a state after the knowledge passes, sorted by frame, then type, then object.
///
/// For N objects a stop of k is a LOAD onto the nearest j (by estimate) that satisfies Eq. 2, and
/// a BOX into the nearest j that satisfies Eq. 3: the one object hiding k (an object has at most
/// one occluder), or one seen to hide k partly (raw One-way from partial occlusion). With
/// Extensions::judged_frame both are read, where the stop frame's S_D or S_H is Unknown, at the
/// first frame within gap_max where both are known. A stop that is a LOAD or a BOX is reported
/// both as the stop and as that event.
/// @pre estimate_positions() has run on @p s (run_knowledge() does it).
[[nodiscard]] inline std::vector<Event> extract_events(const InferenceState& s) {
  std::vector<Event> out;
  const std::size_t no = s.object_count();
  for (ObjectIndex k = 0; k < no; ++k) {
    const auto& m = s.states.object(k).movement;
    for (std::size_t n : start_frames(m)) out.push_back({EventType::Start, k, std::nullopt, n, s.states.time(n)});
    for (std::size_t n : stop_frames(m)) {
      out.push_back({EventType::Stop, k, std::nullopt, n, s.states.time(n)});
      // The frame before k's motion that ends here began (for partial occlusion, below).
      std::size_t began = n;
      while (began > 0 && m[began - 1] != Movement::No) --began;
      const std::size_t before = began > 0 ? began - 1 : 0;
      std::optional<ObjectIndex> load, box;
      double best_load = 0.0, best_box = 0.0;
      for (ObjectIndex j = 0; j < no; ++j) {
        if (j == k) continue;
        const auto& pj = s.states.pair(k, j);
        const std::optional<std::size_t> at =
            s.ext.judged_frame ? std::optional<std::size_t>(judged_frame(s.states, pj, n, s.params.gap_max)) : std::nullopt;
        const double d = s.estimate.empty() ? 0.0 : (s.estimate[k][n] - s.estimate[j][n]).norm();
        // A One-way seen through partial occlusion (both recognized) is a put-on or put-into only
        // if the pair was not already so before k's motion began: two objects carried together,
        // one partly hiding the other, and set down, are not put onto or into each other again.
        const std::size_t jm = at.value_or(n);
        const bool partial = pj.hierarchy.source(jm) == Source::Observed;
        const bool was = partial && pj.hierarchy[before] == pj.hierarchy[jm];
        if (!was && is_load(pj, k, n, at) && (!load || d < best_load)) load = j, best_load = d;
        if (!was && is_box(pj, k, n, at) && (!box || d < best_box)) box = j, best_box = d;
      }
      if (load) out.push_back({EventType::Load, k, load, n, s.states.time(n)});
      if (box) out.push_back({EventType::Box, k, box, n, s.states.time(n)});
    }
  }
  std::sort(out.begin(), out.end(), [](const Event& a, const Event& b) {
    return std::tie(a.frame, a.type, a.object) < std::tie(b.frame, b.type, b.object);
  });
  return out;
}

}  // namespace hifes
