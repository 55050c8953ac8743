// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief Task goals (at, on, in) and object usages (as-mat?, as-storage?, as-tray?, as-container?)
/// from the events, the final state and the place regions (paper Sec. III-A, V-B).

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/infer/events.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hifes {

/// @brief on (put on, Eq. 2) or in (put into, Eq. 3).
enum class RelationKind : std::uint8_t { On, In };

/// @brief "object is on/in carrier" from start_frame until end_frame (exclusive; none = the end).
struct Relation {
  RelationKind kind = RelationKind::On;  ///< on (a LOAD) or in (a BOX)
  ObjectIndex object = 0;                ///< the object put on or into the carrier
  ObjectIndex carrier = 0;               ///< the object below (On) or around (In)
  std::size_t start_frame = 0;           ///< the frame of the LOAD or BOX event
  std::optional<std::size_t>
      end_frame;  ///< the first frame the relation no longer holds (the object taken off or out), if any
  /// First frame at which the carrier moved with the object riding (S_C = Yes), if any.
  std::optional<std::size_t> carried_frame;
  /// Ended within gap_max of its start: a missed detection (A2), not a state change. It shows
  /// no usage.
  bool transient = false;
  /// Held from the first frame: the object was hidden in the carrier from the start (K6) and
  /// seen coming out of it (it came out above the carrier's centre); ends at that sighting.
  bool initial = false;
  /// The carrier was moved over the object (a cup turned over a ball, a cone slid over a toy):
  /// an In relation from a LOAD of the carrier; it shows as-storage as a put-into does (the
  /// container held the object); see Parameters::cover_rise and cover_fit.
  bool covered = false;
  /// For a covered relation: how far (m) above its previous resting height the carrier came to rest.
  double rise = 0.0;
};

/// @brief The four usages; PDDL spells them without '?': as-mat, as-storage, as-tray, as-container.
enum class UsageKind : std::uint8_t { Mat, Storage, Tray, Container };

/// @brief The name of an UsageKind as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(UsageKind u) noexcept {
  switch (u) {
    case UsageKind::Mat: return "as-mat";
    case UsageKind::Storage: return "as-storage";
    case UsageKind::Tray: return "as-tray";
    case UsageKind::Container: return "as-container";
  }
  return "?";
}

/// @brief A learned usage of an object, with the relation that showed it.
struct Usage {
  UsageKind kind = UsageKind::Mat;  ///< what the object was used as
  ObjectIndex object = 0;           ///< the object
  std::size_t relation = 0;         ///< index into LearnedTask::relations
  std::size_t frame = 0;            ///< the frame that showed it (the event, or the first carried frame)
};

/// @brief at / on / in.
enum class GoalKind : std::uint8_t { At, On, In };

/// @brief A goal fact: (at object place), (on object other) or (in object other).
struct Goal {
  GoalKind kind = GoalKind::At;         ///< at a place, on an object, or in an object
  ObjectIndex object = 0;               ///< the object the goal is about
  std::optional<ObjectIndex> other;     ///< for on / in
  std::string place;                    ///< for at
  std::optional<std::size_t> relation;  ///< for on / in: index into LearnedTask::relations
};

/// @brief What a demonstration teaches: relations over time, the goal, and the usages.
struct LearnedTask {
  std::vector<Relation> relations;  ///< every relation that began, in the order of their LOAD and BOX events
  std::vector<Goal>
      goals;  ///< the goal facts: the relations that hold at the end, and the places of the rest
  std::vector<Usage> usages;  ///< what objects were used as (mat, storage, tray, container)
  /// Objects at the end that no place contains and nothing carries (no at goal for them).
  std::vector<ObjectIndex> unplaced;
};

namespace detail {

// Does o, moving at n while S_C != Yes, move away from carrier c in that motion (the offset
// between their estimates changes by more than a_disp before o stops)? A flicker of S_C while
// the two move as one (both seen, velocities near v_thr) does not end a relation.
// Sets @p motion_end to the frame the motion ends at when it does not (so the caller skips it).
// @p reach (not null) is raised to the last frame read (detail::read_up_to()).
HIFES_INLINE bool moves_away(const InferenceState& s, ObjectIndex o, ObjectIndex c, std::size_t n,
                             std::size_t& motion_end, std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto& mo = s.states.object(o).movement;
  const Eigen::Vector3d off0 = s.estimate(o, n - 1) - s.estimate(c, n - 1);
  std::size_t m = n;
  for (; m < s.frame_count() && mo[m] != Movement::No; ++m) {
    // only where both positions are known: seen, or hidden by the other (a held estimate of a
    // missed object would fall behind)
    const bool known_o = s.rec(o, m) || s.occluder[o][m] == c, known_c = s.rec(c, m) || s.occluder[c][m] == o;
    if (known_o && known_c && (s.estimate(o, m) - s.estimate(c, m) - off0).norm() > s.params.a_disp) {
      read_up_to(reach, m);
      return true;
    }
  }
  read_up_to(reach, m);
  motion_end = m;
  return false;
}
#else
    ;
#endif

// Does carrier c, starting to move at n, leave o behind: is o seen, in that motion or when it
// ends, with its offset to c changed by more than a_disp? (K5 may have said o rode along while
// it was still hidden under c; where o is seen again shows it did not.)
HIFES_INLINE bool leaves_behind(const InferenceState& s, ObjectIndex o, ObjectIndex c, std::size_t n,
                                std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto& mc = s.states.object(c).movement;
  const Eigen::Vector3d off0 = s.estimate(o, n - 1) - s.estimate(c, n - 1);
  std::size_t m = n;
  for (; m < s.frame_count(); ++m) {
    const bool known_c = s.rec(c, m) || s.occluder[c][m] == o;  // a missed carrier's estimate lags
    if (s.rec(o, m) && known_c && (s.estimate(o, m) - s.estimate(c, m) - off0).norm() > s.params.a_disp)
      break;
    if (mc[m] == Movement::No) {
      read_up_to(reach, m);
      return false;
    }
  }
  read_up_to(reach, m);
  return m < s.frame_count();
}
#else
    ;
#endif

// Where the relation of o on carrier c, scanned from frame @p n on, ends on its own: the first
// frame before @p until at which o moves on its own (S_C != Yes, and it moves away from c) or c
// goes away without it (learn_task()). @return that frame, or nullopt with @p n at the frame to
// resume from (a later call with a larger @p until goes on as one call would). @p reach: as
// moves_away().
HIFES_INLINE std::optional<std::size_t> relation_end_from(const InferenceState& s, ObjectIndex o,
                                                          ObjectIndex c, std::size_t& n, std::size_t until,
                                                          std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  const auto& mk = s.states.object(o).movement;
  const auto& mc = s.states.object(c).movement;
  const auto& pc = s.states.pair(o, c).co_movement;
  for (std::size_t skip = 0; n < until; ++n) {
    read_up_to(reach, n);
    if (mk[n] == Movement::Yes && pc[n] != CoMovement::Yes) {
      if (!s.ext.moves_away || moves_away(s, o, c, n, skip, reach)) return n;
      n = std::max(n, skip);
    } else if (s.ext.carrier_leaves && mc[n] == Movement::Yes && mc[n - 1] != Movement::Yes &&
               leaves_behind(s, o, c, n, reach)) {
      return n;  // the carrier went away without it (a cover lifted off): from this motion on
    }
  }
  return std::nullopt;
}
#else
    ;
#endif

// A LOAD of c onto o whose c rests at (about) the height it rested at before being picked up
// did not go onto o but over it: c is a container turned over o, if o fits under it (resting
// on the same level, c's centre is at least cover_fit higher than o's: c is the taller). Two
// dishes of one kind nested into each other rest only millimetres higher, and are equally tall.
// Returns the rise of c when it is such a cover. @p reach (not null) is raised to the last frame
// read (all it reads before the event lies in the past).
HIFES_INLINE std::optional<double> cover_rise_of(const InferenceState& s, const Event& e,
                                                 std::size_t* reach = nullptr)
#if HIFES_BODIES
{
  read_up_to(reach, e.frame);
  if (!s.ext.covers || e.type != EventType::Load) return std::nullopt;
  const ObjectIndex c = e.object, o = *e.other;
  if (s.rec(o, e.frame) || s.occluder[o][e.frame] != c || !s.rec(c, e.frame)) return std::nullopt;
  const auto before = rest_height_before(s, c, e.frame);
  if (!before) return std::nullopt;
  // ...against the median height of the rest that begins here (c may still be settling at the
  // stop frame itself).
  const auto after = rest_position_from(s, c, e.frame, reach);
  if (!after) return std::nullopt;
  const double rise = after->z() - *before;
  if (std::abs(rise) >= s.params.cover_rise) return std::nullopt;
  // o where it rested before it was hidden (before the frames held, as the frames released had it)
  const std::size_t lo = s.first_frame();
  std::size_t hid = e.frame;
  while (hid > lo && !s.rec(o, hid)) --hid;
  const auto* released = hid == lo && lo > 0 && !s.rec(o, hid) ? s.released_run(o) : nullptr;
  const auto o_rest = released != nullptr ? released->rest : rest_height_before(s, o, hid + 1);
  if (!o_rest || *before - *o_rest < s.params.cover_fit) return std::nullopt;
  return rise;
}
#else
    ;
#endif

// The first frame cover_rise_of(s, @p e) reads (events.hpp: rest_reads_from()).
HIFES_INLINE std::size_t cover_reads_from(const InferenceState& s, const Event& e)
#if HIFES_BODIES
{
  if (!s.ext.covers || e.type != EventType::Load || !e.other) return e.frame;
  const ObjectIndex c = e.object, o = *e.other;
  const std::size_t lo = s.first_frame();
  std::size_t hid = std::min(e.frame, s.frame_count() - 1);
  while (hid > lo && !s.rec(o, hid)) --hid;
  if (hid == lo && lo > 0 && !s.rec(o, hid) && s.released_run(o) != nullptr)
    return rest_reads_from(s, c, e.frame);  // o's rest before it: the frames released gave it
  return std::min({rest_reads_from(s, c, e.frame), hid, rest_reads_from(s, o, hid + 1)});
}
#else
    ;
#endif

// The relations of learn_task() in event order, each open one ended at the first own move of its
// object. current[k] is the open relation of k; next[k] remembers how far it has been scanned,
// so each frame is looked at once over all events.
class RelationTracker {
 public:
  RelationTracker(const InferenceState& s, LearnedTask& t)
      : s_(s), t_(t), current_(s.object_count()), next_(s.object_count(), 0) {}

  // The relation an event of type Load or Box starts (ending k's old one and a link that would
  // close a cycle).
  void start(const Event& e) {
    const auto cover = cover_rise_of(s_, e, reach_);
    const ObjectIndex k = cover ? *e.other : e.object, j = cover ? e.object : *e.other;
    close_ended(e.frame);  // relations that ended before this event
    end_relation(k, e.frame);
    // A new relation must not close a cycle: if j rides (transitively) on k, that link ends.
    for (ObjectIndex c = j, guard = 0; current_[c] && guard < s_.object_count(); ++guard) {
      const ObjectIndex up = t_.relations[*current_[c]].carrier;
      if (up == k) {
        end_relation(c, e.frame);
        break;
      }
      c = up;
    }
    Relation r;
    r.kind = e.type == EventType::Load && !cover ? RelationKind::On : RelationKind::In;
    r.covered = cover.has_value();
    r.rise = cover.value_or(0.0);
    r.object = k;
    r.carrier = j;
    r.start_frame = e.frame;
    current_[k] = t_.relations.size();
    next_[k] = 0;
    t_.relations.push_back(r);
  }

  // Ends each open relation at the first frame before @p until where its object moves on its
  // own (S_C != Yes, and it moves away from the carrier), or its carrier leaves it behind.
  void close_ended(std::size_t until) {
    for (ObjectIndex o = 0; o < s_.object_count(); ++o) {
      if (!current_[o]) continue;
      const Relation& r = t_.relations[*current_[o]];
      std::size_t n = std::max(next_[o], r.start_frame + 1);
      if (const auto end = relation_end_from(s_, o, r.carrier, n, until, reach_)) {
        end_relation(o, *end);
        n = *end;
      }
      next_[o] = n;
    }
  }

 private:
  void end_relation(ObjectIndex k, std::size_t frame) {
    if (current_[k]) {
      t_.relations[*current_[k]].end_frame = frame;
      current_[k].reset();
    }
  }

  const InferenceState& s_;
  LearnedTask& t_;
  std::vector<std::optional<std::size_t>> current_;
  std::vector<std::size_t> next_;
  std::size_t* reach_ = nullptr;

 public:
  // Raises @p reach (not null) to the last frame each later step reads (read_up_to()).
  void watch(std::size_t* reach) { reach_ = reach; }
  // The relations so far and where each open one was scanned to.
  void save(std::vector<Relation>& relations, std::vector<std::optional<std::size_t>>& current,
            std::vector<std::size_t>& next) const {
    relations = t_.relations;
    current = current_;
    next = next_;
  }
  // Goes on from what save() kept.
  void load(const std::vector<Relation>& relations, const std::vector<std::optional<std::size_t>>& current,
            const std::vector<std::size_t>& next) {
    t_.relations = relations;
    current_ = current;
    next_ = next;
  }
};

// Hidden in a container from the start (K6) and taken out: (in k o) held until k was seen
// coming out above o's centre. It ended, and it shows o's as-storage.
HIFES_INLINE void add_initial_containment(const InferenceState& s, LearnedTask& t)
#if HIFES_BODIES
{
  const std::size_t nf = s.frame_count();
  for (ObjectIndex k = 0; k < s.object_count(); ++k) {
    const std::uint32_t o = s.occluder[k][0];
    if (nf == 0 || o == no_object || s.rec(k, 0) || s.states.pair(k, o).hierarchy.source(0) != Source::K6)
      continue;
    std::size_t f = 0;
    while (f < nf && !s.rec(k, f)) ++f;
    if (f == nf || !(s.position[k][f].z() >= s.estimate(o, f).z())) continue;
    Relation r;
    r.kind = RelationKind::In;
    r.object = k;
    r.carrier = o;
    r.start_frame = 0;
    r.end_frame = f;
    r.initial = true;
    t.relations.push_back(r);
  }
}
#else
    ;
#endif

// Whether @p r, ending at @p end (none: it holds on), is transient (Extensions::transient): it
// ended within gap_max of its start.
inline bool is_transient(const InferenceState& s, const Relation& r, std::optional<std::size_t> end) {
  return s.ext.transient && end && s.states.time(*end) - s.states.time(r.start_frame) < s.params.gap_max;
}

/// Whether @p k moves with @p j at frame @p n: S_C(k, j) = Yes, or (Extensions::hidden_load), where
/// it is Unknown, @p k is hidden by an occluder it moves with (S_C = Yes: K5) that moves with @p j,
/// down a stack (a dish under the dish stacked on it, on a tray that is carried). Unchecked:
/// k != j, both objects of @p s, n a frame of it.
HIFES_INLINE bool moves_with(const InferenceState& s, ObjectIndex k, ObjectIndex j, std::size_t n)
#if HIFES_BODIES
{
  for (std::size_t steps = 0; steps <= s.object_count(); ++steps) {  // an occluder cycle ends here
    const CoMovement c = s.states.pair(k, j).co_movement[n];
    if (c != CoMovement::Unknown || !s.ext.hidden_load) return c == CoMovement::Yes;
    const ObjectIndex f = s.occluder[k][n];
    if (f == no_object || f == j || s.states.pair(k, f).co_movement[n] != CoMovement::Yes) return false;
    k = f;
  }
  return false;
}
#else
    ;
#endif

// What shows a carrier carrying the object of @p r, read frame by frame from its start: the
// first frame it moved with the object moving with it (moves_with()), and how far it moved from
// where it was at the start.
struct CarryEvidence {
  std::optional<std::size_t> carried;    // the first carried frame
  double moved = 0.0;                    // the carrier's furthest distance from its start (m)
  std::optional<Eigen::Vector3d> start;  // the carrier's estimate at the start, once read
  // Reads frames [from, to) (@p from where the last call stopped; the start frame at the first).
  void scan(const InferenceState& s, const Relation& r, std::size_t from, std::size_t to) {
    if (from >= to) return;
    const auto& mj = s.states.object(r.carrier).movement;
    if (!start) start = s.estimate(r.carrier, r.start_frame);
    for (std::size_t n = from; n < to; ++n) {
      if (!carried && mj[n] == Movement::Yes && moves_with(s, r.object, r.carrier, n)) carried = n;
      moved = std::max(moved, (s.estimate(r.carrier, n) - *start).norm());
    }
  }
  // As-tray / as-container: carried with it, more than a_disp.
  bool shows(const Parameters& p) const { return carried && moved > p.a_disp; }
};

/// What learn_task_from() keeps from one evaluation of a growing stream to the next (the
/// Observer's): the relation tracker as it was before the first event that read a frame not yet
/// final, and each relation's carrying evidence over its final frames.
struct TaskCache {
  std::size_t at =
      0;  ///< events before this frame were taken in, and their relations scanned to it (0: none kept)
  std::size_t reach = 0;                            ///< the last frame that read
  std::vector<Relation> relations;                  ///< the relations then
  std::vector<std::optional<std::size_t>> current;  ///< each object's open relation then
  std::vector<std::size_t> next;                    ///< how far each was scanned
  /// A relation's carrying evidence over [start, scanned).
  struct Carry {
    ObjectIndex object = 0, carrier = 0;  ///< the relation's objects
    std::size_t start = 0;                ///< its start frame
    std::size_t scanned = 0;              ///< the evidence covers the frames before it
    CarryEvidence evidence;               ///< what those frames show
  };
  std::vector<Carry> carry;  ///< per relation index
  /// The relations of objects hidden from the start (add_initial_containment()), as found while
  /// the state held frame 0: final once every object was seen, and kept for a state whose
  /// history is released (InferenceState::first_frame() > 0).
  std::vector<Relation> initial;
};

// The usages each relation shows: as-mat? or as-storage? of its carrier unless it is transient,
// and as-tray? or as-container? when the carrier moved with S_C = Yes to more than a_disp from
// where it was at the start while it held. The evidence over the frames before @p from is kept
// in @p cache (and read from it where it holds the same relation: those frames are final).
HIFES_INLINE void add_usages(const InferenceState& s, LearnedTask& t, TaskCache& cache, std::size_t from)
#if HIFES_BODIES
{
  std::vector<TaskCache::Carry> kept(t.relations.size());
  for (std::size_t i = 0; i < t.relations.size(); ++i) {
    Relation& r = t.relations[i];
    r.transient = is_transient(s, r, r.end_frame);
    if (r.transient) continue;
    t.usages.push_back(
        {r.kind == RelationKind::On ? UsageKind::Mat : UsageKind::Storage, r.carrier, i, r.start_frame});
    const std::size_t end = r.end_frame.value_or(s.frame_count());
    TaskCache::Carry c{r.object, r.carrier, r.start_frame, r.start_frame, {}};
    if (i < cache.carry.size()) {
      const TaskCache::Carry& old = cache.carry[i];
      if (old.object == r.object && old.carrier == r.carrier && old.start == r.start_frame &&
          old.scanned <= end && old.scanned <= from)
        c = old;
    }
    const std::size_t mid = std::max(c.scanned, std::min(end, from));
    c.evidence.scan(s, r, c.scanned, mid);
    c.scanned = mid;
    kept[i] = c;
    CarryEvidence carry = c.evidence;
    carry.scan(s, r, mid, end);
    r.carried_frame.reset();
    if (carry.shows(s.params)) {
      r.carried_frame = carry.carried;
      t.usages.push_back({r.kind == RelationKind::On ? UsageKind::Tray : UsageKind::Container, r.carrier, i,
                          *carry.carried});
    }
  }
  cache.carry = std::move(kept);
}
#else
    ;
#endif

// The place of @p places that contains @p p, if any (the first).
template <typename Scalar>
const Place<Scalar>* place_of(const Eigen::Vector3d& p, const std::vector<Place<Scalar>>& places) {
  for (const auto& pl : places) {
    const Eigen::Vector3d lo = pl.min.template cast<double>(), hi = pl.max.template cast<double>();
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) return &pl;
  }
  return nullptr;
}

}  // namespace detail

/// @brief The goal facts that hold at frame @p frame of @p s: (on o j) / (in o j) for each
/// relation of @p task that holds there (start_frame <= frame < end_frame), and (at o place) for
/// each other object, from its estimated position at @p frame; in object order. An object in no
/// place is added to @p unplaced (if not null). learn_task()'s goals are those of the last frame.
/// @throws InvalidArgument if @p frame is not a frame of @p s.
template <typename Scalar>
[[nodiscard]] std::vector<Goal> goals_at(const InferenceState& s, const LearnedTask& task,
                                         const std::vector<Place<Scalar>>& places, std::size_t frame,
                                         std::vector<ObjectIndex>* unplaced = nullptr) {
  HIFES_REQUIRE(frame < s.frame_count(), "goals_at: expected a frame < " + std::to_string(s.frame_count()) +
                                             ", got " + std::to_string(frame));
  std::vector<std::optional<std::size_t>> holds(s.object_count());
  for (std::size_t i = 0; i < task.relations.size(); ++i) {
    const Relation& r = task.relations[i];
    if (r.start_frame <= frame && (!r.end_frame || *r.end_frame > frame)) holds[r.object] = i;
  }
  std::vector<Goal> out;
  for (ObjectIndex o = 0; o < s.object_count(); ++o) {
    if (holds[o]) {
      const Relation& r = task.relations[*holds[o]];
      out.push_back({r.kind == RelationKind::On ? GoalKind::On : GoalKind::In, o, r.carrier, {}, *holds[o]});
    } else if (const auto* place = detail::place_of(s.estimate(o, frame), places)) {
      out.push_back({GoalKind::At, o, std::nullopt, place->name, std::nullopt});
    } else if (unplaced != nullptr) {
      unplaced->push_back(o);
    }
  }
  return out;
}

namespace detail {
template <typename Scalar>
[[nodiscard]] LearnedTask learn_task_from(const InferenceState& s, const std::vector<Event>& events,
                                          const std::vector<std::size_t>& event_reach,
                                          const std::vector<Place<Scalar>>& places, TaskCache& cache,
                                          std::size_t from);
}  // namespace detail

/// @brief Builds relations, goals and usages.
///
/// A LOAD of k onto j starts (on k j) and shows (as-mat? j); a BOX of k into j starts (in k j)
/// and shows (as-storage? j). With Extensions::covers, a LOAD of c onto o at the height c rested
/// at before it was picked up (within cover_rise), over an o that fits under it (cover_fit), is c
/// moved over o: it starts (in o c) and shows (as-storage? c); carried together later it shows
/// (as-container? c). A new relation of k replaces its old one. With Extensions::transient, a
/// relation that ends within gap_max of its start is transient (a missed detection, A2) and shows
/// no usage. A relation ends at the first later frame where k moves while S_C(k, j) != Yes and
/// (with Extensions::moves_away), in that motion, its offset to j changes by more than a_disp
/// (k moves away on its own), or (with Extensions::carrier_leaves) at the start of a motion of j
/// in which k is seen with its offset to j changed by more than a_disp (j went away without it: a
/// cover lifted off; that motion shows no carrying). While it holds, the carrier moving with
/// S_C = Yes to more than a_disp from where it was at the start shows (as-tray? j) /
/// (as-container? j). The goal is the relations that hold at the end plus
/// (at o place) for each object that nothing carries, from its final estimated position.
template <typename Scalar>
[[nodiscard]] LearnedTask learn_task(const InferenceState& s, const std::vector<Event>& events,
                                     const std::vector<Place<Scalar>>& places) {
  detail::TaskCache none;
  return detail::learn_task_from(s, events, {}, places, none, 0);
}

namespace detail {
/// learn_task() of @p s and its @p events, where @p s holds before frame @p from what the state
/// of @p cache's last call held there, and @p event_reach is each event's reach (EventCache):
/// the relations go on from the tracker @p cache kept (its reads all before @p from, and the
/// events before it the same: each read only final frames), the carrying evidence from the
/// frames it covered. @p cache then holds this call's tracker before the first event that reads
/// from @p from on (or from itself), or, where that one reads on past @p from (a motion going on
/// there), the tracker it started from; and the evidence up to @p from. @p from = 0: all anew.
template <typename Scalar>
[[nodiscard]] LearnedTask learn_task_from(const InferenceState& s, const std::vector<Event>& events,
                                          const std::vector<std::size_t>& event_reach,
                                          const std::vector<Place<Scalar>>& places, TaskCache& cache,
                                          std::size_t from) {
  LearnedTask t;
  RelationTracker relations(s, t);
  std::size_t reach = 0;
  relations.watch(&reach);
  if (event_reach.size() != events.size()) from = 0;
  std::size_t begin = 0;  // the first event to take in
  const bool loaded = from > 0 && cache.at > 0 && cache.at <= from && cache.reach < from &&
                      cache.current.size() == s.object_count();
  if (loaded) {
    relations.load(cache.relations, cache.current, cache.next);
    reach = cache.reach;
    begin =
        static_cast<std::size_t>(std::lower_bound(events.begin(), events.end(), cache.at,
                                                  [](const Event& e, std::size_t f) { return e.frame < f; }) -
                                 events.begin());
  }
  // Where to keep the tracker: before the first event that reads from `from` on (or at it).
  std::size_t keep_at = from;
  for (std::size_t i = begin; i < events.size() && events[i].frame < keep_at; ++i) {
    if (event_reach[i] >= from) keep_at = events[i].frame;
  }
  // The tracker loaded stays kept unless this call keeps a later one: it is as good a start for
  // a later call (its reads lie before this `from`, so before a later one).
  if (!loaded) cache.at = 0;
  const auto keep = [&]() {
    relations.close_ended(keep_at);  // what one later call would do first (resumable)
    if (keep_at == 0 || reach >= from) return;
    relations.save(cache.relations, cache.current, cache.next);
    cache.at = keep_at;
    cache.reach = reach;
  };
  bool kept = false;
  for (std::size_t i = begin; i < events.size(); ++i) {
    const Event& e = events[i];
    if (!kept && e.frame >= keep_at) keep(), kept = true;
    if (e.type == EventType::Load || e.type == EventType::Box) relations.start(e);
  }
  if (!kept) keep();
  relations.close_ended(s.frame_count());  // the relations still open, then the carrying evidence of each
  if (s.first_frame() == 0) {
    const std::size_t n0 = t.relations.size();
    detail::add_initial_containment(s, t);
    cache.initial.assign(t.relations.begin() + static_cast<std::ptrdiff_t>(n0), t.relations.end());
  } else {
    t.relations.insert(t.relations.end(), cache.initial.begin(), cache.initial.end());
  }
  detail::add_usages(s, t, cache, from);
  if (s.frame_count() > 0) t.goals = goals_at(s, t, places, s.frame_count() - 1, &t.unplaced);
  return t;
}
}  // namespace detail

}  // namespace hifes
