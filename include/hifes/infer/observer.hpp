// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The online observer: frames pushed one at a time, each event, relation, usage and the
/// goal so far reported as soon as no later frame can change it, and at the end exactly what
/// observe() gives on the whole stream.

#include <hifes/detail/extern_template.hpp>
#include <hifes/errors.hpp>
#include <hifes/infer/events.hpp>
#include <hifes/infer/goals.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Options of an Observer.
struct ObserverOptions {
  /// What observe() is run with (the track's `# param` lines apply as in observe()).
  ObserveOptions observe{};
  /// Stream time (s) between two evaluations of what has become certain; 0: after every frame.
  /// A smaller period reports events sooner (by at most this much) and costs more.
  double period = 0.5;
  /// Release the history no later evaluation reads (Observer::first_held_frame()): memory that
  /// stays bounded on an endless stream, but where an object out of view with nothing hiding it,
  /// or one not yet seen, holds the history from where it vanished (docs/algorithm.md, "An
  /// endless stream"). The events, relations, usages, goals and warnings stay those of observe() on the
  /// whole stream; result()'s state then holds the frames from its first_frame() on. Not with
  /// ObserveOptions::strict (a refusal mid-stream leaves an evaluation that could only start again
  /// from the first frame).
  bool release_history = false;
};

/// @brief An event with the frame at which the observer knew it for certain.
struct CertainEvent {
  Event event;                 ///< the event, as observe() on the whole stream reports it
  std::size_t certain_at = 0;  ///< the last frame pushed when it became certain
  double certain_time = 0.0;   ///< that frame's time (s)
  /// @brief The delay between the event and its report (s).
  [[nodiscard]] double latency() const noexcept { return certain_time - event.time; }
  /// @brief Equal event and certainty frame.
  friend bool operator==(const CertainEvent& a, const CertainEvent& b) {
    return a.event == b.event && a.certain_at == b.certain_at;
  }
};

/// @brief A relation the observer knows began (and, once `ended`, how it ended).
struct CertainRelation {
  /// The relation as observe() on the whole stream gives it: kind, objects, start_frame,
  /// covered, rise and initial from the start; end_frame and transient once `ended`;
  /// carried_frame once a usage as tray or container shows it (Observer::usages()). After
  /// Observer::finish() it is the whole-stream relation, field for field.
  Relation relation;
  std::size_t certain_at = 0;  ///< the last frame pushed when it was certain to have begun
  double certain_time = 0.0;   ///< that frame's time (s)
  bool ended = false;          ///< its end is certain (relation.end_frame: none if it held to the end)
  std::size_t ended_at = 0;    ///< the last frame pushed when its end became certain
  double ended_time = 0.0;     ///< that frame's time (s)
};

/// @brief A usage the observer knows for certain.
struct CertainUsage {
  Usage usage;                 ///< as observe() gives it; usage.relation indexes Observer::relations()
  std::size_t certain_at = 0;  ///< the last frame pushed when it became certain
  double certain_time = 0.0;   ///< that frame's time (s)
};

/// @brief What the last Observer::push() or Observer::finish() made certain.
struct ObserverChanges {
  std::vector<CertainEvent> events;          ///< the events, as push() returns them
  std::vector<std::size_t> relations_begun;  ///< indices into Observer::relations() of relations now known
  std::vector<std::size_t> relations_ended;  ///< ... and of those whose end is now known
  std::vector<std::size_t> usages;           ///< indices into Observer::usages()
  bool goals = false;                        ///< Observer::goals() changed (facts, not only the frame)
};

/// @brief How far the state of an observed prefix is final (Observer::settled()): what observe()
/// gives before these frames it gives there on every longer stream.
struct Settled {
  /// Recognizability (after the gate), S_D, S_H and occluders are final before this frame.
  std::size_t frame = 0;
  /// Per object: its s_M and estimate, and S_C of its pairs, are final before
  /// min(frame, movement[k]) (and S_C before the smaller of its two objects').
  std::vector<std::size_t> movement;
  /// Where the knowledge may start in place (the next evaluation's): every value is final before
  /// it but, per object, s_M from reset[k] on (reset[k] < knowledge: an unseen run that nothing
  /// hides and that goes on at the last frame, K4's to decide when the object is seen again; the
  /// knowledge resets and fills it whole, rather than start before it).
  std::size_t knowledge = 0;
  std::vector<std::size_t> reset;  ///< per object, as above (knowledge where none)
  /// @brief The frame before which every value is final: the least of all.
  [[nodiscard]] std::size_t all() const noexcept {
    std::size_t f = frame;
    for (const std::size_t m : movement) f = std::min(f, m);
    return f;
  }
};

namespace detail {
/// An event's identity (frame, type, objects): what the observer has reported.
using EventKey = std::tuple<std::size_t, int, ObjectIndex, ObjectIndex>;
inline EventKey event_key(const Event& e) {
  return {e.frame, static_cast<int>(e.type), e.object, e.other.value_or(no_object)};
}

#if HIFES_BODIES
/// How far the state of an observed prefix is final (Settled). What may still change, rule by
/// rule (docs/algorithm.md, "Online"):
/// - everything in the last `tail` seconds: 2 v_window (the velocities, so s_M and S_C), gap_max
///   (K1's look-ahead, the gate's speed rule), gate_blip + gate_isolation (the blip rule), and
///   gap_max before the earliest change (K1's bridge writes back that far);
/// - per object, a seen run that may still be dropped as a blip (short, with only unseen or
///   recent frames after it, and not sure to be found not isolated before it), and what lies
///   after it; everything of an object not yet seen
///   outside the tail (K6 decides its hiding at its first sighting);
/// - movement: an unseen run that nothing hides, open or ended in the tail (K4 decides it at
///   its end); in a One-way run, the hidden object's values from the first frame at which K5 is
///   not yet decided (the front moves, and has not yet moved more than a_disp, or is itself not
///   final); the estimates of objects hidden by one whose estimate may change.
class SettledScan {
 public:
  // @p near_detection(k, n): whether another object's detection in the track at frame n lies
  // within d_near of k (the blip rule's premise; none: the scan assumes one may).
  explicit SettledScan(const InferenceState& s,
                       std::function<bool(ObjectIndex, std::size_t)> near_detection = {})
      : near_(std::move(near_detection)),
        s_(s),
        times_(s.states.times()),
        p_(s.params),
        tail_(2.0 * p_.v_window + p_.gap_max + p_.gate_blip + p_.gate_isolation) {}

  // @p read_from (if not null): the first frame the scan read (walk_back()'s; the K5 runs it reads
  // are knowledge_horizon()'s), but for the seen runs it stopped at right before a run in which
  // something hid the object: those in @p hidden_reads (object, first frame read), if not null
  // (released into that run, the scan reads what release_state() kept of it instead).
  Settled run(std::size_t* read_from = nullptr,
              std::vector<std::pair<ObjectIndex, std::size_t>>* hidden_reads = nullptr) const {
    const std::size_t nf = s_.frame_count();
    read_from_ = nf;
    hidden_reads_.clear();
    Settled out;
    const std::size_t no = s_.object_count();
    out.movement.assign(no, nf);
    out.reset.assign(no, nf);
    out.knowledge = nf;
    if (nf == 0) return out;
    std::size_t frame = static_cast<std::size_t>(
        std::upper_bound(times_.begin(), times_.end(), times_.back() - tail_) - times_.begin());
    std::vector<std::size_t> open(no, nf);  // per object: the start of its open run that nothing hides
    for (ObjectIndex k = 0; k < no; ++k) frame = std::min(frame, walk_back(k, out.movement[k], open[k]));
    // K1's bridge and held position write up to gap_max before the frame they start at.
    if (frame < nf) {
      const double from = times_[frame];
      while (frame > 0 && from - times_[frame - 1] <= p_.gap_max) --frame;
      if (frame > 0) --frame;
    }
    out.frame = frame;
    for (auto& m : out.movement) m = std::min(m, frame);
    // `own`: the bounds but for each object's own open run (what the knowledge needs to start from)
    std::vector<std::size_t> own = out.movement;
    for (ObjectIndex k = 0; k < no; ++k) out.movement[k] = std::min(out.movement[k], open[k]);
    // K5 and the estimates of hidden objects, until nothing changes (a stack: the one below
    // follows the one above, and an object hidden by one in an open run follows it).
    while (k5_pass(out, own)) {
    }
    out.knowledge = frame;
    for (const std::size_t m : own) out.knowledge = std::min(out.knowledge, m);
    for (ObjectIndex k = 0; k < no; ++k) out.reset[k] = std::min(out.knowledge, open[k]);
    if (hidden_reads != nullptr) {
      *hidden_reads = hidden_reads_;
    } else {
      for (const auto& [k, n] : hidden_reads_) read_from_ = std::min(read_from_, n);
    }
    if (read_from != nullptr) *read_from = read_from_;
    return out;
  }

 private:
  bool in_tail(std::size_t n) const { return times_.back() - times_[n] < tail_; }
  // Whether the seen run [first, last] is long (no blip) and began before the tail: it stops a walk.
  bool long_before_tail(std::size_t first, std::size_t last) const {
    return times_[last] - times_[first] > p_.gate_blip && !in_tail(first);
  }

  // Whether k's short seen run from @p a may yet be dropped as a blip. Not if the gate's blip rule
  // can never find it isolated before: the detection before it less than gate_isolation earlier,
  // in a seen run that is long and before the tail (final: no blip either), nothing hiding k in
  // between, and no other object detected within d_near of k there (near_detection_; without it,
  // any may be). Else it may (it waits for k's next sustained sighting).
  bool may_be_blip(ObjectIndex k, std::size_t a) const {
    const std::size_t lo = s_.first_frame();
    if (!near_ || a <= lo || in_tail(a)) return true;
    std::size_t b = a;  // the unseen frames [b, a) before it
    while (b > lo && !s_.rec(k, b - 1)) --b;
    if (b <= lo || b == a || times_[a] - times_[b - 1] >= p_.gate_isolation) return true;
    for (std::size_t t = b; t < a; ++t) {
      if (s_.occluder[k][t] != no_object) return true;
    }
    std::size_t q = b - 1;  // the seen run [q, b) before, as far as the walk goes on it
    const auto stops = [&] { return long_before_tail(q, b - 1); };
    while (q > lo && !stops() && s_.rec(k, q - 1)) --q;
    if (!stops()) return true;
    if (near_(k, b - 1)) return true;
    read_from_ = std::min(read_from_, q);
    return false;
  }

  // The first frame of object k that may change, walking back from the end over unseen runs and
  // the seen runs that may yet be dropped as a blip (short) or that began in the tail; lowers
  // @p movement to an unseen run that K4 decides only at its end, ended in the tail, and sets
  // @p open to one that goes on at the last frame.
  std::size_t walk_back(ObjectIndex k, std::size_t& movement, std::size_t& open) const {
    const std::size_t nf = s_.frame_count();
    std::size_t x = nf, earliest = nf;
    bool after_hidden = false;  // the last run walked was unseen, with something hiding k in it
    while (x > 0) {
      if (!s_.rec(k, x - 1)) {
        const std::size_t e = x;  // an unseen run [x, e), open or before a seen run that may change
        const std::size_t lo = s_.first_frame();
        while (x > lo && !s_.rec(k, x - 1)) --x;
        // begun before the frames held: what the frames released showed of it
        const InferenceState::ReleasedUnseen* released = x == lo ? s_.released_run(k) : nullptr;
        bool hidden =
            released != nullptr && released->hidden;  // K4 leaves a run in which something hides k to K5
        for (std::size_t t = x; t < e && !hidden; ++t) hidden = s_.occluder[k][t] != no_object;
        const std::size_t start = released != nullptr ? released->start : x;
        if (!hidden && start > 0 && e == nf && start >= lo)
          open = start;  // all of it Unknown, as K4 leaves it until k is seen again
        else if (!hidden && start > 0 && (e == nf || in_tail(e)))
          movement = std::min(movement, start);
        if (released != nullptr && released->seen_long) break;  // the seen run before it stops the walk
        after_hidden = hidden;
        continue;
      }
      // The seen run [s0, x), walked back only as far as it takes to know it is long and began
      // before the tail (it then stops the walk): what it reads of an always seen object is bounded.
      std::size_t s0 = x - 1;  // seen (the loop above)
      const auto stops = [&] { return long_before_tail(s0, x - 1); };
      while (s0 > 0 && !stops() && s_.rec(k, s0 - 1)) --s0;  // (read back only until it stops)
      if (stops()) {
        if (after_hidden)
          hidden_reads_.emplace_back(k, s0);
        else
          read_from_ = std::min(read_from_, s0);
        break;
      }
      after_hidden = false;
      if (!may_be_blip(k, s0)) {
        x = s0;  // short, but never a blip: final as it is
        continue;
      }
      earliest = x = s0;
    }
    if (x == 0) read_from_ = 0;
    return x == 0 ? 0 : earliest;  // not yet seen outside the tail: K6 and its first estimates
  }

  // One pass over the One-way runs: lowers the hidden object's movement bound where K5 is not
  // yet decided or its estimate follows a front that may change. True if anything was lowered.
  // @p own: the bounds without the objects' own open runs, lowered alike.
  bool k5_pass(Settled& out, std::vector<std::size_t>& own) const {
    const std::size_t nf = s_.frame_count();
    auto& mov = out.movement;
    bool changed = false;
    const auto lower = [&](ObjectIndex k, std::size_t n) {
      own[k] = std::min(own[k], n);
      if (n < mov[k]) mov[k] = n, changed = true;
    };
    for (std::size_t i = 0; i < s_.states.stored_pair_count(); ++i) {
      const PairStates& ps = s_.states.stored_at(i);
      // A run that ends before its front's bound and the settled frame lowers nothing (not
      // open, final_a >= e below): only the runs from there on are read. (The bounds fall during
      // a pass; a run that could lower after that is read by the next pass, and the passes'
      // fixpoint does not depend on their order: every lowering is monotone in the bounds.)
      const std::size_t lo = std::min({mov[ps.pair.first], mov[ps.pair.second], out.frame});
      for_each_k5_run(
          s_, ps,
          [&](ObjectIndex a, ObjectIndex b, std::size_t n, std::size_t e, std::size_t m,
              const InferenceState::ReleasedOneWay* released) {
            const std::size_t final_a = mov[a];               // a's movement and estimate are final before it
            if (final_a < e) lower(b, std::max(n, final_a));  // b's estimate follows a's
            if (m == e) return;                               // K5 fills from m
            // (the frames released, before the first held: what they showed)
            const bool before = released != nullptr && m < s_.first_frame();
            const auto& ma = s_.states.object(a).movement;
            double moved = before ? released->moved : 0.0;
            // K5's `settled` (a seen or still at every frame of the run) false for good
            bool unsettled = before && !released->settled;
            const Eigen::Vector3d at_m = before ? released->at_m : s_.estimate(a, m);
            for (std::size_t t = before ? s_.first_frame() : m; t < std::min(e, final_a); ++t) {
              moved = std::max(moved, (s_.estimate(a, t) - at_m).norm());
              unsettled = unsettled || (!s_.rec(a, t) && ma[t] != Movement::No);
            }
            const bool open = e == nf || in_tail(e) || e >= out.frame;
            // Moved more than a_disp: decided, b moves as a does (final where a's
            // movement is). Else, undecided: final only where a is still (K5 gives No
            // there either way), and where a's s_M is Unknown once `settled` is false for
            // good (K5 gives nothing there either way).
            if (moved > p_.a_disp || (!open && final_a >= e)) return;
            if (before) {
              std::optional<std::size_t> first = released->moving;  // the first such frame released
              if (!unsettled && released->unknown && (!first || *released->unknown < *first))
                first = released->unknown;
              if (first) return lower(b, *first);
            }
            std::size_t t = before ? s_.first_frame() : m;
            while (t < std::min(e, final_a) &&
                   (ma[t] == Movement::No || (unsettled && ma[t] == Movement::Unknown)))
              ++t;
            lower(b, t);
          },
          lo > 0 ? lo - 1 : 0);
    }
    return changed;
  }

  std::function<bool(ObjectIndex, std::size_t)> near_;
  const InferenceState& s_;
  const std::vector<double>& times_;
  const Parameters& p_;
  double tail_;
  mutable std::size_t read_from_ = 0;                                      // run()'s read_from
  mutable std::vector<std::pair<ObjectIndex, std::size_t>> hidden_reads_;  // and its hidden_reads
};
#endif

/// How far the state @p s of an observed prefix is final (SettledScan); @p read_from and
/// @p hidden_reads (if not null): the first frame it read (SettledScan::run()).
/// @p near_detection: as in SettledScan.
HIFES_INLINE Settled settled_state(const InferenceState& s, std::size_t* read_from = nullptr,
                                   std::vector<std::pair<ObjectIndex, std::size_t>>* hidden_reads = nullptr,
                                   std::function<bool(ObjectIndex, std::size_t)> near_detection = {})
#if HIFES_BODIES
{
  return SettledScan(s, std::move(near_detection)).run(read_from, hidden_reads);
}
#else
    ;
#endif

/// True when no later frame can change event @p e of @p s, given @p settled: everything
/// deciding it reads (up to its reach: classify_stop()) is final, the movement of its object
/// and of every object it may be put on or into included.
HIFES_INLINE bool is_certain(const InferenceState& s, const Event& e, const Settled& settled)
#if HIFES_BODIES
{
  std::size_t reach = e.frame;
  if (e.type != EventType::Start) (void)classify_stop(s, e.object, e.frame, &reach);
  if (reach >= settled.frame || reach >= settled.movement[e.object]) return false;
  if (e.type == EventType::Start) return true;
  for (ObjectIndex j = 0; j < s.object_count(); ++j) {
    if (j != e.object && s.states.is_stored(e.object, j) && reach >= settled.movement[j]) return false;
  }
  return true;
}
#else
    ;
#endif

/// Which relations, usages and goals of an observed prefix no later frame can change
/// (Observer). Given the events reported so far, per object x the frame ev[x] before which all
/// of x's events are final (its movement is, and every event of it before is reported):
/// - a relation begins for certain with its LOAD or BOX, once that event is reported and what
///   tells a cover (cover_rise_of(): the rest that follows) is final;
/// - its end is certain when the scan for it (relation_end_from(), one step at a time, each
///   step's reads final) reaches the frame it ended at, and every event that could replace it
///   (of an object connected to it by stored pairs: a new relation of it, a cover, a cycle) is
///   final up to there; until then it surely holds before min(the scan, those events);
/// - as-mat / as-storage once it is sure not to be transient; as-tray / as-container once, in
///   the frames it surely holds, its carrier was carried with it and moved more than a_disp;
/// - the goals at the last frame before which all of that (and every estimate) is final.
class TaskWatch {
 public:
  TaskWatch() = default;

  // One evaluation of a prefix: @p s and @p t observe()'s state and task of it, @p ev as above.
  // Appends what became certain at frame @p now (time @p at) to @p relations / @p usages and
  // the indices to @p ch.
  template <typename Scalar>
  void update(const InferenceState& s, const LearnedTask& t, const Settled& settled,
              const std::set<EventKey>& reported, const std::vector<std::size_t>& ev,
              const std::vector<Place<Scalar>>& places, std::size_t now, double at,
              std::vector<CertainRelation>& relations, std::vector<CertainUsage>& usages,
              ObserverChanges& ch) {
    const std::size_t nf = s.frame_count();
    const std::vector<std::size_t> cev = component_frontier(s, ev);
    std::size_t g0 = std::min(settled.all(), *std::min_element(ev.begin(), ev.end()));
    for (const Relation& r : t.relations) {
      const ObjectIndex o = r.object, c = r.carrier;
      const std::size_t h = std::min({settled.frame, settled.movement[o], settled.movement[c]});
      auto it = entries_.find(key_of(r));
      if (it == entries_.end()) {
        if (!begins(s, r, settled, reported, h)) {
          g0 = std::min(g0, r.initial ? std::size_t{0} : r.start_frame);
          continue;
        }
        Entry e;
        e.index = relations.size();
        e.scan = r.start_frame + 1;
        e.carried_scan = r.start_frame;
        CertainRelation cr;
        cr.relation = r;
        cr.relation.end_frame.reset();
        cr.relation.transient = false;
        cr.relation.carried_frame.reset();
        cr.certain_at = now, cr.certain_time = at;
        relations.push_back(cr);
        ch.relations_begun.push_back(e.index);
        it = entries_.emplace(key_of(r), e).first;
      }
      Entry& e = it->second;
      CertainRelation& cr = relations[e.index];
      if (e.done) continue;
      std::size_t hold = 0;  // r surely holds before this frame (not yet ended)
      if (!cr.ended) {
        const std::size_t frontier = cev[find(o)];
        if (r.initial || end_certain(s, r, e, h, frontier, nf)) {
          cr.ended = true, cr.ended_at = now, cr.ended_time = at;
          cr.relation.end_frame = r.end_frame;
          cr.relation.transient = is_transient(s, r, r.end_frame);
          ch.relations_ended.push_back(e.index);
        } else {
          hold = std::min(e.scan, frontier);
          g0 = std::min(g0, hold);
        }
      }
      usages_of(s, r, e, cr, hold, h, now, at, usages, ch);
    }
    // An object hidden from the start (K6) holds an initial relation only if it comes out
    // above its container: until that is final, no goal (it would hold from frame 0).
    // (With history released every object was seen before it: none is.)
    for (ObjectIndex k = 0; k < s.object_count() && g0 > 0 && s.first_frame() == 0; ++k) {
      const std::uint32_t o = s.occluder[k][0];
      if (o == no_object || s.rec(k, 0) || s.states.pair(k, o).hierarchy.source(0) != Source::K6) continue;
      std::size_t f = 0;
      while (f < nf && !s.rec(k, f)) ++f;
      if (f >= std::min({settled.frame, settled.movement[k], settled.movement[o]})) g0 = 0;
    }
    if (g0 == 0) return;
    std::vector<Goal> goals = goals_at(s, t, places, g0 - 1);
    for (Goal& g : goals) {
      if (g.relation) g.relation = entries_.at(key_of(t.relations[*g.relation])).index;
    }
    set_goals(std::move(goals), g0 - 1, ch);
  }

  // The end of the stream: everything in @p t (observe() of the whole stream) is certain now.
  void finish(const LearnedTask& t, std::size_t now, double at, std::vector<CertainRelation>& relations,
              std::vector<CertainUsage>& usages, ObserverChanges& ch);

  const std::vector<Goal>& goals() const { return goals_; }
  std::optional<std::size_t> goal_frame() const { return goal_frame_; }

  // The first frame a later update() may read of @p s for the relations of @p t (@p relations:
  // the observer's): of one not yet begun, what tells its cover (cover_reads_from()) and the frame
  // before it (a goal there); of one begun and not done, the frame before its end scan's next
  // step (moves_away() reads it) and its carrying evidence's (its start, until read).
  std::size_t horizon(const InferenceState& s, const LearnedTask& t,
                      const std::vector<CertainRelation>& relations) const {
    std::size_t h = s.frame_count();
    const auto before = [](std::size_t n) { return n > 0 ? n - 1 : 0; };
    for (const Relation& r : t.relations) {
      const auto it = entries_.find(key_of(r));
      if (it == entries_.end()) {
        if (r.initial) continue;  // its end, a first sighting, is all it reads (final: every object was seen)
        Event e;
        e.type = r.kind == RelationKind::On || r.covered ? EventType::Load : EventType::Box;
        e.object = r.covered ? r.carrier : r.object;
        e.other = r.covered ? r.object : r.carrier;
        e.frame = r.start_frame;
        h = std::min({h, cover_reads_from(s, e), before(r.start_frame)});
        continue;
      }
      const Entry& e = it->second;
      if (e.done) continue;
      if (!relations[e.index].ended) h = std::min(h, before(e.scan));
      if (!e.carry_done) h = std::min(h, e.carry.start ? before(e.carried_scan) : r.start_frame);
    }
    return h;
  }

 private:
  using Key = std::tuple<std::size_t, int, ObjectIndex, ObjectIndex, bool, bool>;
  static Key key_of(const Relation& r) {
    return {r.start_frame, static_cast<int>(r.kind), r.object, r.carrier, r.covered, r.initial};
  }
  struct Entry {
    std::size_t index = 0;         // into the observer's relations
    std::size_t scan = 0;          // the end scan's next step (the steps before are final)
    std::size_t carried_scan = 0;  // the carrying evidence is read before this frame
    CarryEvidence carry;           // what it has read of the carrying so far
    bool base_done = false, carry_done = false, done = false;
    bool base_reported = false, carry_reported = false;
  };

  // Per object, the least ev over the objects connected to it by stored pairs (union-find).
  std::vector<std::size_t> component_frontier(const InferenceState& s, const std::vector<std::size_t>& ev);
  ObjectIndex find(ObjectIndex k) {
    while (parent_[k] != k) k = parent_[k] = parent_[parent_[k]];
    return k;
  }

  // Has @p r begun for certain (its event reported, a cover told)? @p h: o's and c's bound.
  static bool begins(const InferenceState& s, const Relation& r, const Settled& settled,
                     const std::set<EventKey>& reported, std::size_t h);

  // Is the end of @p r (observe()'s on the prefix) final? Steps the end scan on while its reads
  // are final (before @p h); the events that could replace it are final before @p frontier.
  static bool end_certain(const InferenceState& s, const Relation& r, Entry& e, std::size_t h,
                          std::size_t frontier, std::size_t nf);

  // The usages @p r shows, as far as certain: as-mat / as-storage once it cannot be transient,
  // as-tray / as-container once the frames it surely holds show the carrying.
  void usages_of(const InferenceState& s, const Relation& r, Entry& e, CertainRelation& cr, std::size_t hold,
                 std::size_t h, std::size_t now, double at, std::vector<CertainUsage>& usages,
                 ObserverChanges& ch);

  static void report(std::vector<CertainUsage>& usages, ObserverChanges& ch, const Usage& u, std::size_t now,
                     double at) {
    ch.usages.push_back(usages.size());
    usages.push_back({u, now, at});
  }

  void set_goals(std::vector<Goal> goals, std::size_t frame, ObserverChanges& ch);

  std::map<Key, Entry> entries_;
  std::vector<ObjectIndex> parent_;
  std::vector<Goal> goals_;
  std::optional<std::size_t> goal_frame_;
};

#if HIFES_BODIES
HIFES_INLINE void TaskWatch::finish(const LearnedTask& t, std::size_t now, double at,
                                    std::vector<CertainRelation>& relations,
                                    std::vector<CertainUsage>& usages, ObserverChanges& ch) {
  for (const Relation& r : t.relations) {
    auto it = entries_.find(key_of(r));
    if (it == entries_.end()) {
      Entry e;
      e.index = relations.size();
      CertainRelation cr;
      cr.certain_at = now, cr.certain_time = at;
      relations.push_back(cr);
      ch.relations_begun.push_back(e.index);
      it = entries_.emplace(key_of(r), e).first;
    }
    CertainRelation& cr = relations[it->second.index];
    cr.relation = r;
    if (!cr.ended) {
      cr.ended = true, cr.ended_at = now, cr.ended_time = at;
      ch.relations_ended.push_back(it->second.index);
    }
  }
  for (const Usage& u : t.usages) {
    Entry& e = entries_.at(key_of(t.relations[u.relation]));
    const bool carry = u.kind == UsageKind::Tray || u.kind == UsageKind::Container;
    bool& reported = carry ? e.carry_reported : e.base_reported;
    if (reported) continue;
    reported = true;
    report(usages, ch, {u.kind, u.object, e.index, u.frame}, now, at);
  }
  std::vector<Goal> goals = t.goals;
  for (Goal& g : goals) {
    if (g.relation) g.relation = entries_.at(key_of(t.relations[*g.relation])).index;
  }
  set_goals(std::move(goals), now, ch);
}

HIFES_INLINE std::vector<std::size_t> TaskWatch::component_frontier(const InferenceState& s,
                                                                    const std::vector<std::size_t>& ev) {
  parent_.resize(s.object_count());
  for (std::size_t k = 0; k < parent_.size(); ++k) parent_[k] = static_cast<ObjectIndex>(k);
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    const auto& p = s.states.stored_at(i).pair;
    const ObjectIndex a = find(p.first), b = find(p.second);
    if (a != b) parent_[a] = b;
  }
  std::vector<std::size_t> out(s.object_count(), std::numeric_limits<std::size_t>::max());
  for (ObjectIndex k = 0; k < s.object_count(); ++k) out[find(k)] = std::min(out[find(k)], ev[k]);
  return out;
}

HIFES_INLINE bool TaskWatch::begins(const InferenceState& s, const Relation& r, const Settled& settled,
                                    const std::set<EventKey>& reported, std::size_t h) {
  if (r.initial) return r.end_frame && *r.end_frame < h;  // its end, the first sighting, is final
  Event e;
  e.type = r.kind == RelationKind::On || r.covered ? EventType::Load : EventType::Box;
  e.object = r.covered ? r.carrier : r.object;
  e.other = r.covered ? r.object : r.carrier;
  e.frame = r.start_frame;
  if (reported.count(event_key(e)) == 0) return false;
  std::size_t reach = e.frame;
  (void)cover_rise_of(s, e, &reach);
  return reach < std::min(settled.frame, settled.movement[e.object]);
}

HIFES_INLINE bool TaskWatch::end_certain(const InferenceState& s, const Relation& r, Entry& e, std::size_t h,
                                         std::size_t frontier, std::size_t nf) {
  const std::size_t until = r.end_frame ? *r.end_frame + 1 : nf;
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::size_t found = none;  // the end the scan found, with final reads
  std::size_t n = e.scan;
  while (n < until) {
    const std::size_t n0 = n;
    std::size_t reach = 0;
    const auto end = relation_end_from(s, r.object, r.carrier, n, n0 + 1, &reach);
    if (reach >= h) {
      n = n0;
      break;
    }
    if (end) {
      found = *end;
      break;
    }
  }
  e.scan = n;
  if (!r.end_frame || *r.end_frame >= frontier) return false;
  return found != none ? found == *r.end_frame : n > *r.end_frame;
}

HIFES_INLINE void TaskWatch::usages_of(const InferenceState& s, const Relation& r, Entry& e,
                                       CertainRelation& cr, std::size_t hold, std::size_t h, std::size_t now,
                                       double at, std::vector<CertainUsage>& usages, ObserverChanges& ch) {
  const auto& times = s.states.times();
  if (!e.base_done) {
    const bool lasting =
        !s.ext.transient || (cr.ended && !cr.relation.transient) ||
        (!cr.ended && hold < times.size() && times[hold] - times[r.start_frame] >= s.params.gap_max);
    if (cr.ended && cr.relation.transient) {
      e.base_done = e.carry_done = e.done = true;
      return;
    }
    if (!lasting) return;
    e.base_done = e.base_reported = true;
    report(
        usages, ch,
        {r.kind == RelationKind::On ? UsageKind::Mat : UsageKind::Storage, r.carrier, e.index, r.start_frame},
        now, at);
  }
  if (!e.carry_done) {
    const std::size_t end = cr.ended ? cr.relation.end_frame.value_or(times.size()) : hold;
    const std::size_t upto = std::min(end, h);
    if (e.carried_scan < upto) {
      e.carry.scan(s, r, e.carried_scan, upto);
      e.carried_scan = upto;
    }
    if (e.carry.shows(s.params)) {
      e.carry_done = e.carry_reported = true;
      cr.relation.carried_frame = e.carry.carried;
      report(usages, ch,
             {r.kind == RelationKind::On ? UsageKind::Tray : UsageKind::Container, r.carrier, e.index,
              *e.carry.carried},
             now, at);
    } else if (cr.ended && e.carried_scan >= end) {
      e.carry_done = true;
    }
  }
  e.done = cr.ended && e.base_done && e.carry_done;
}

HIFES_INLINE void TaskWatch::set_goals(std::vector<Goal> goals, std::size_t frame, ObserverChanges& ch) {
  const auto fact = [](const Goal& g) { return std::make_tuple(g.kind, g.object, g.other, g.place); };
  bool same = goal_frame_.has_value() && goals.size() == goals_.size();
  for (std::size_t i = 0; same && i < goals.size(); ++i) same = fact(goals[i]) == fact(goals_[i]);
  ch.goals = ch.goals || !same;
  goals_ = std::move(goals);
  goal_frame_ = frame;
}
#endif
}  // namespace detail

/// @brief Observes a demonstration while it happens.
///
/// Frames are pushed one at a time, as TrackSequence::append_frame takes them. Every `period`
/// seconds of stream time the observer runs observe() on the frames so far and reports each
/// event that no later frame can change: one whose deciding reads only frames before the
/// state settled so far (settled(): the rules' own windows; for as long as an object stays
/// unseen and nothing hides it, or K5 cannot yet tell whether it moves with what hides it, the
/// frames since). finish() ends the stream: the rest of the events
/// become certain at the last frame, and result() is observe() on the whole stream, exactly.
/// So every event is reported once, and what was reported is never taken back.
///
/// The task likewise (detail::TaskWatch): relations() when each has surely begun and when its
/// end is known, usages(), and goals(), the goal at goal_frame(), the latest frame no later
/// frame can change; changes() lists what the last push() or finish() made certain.
///
/// Latency at the defaults: about 3-3.5 s after an event (the rules' windows, 2.3 s, plus
/// gap_max and up to one period; measured 2.8-3.6 s on the shipped tracks); longer while an
/// object involved is unseen with nothing hiding it (until it is seen again, or the stream
/// ends), while K5 cannot yet tell whether a hidden object moves with what hides it, and for a
/// put-on from above that only a later carrying confirms (visible support: until the object
/// below moves again). docs/algorithm.md, "Online", has each rule's window.
///
/// Cost: each evaluation observes the stream so far, but computes only what the new frames can
/// change: the raw state variables (velocities, which pairs come near; detail::RawStateCache),
/// the gate's coincide and speed decisions and its lists of runs (detail::GateCache) and the
/// sanity scan (detail::SanityCache) for the frames the new ones reach; the knowledge K1..K6
/// and the estimates from the last evaluation's settled frame on, in place in that evaluation's
/// state (detail::run_knowledge_in_place(): no copy of the state), over the final values before
/// it; the events and the relation tracker before it are kept (detail::extract_events_from(),
/// detail::learn_task_from()). The same result as observe() of the frames so far, sources
/// included. What still grows with the stream: the track's storage, a pass over the events and
/// relations so far, and the frames since an object unseen with nothing hiding it was last seen
/// (about 0.1 ms a frame at 100 objects, 0.12 ms late in an hour; tests/bench/bench_inference.cpp,
/// BM_ObserverPush). Memory: the track, one observe() result and the raw state's timelines (the
/// raw state keeps no positions: the track has them), each per-frame table grown by a quarter at
/// a time: the whole history (0.92 GiB at the peak for the hour at 100 objects), or, with
/// ObserverOptions::release_history, only the frames a later evaluation may read
/// (first_held_frame(); docs/algorithm.md, "An endless stream").
template <typename Scalar = double>
class Observer {
 public:
  /// @brief An observation of the scalar type.
  using ObservationType = Observation<Scalar>;

  /// @brief Observes the objects of @p header, with its places, parameters and frame name; its
  /// frames, if any, are pushed first (as if streamed).
  /// @throws InvalidArgument if @p options.period is negative or not finite.
  explicit Observer(const TrackSequence<Scalar>& header, ObserverOptions options = {})
      : options_(std::move(options)), seq_(header.header()) {
    caches_.states.no_round1 = options_.release_history;
    if (!(options_.period >= 0.0) || !std::isfinite(options_.period))
      throw InvalidArgument("Observer: expected a period >= 0 s, got " +
                            detail::format_number(options_.period));
    if (options_.release_history && options_.observe.strict)
      throw InvalidArgument(
          "Observer: release_history cannot go with strict (a refusal mid-stream would need the history "
          "released to evaluate again)");
    for (const auto frame : header) {
      std::vector<ObservationType> obs(frame.begin(), frame.end());
      (void)push(frame.time(), obs);
    }
  }

  /// @brief Pushes the next frame: one observation per object, in object order. @return the
  /// events that became certain with it, in frame order (often none).
  /// @throws InvalidArgument as TrackSequence::append_frame (and the observer is unchanged), or
  /// after finish(); what observe() throws (a sequence beyond the inference limits; a sanity
  /// warning with ObserveOptions::strict; the frame stays pushed, and the next push evaluates again,
  /// from nothing kept; until then result()'s state may be part-way brought up to date).
  std::vector<CertainEvent> push(Scalar time, const std::vector<ObservationType>& frame) {
    if (finished_) throw InvalidArgument("Observer::push: the stream has ended (finish() was called)");
    if (broken_)
      throw InvalidArgument(
          "Observer::push: an evaluation failed after history was released; the stream "
          "cannot go on");
    seq_.append_frame(time, frame);
    changes_ = {};
    const double t = static_cast<double>(time);
    if (evaluated_ && t - last_evaluation_ < options_.period) return {};
    return evaluate(false);
  }

  /// @brief Ends the stream: every event not yet reported becomes certain at the last frame.
  /// @return those events. Afterwards result() is observe() on the whole stream.
  /// @throws InvalidArgument if no frame was pushed, or if finish() was called already.
  std::vector<CertainEvent> finish() {
    if (finished_) throw InvalidArgument("Observer::finish: the stream has ended already");
    if (seq_.empty()) throw InvalidArgument("Observer::finish: no frame was pushed");
    if (broken_) throw InvalidArgument("Observer::finish: an evaluation failed after history was released");
    changes_ = {};
    auto out = evaluate(true);
    finished_ = true;
    return out;
  }

  /// @brief observe() on the frames so far at the last evaluation (after finish(): on the whole
  /// stream). Its events and goals past settled_frame() are provisional until then. Before
  /// finish(), its knowledge report counts the rounds and passes of the frames the evaluation
  /// swept (from the settled frame on); the values filled, the state and all else are observe()'s.
  [[nodiscard]] const ObserveResult& result() const noexcept { return result_; }
  /// @brief Every event reported so far, in the order reported.
  [[nodiscard]] const std::vector<CertainEvent>& events() const noexcept { return events_; }
  /// @brief Every relation known to have begun, in the order known (CertainRelation: its end
  /// once certain). After finish(): every relation of result(), as there.
  [[nodiscard]] const std::vector<CertainRelation>& relations() const noexcept { return relations_; }
  /// @brief Every usage known, in the order known; Usage::relation indexes relations().
  [[nodiscard]] const std::vector<CertainUsage>& usages() const noexcept { return usages_; }
  /// @brief The goal facts at goal_frame() (goals_at() of it, no later frame changes them), in
  /// object order; Goal::relation indexes relations(). After finish(): result()'s goals.
  [[nodiscard]] const std::vector<Goal>& goals() const noexcept { return task_.goals(); }
  /// @brief The frame goals() are the goal at: the latest before which everything they read is
  /// final; none while nothing is (an object not yet seen, say). After finish(): the last frame.
  [[nodiscard]] std::optional<std::size_t> goal_frame() const noexcept { return task_.goal_frame(); }
  /// @brief What the last push() or finish() made certain: events, relations begun and ended,
  /// usages, and whether goals() changed.
  [[nodiscard]] const ObserverChanges& changes() const noexcept { return changes_; }
  /// @brief How far the state no longer changes, as of the last evaluation (everything after
  /// finish()).
  [[nodiscard]] const Settled& settled() const noexcept { return settled_; }
  /// @brief The frame before which no value changes any more: settled().all().
  [[nodiscard]] std::size_t settled_frame() const noexcept { return settled_.all(); }
  /// @brief How many times the knowledge ran on a copy of the whole state, from the first frame,
  /// rather than in place from the settled one (not counting the first evaluation and finish(),
  /// which run it whole): a statistic of the cost (it is 0 or small on a stream that only grows).
  [[nodiscard]] std::size_t whole_knowledge_runs() const noexcept { return caches_.states.copies; }
  /// @brief How many times observe() has run.
  [[nodiscard]] std::size_t evaluations() const noexcept { return evaluations_; }
  /// @brief The frames pushed so far, with the header's places and parameters.
  [[nodiscard]] const TrackSequence<Scalar>& track() const noexcept { return seq_; }
  /// @brief True after finish().
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  /// @brief The first frame whose history is held (ObserverOptions::release_history; 0 without):
  /// the frames before it were released, their observations and state variables (their times
  /// stay). No later evaluation reads them (detail::knowledge_horizon() and the others: horizon()).
  [[nodiscard]] std::size_t first_held_frame() const noexcept { return released_; }

 private:
  // One evaluation: observe() of the frames so far, then what became certain. Defined below the
  // class, not inline, so that the compiled mode's `extern template` covers it.
  std::vector<CertainEvent> evaluate(bool end);
  // The first frame the next evaluation may read (release_history): the least of what each stage
  // reads before the frames it computes anew. @p read_from: the settled scan's.
  std::size_t horizon(std::size_t read_from) const;
  // For the settled scan: whether another object's detection in the track at frame n lies within
  // d_near of k's position in the state (SettledScan).
  std::function<bool(ObjectIndex, std::size_t)> near_detection() const {
    return [this](ObjectIndex k, std::size_t n) {
      const InferenceState& s = result_.state;
      const auto row = seq_.frame(n);
      const Eigen::Vector3d at = s.position[k][n];
      for (ObjectIndex j = 0; j < row.size(); ++j) {
        if (j != k && row[j].recognized &&
            (row[j].position.template cast<double>() - at).norm() < s.params.d_near)
          return true;
      }
      return false;
    };
  }
  // Releases the history before @p h in the state, the caches and the track.
  void release(std::size_t h);
  std::vector<std::pair<ObjectIndex, std::size_t>>
      hidden_reads_;  // the last settled scan's (SettledScan::run())

  ObserverOptions options_;
  TrackSequence<Scalar> seq_;
  ObserveResult result_;
  detail::ObserveCache<Scalar> caches_;  // the raw state and gate decisions so far, kept between evaluations
  std::vector<CertainEvent> events_;
  std::set<detail::EventKey> reported_;
  std::size_t reported_before_ = 0;  // every event at a frame before it is reported
  detail::TaskWatch task_;
  std::vector<CertainRelation> relations_;
  std::vector<CertainUsage> usages_;
  ObserverChanges changes_;
  Settled settled_;
  std::size_t evaluations_ = 0;
  double last_evaluation_ = 0.0;
  bool evaluated_ = false, finished_ = false;
  bool restart_ = false;                  // an evaluation threw: the next one starts from nothing kept
  bool broken_ = false;                   // ... after history was released: it cannot
  std::size_t released_ = 0;              // the history before this frame is released
  std::optional<Settled> first_settled_;  // the settled scan of the kept first-round state
};

template <typename Scalar>
std::vector<CertainEvent> Observer<Scalar>::evaluate(bool end) {
  // The knowledge runs from the frames the last evaluation settled (not at the end: there it
  // runs whole, so that the result is observe()'s in every field).
  // That state is brought up to date in place and moved into the new result (no copy).
  auto& ks = caches_.states;
  ks.last = {};
  ks.first = {};
  // With history released the end too runs in place: a whole run would read it.
  if (evaluated_ && (!end || released_ > 0) && !restart_) {
    ks.last.done = &result_.state;
    ks.last.from = settled_.knowledge;
    ks.last.movement_from = settled_.reset;
    ks.last.filled = result_.knowledge.filled;
    if (first_settled_) {  // the last gate's first round, kept (its own settled frame)
      ks.first.done = &ks.round1;
      ks.first.from = first_settled_->knowledge;
      ks.first.movement_from = first_settled_->reset;
      ks.first.filled = ks.round1_report.filled;
      ks.first.slot = 1;
    }
  }
  // At the end the knowledge runs whole on a copy of the raw state: into the last state's
  // buffers, not beside them (a strict refusal is to leave the result as it was).
  if (end && released_ == 0 && !options_.observe.strict) caches_.raw.give_spare(std::move(result_.state));
  try {
    result_ = detail::observe_with(seq_, options_.observe, &caches_);
  } catch (...) {
    // The state may be part-way updated: the next evaluation computes everything anew (not
    // possible once history is released).
    caches_ = {};
    caches_.states.no_round1 = options_.release_history;
    first_settled_.reset();
    restart_ = true;
    broken_ = released_ > 0;
    throw;
  }
  restart_ = false;
  if (end) caches_.raw.drop_spare();  // a spare the evaluation did not need is not kept
  ks.last = {};
  ks.first = {};
  first_settled_.reset();
  if (ks.keep_round1 && !end) {
    first_settled_ = detail::settled_state(ks.round1, nullptr, nullptr, near_detection());
  } else {
    ks.round1 = {};  // not needed: the next first round starts from the final state
  }
  ++evaluations_;
  evaluated_ = true;
  const std::size_t nf = seq_.frame_count();
  last_evaluation_ = static_cast<double>(seq_.times().back());
  std::size_t read_from = 0;  // the first frame the settled scan read
  if (end) {
    settled_.frame = settled_.knowledge = nf;
    settled_.movement.assign(seq_.object_count(), nf);
    settled_.reset.assign(seq_.object_count(), nf);
  } else {
    settled_ = detail::settled_state(result_.state, &read_from, &hidden_reads_, near_detection());
  }
  std::vector<CertainEvent> out;
  std::size_t stop_frame = nf, stop_object = 0;  // the stop last judged (a Load or Box follows it)
  bool stop_certain = false;
  // The events before reported_before_ were all reported (sorted by frame: skipped).
  const auto first = std::lower_bound(result_.events.begin(), result_.events.end(), reported_before_,
                                      [](const Event& e, std::size_t f) { return e.frame < f; });
  for (auto it = first; it != result_.events.end(); ++it) {
    const Event& e = *it;
    if (!end && e.frame >= settled_.frame) break;  // sorted by frame: nothing later is certain
    if (reported_.count(detail::event_key(e)) != 0) continue;
    if (!end) {
      bool certain = false;
      if (e.type == EventType::Start) {
        certain = detail::is_certain(result_.state, e, settled_);
      } else {
        if (e.frame != stop_frame || e.object != stop_object) {
          stop_certain = detail::is_certain(result_.state, e, settled_);
          stop_frame = e.frame, stop_object = e.object;
        }
        certain = stop_certain;
      }
      if (!certain) continue;
    }
    reported_.insert(detail::event_key(e));
    out.push_back({e, nf - 1, last_evaluation_});
  }
  events_.insert(events_.end(), out.begin(), out.end());
  changes_.events = out;
  if (end) {
    task_.finish(result_.task, nf - 1, last_evaluation_, relations_, usages_, changes_);
  } else {
    // ev[x]: x's events before it are final (its movement is) and reported (Settled, TaskWatch).
    std::vector<std::size_t> ev(seq_.object_count());
    for (ObjectIndex k = 0; k < ev.size(); ++k) ev[k] = std::min(settled_.frame, settled_.movement[k]);
    std::size_t unreported = settled_.all();  // the first frame with an event not reported, or less
    const std::size_t ev_max = *std::max_element(ev.begin(), ev.end());  // no later event lowers ev
    for (auto it = first; it != result_.events.end(); ++it) {
      const Event& e = *it;
      if (e.frame >= unreported && e.frame >= ev_max) break;
      if (reported_.count(detail::event_key(e)) != 0) continue;
      ev[e.object] = std::min(ev[e.object], e.frame);
      unreported = std::min(unreported, e.frame);
    }
    // The events before it are final (the state is, before settled_.all()) and reported.
    reported_before_ = std::max(reported_before_, unreported);
    task_.update(result_.state, result_.task, settled_, reported_, ev, seq_.places(), nf - 1,
                 last_evaluation_, relations_, usages_, changes_);
    caches_.gate.set_final(settled_.all());
    if (options_.release_history) {
      // Released now and then, a quarter of the history held at a time: each release moves what
      // is held (O(held)), so a frame costs O(1) of it on average.
      const std::size_t h = horizon(read_from);
      if (h >= released_ + std::max<std::size_t>(64, (nf - released_) / 4)) release(h);
    }
  }
  return out;
}

template <typename Scalar>
std::size_t Observer<Scalar>::horizon(std::size_t read_from) const {
  const InferenceState& s = result_.state;
  const std::size_t nf = s.frame_count(), fin = settled_.all();
  if (fin == 0 || nf == 0) return released_;
  // The knowledge from the settled frame (and the gate's kept first round from its own), and the
  // next settled scan.
  std::size_t h = std::min(detail::knowledge_horizon(s, fin), read_from);
  if (first_settled_)
    h = std::min(h, detail::knowledge_horizon(caches_.states.round1, first_settled_->all()));
  // The gate's blip candidates not decided for good.
  h = std::min(h, caches_.gate.horizon(fin));
  // The events: a stop classified again (unreported, or read past the next start: within
  // 2 gap_max before the settled frame, where the knowledge may start) and each object's next
  // stop (from where its s_M may still change); a LOAD taken in again (a cover).
  std::size_t lo = fin;
  while (lo > s.first_frame() && s.states.time(fin - 1) - s.states.time(lo - 1) <= 2.0 * s.params.gap_max)
    --lo;
  // What is read before an unseen run in which something hides an object (the rest before it,
  // the scan's stop before it) is read only if the history is not released into that run (then
  // release_state() keeps it): (object, first frame read), checked once h is known.
  std::vector<std::pair<ObjectIndex, std::size_t>> conditional = hidden_reads_;
  const auto unseen_from = [&](ObjectIndex k, std::size_t n) {  // the start of k's unseen run holding n-1
    while (n > s.first_frame() && !s.rec(k, n - 1)) --n;
    return n;
  };
  const auto& events = result_.events;
  const auto& reach = caches_.events.reach;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    const bool again = (i < reach.size() && reach[i] >= lo) || e.frame >= reported_before_ ||
                       e.frame >= caches_.task.at || reported_.count(detail::event_key(e)) == 0;
    if (!again) continue;
    if (e.type == EventType::Stop) h = std::min(h, detail::stop_reads_from(s, e.object, e.frame));
    if (e.type == EventType::Load && e.other) {
      const ObjectIndex o = *e.other;  // the cover's reads of o, before o's hiding, as below
      const std::size_t u = unseen_from(o, std::min(e.frame + 1, nf)), r = detail::cover_reads_from(s, e);
      h = std::min(h, detail::rest_reads_from(s, e.object, e.frame));
      if (u <= e.frame && r <= u && unseen_from(o, nf) == u)
        conditional.emplace_back(o, r);
      else
        h = std::min(h, r);
    }
  }
  for (ObjectIndex k = 0; k < s.object_count(); ++k) {
    const std::size_t m = std::min(settled_.frame, settled_.movement[k]);
    const std::size_t u = unseen_from(k, nf);  // unseen since u (nf: seen at the end)
    // its next stop, and a later cover over it (its rest before u)
    const std::size_t r = std::min(detail::stop_reads_from(s, k, m), detail::rest_reads_from(s, k, u));
    if (u < nf && r <= u)
      conditional.emplace_back(k, r);
    else
      h = std::min(h, r);
  }
  // The relation tracker kept (its open relations' next steps) and the observer's own.
  for (ObjectIndex k = 0; k < caches_.task.current.size(); ++k) {
    if (!caches_.task.current[k]) continue;
    const Relation& r = caches_.task.relations[*caches_.task.current[k]];
    const std::size_t n = std::max(caches_.task.next[k], r.start_frame + 1);
    h = std::min(h, n - 1);
  }
  for (const auto& c : caches_.task.carry) {
    if (!c.evidence.start && c.scanned == c.start) h = std::min(h, c.start);
  }
  h = std::min(h, task_.horizon(s, result_.task, relations_));
  // The goals (the frame before the first not final) and the slow-motion scan.
  h = std::min({h, fin - 1, reported_before_ > 0 ? reported_before_ - 1 : 0});
  for (const std::size_t n : caches_.slow.scanned) h = std::min(h, n);
  // Where a run that holds h is released into, what reads it later must find what release keeps,
  // and the settled scan's stop before a hidden run is read only if h is not released into it.
  const std::size_t reads_from = h;  // what the stages above read
  for (std::size_t last = h + 1; h != last && h > released_;) {
    last = h;
    h = detail::releasable_at_or_before(s, h, reads_from);
    for (const auto& [k, n] : conditional) {
      if (!(h > n && !s.rec(k, h) && detail::released_unseen_ok(s, k, h))) h = std::min(h, n);
    }
  }
  return std::max(h, released_);
}

template <typename Scalar>
void Observer<Scalar>::release(std::size_t h) {
  detail::release_state(result_.state, h);  // what the runs that hold h showed before it, kept
  caches_.raw.drop_before(h);
  caches_.gate.drop_before(h, seq_);
  if (first_settled_) caches_.states.round1.drop_before(h);
  seq_.release_before(h);
  released_ = h;
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(class Observer<double>)

}  // namespace hifes
