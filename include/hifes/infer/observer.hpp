// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The online observer: frames pushed one at a time, each event reported as soon as no
/// later frame can change it, and at the end exactly what observe() gives on the whole stream.

#include <hifes/errors.hpp>
#include <hifes/infer/events.hpp>
#include <hifes/infer/observe.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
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

/// @brief How far the state of an observed prefix is final (Observer::settled()): what observe()
/// gives before these frames it gives there on every longer stream.
struct Settled {
  /// Recognizability (after the gate), S_D, S_H and occluders are final before this frame.
  std::size_t frame = 0;
  /// Per object: its s_M and estimate, and S_C of its pairs, are final before
  /// min(frame, movement[k]) (and S_C before the smaller of its two objects').
  std::vector<std::size_t> movement;
  /// @brief The frame before which every value is final: the least of all.
  [[nodiscard]] std::size_t all() const noexcept {
    std::size_t f = frame;
    for (const std::size_t m : movement) f = std::min(f, m);
    return f;
  }
};

namespace detail {
/// How far the state of an observed prefix is final (Settled). What may still change, rule by
/// rule (docs/algorithm.md, "Online"):
/// - everything in the last `tail` seconds: 2 v_window (the velocities, so s_M and S_C), gap_max
///   (K1's look-ahead, the gate's speed rule), gate_blip + gate_isolation (the blip rule), and
///   gap_max before the earliest change (K1's bridge writes back that far);
/// - per object, a seen run that may still be dropped as a blip (short, with only unseen or
///   recent frames after it), and what lies after it; everything of an object not yet seen
///   outside the tail (K6 decides its hiding at its first sighting);
/// - movement: an unseen run that nothing hides, open or ended in the tail (K4 decides it at
///   its end); in a One-way run, the hidden object's values from the first frame at which K5 is
///   not yet decided (the front moves, and has not yet moved more than a_disp, or is itself not
///   final); the estimates of objects hidden by one whose estimate may change.
class SettledScan {
 public:
  explicit SettledScan(const InferenceState& s)
      : s_(s),
        times_(s.states.times()),
        p_(s.params),
        tail_(2.0 * p_.v_window + p_.gap_max + p_.gate_blip + p_.gate_isolation) {}

  Settled run() const {
    const std::size_t nf = s_.frame_count();
    Settled out;
    out.movement.assign(s_.object_count(), nf);
    if (nf == 0) return out;
    std::size_t frame = static_cast<std::size_t>(
        std::upper_bound(times_.begin(), times_.end(), times_.back() - tail_) - times_.begin());
    for (ObjectIndex k = 0; k < s_.object_count(); ++k)
      frame = std::min(frame, walk_back(k, out.movement[k]));
    // K1's bridge and held position write up to gap_max before the frame they start at.
    if (frame < nf) {
      const double from = times_[frame];
      while (frame > 0 && from - times_[frame - 1] <= p_.gap_max) --frame;
      if (frame > 0) --frame;
    }
    out.frame = frame;
    for (auto& m : out.movement) m = std::min(m, frame);
    // K5 and the estimates of hidden objects, until nothing changes (a stack: the one below
    // follows the one above).
    while (k5_pass(out)) {
    }
    return out;
  }

 private:
  bool in_tail(std::size_t n) const { return times_.back() - times_[n] < tail_; }

  // The first frame of object k that may change, walking back from the end over unseen runs and
  // the seen runs that may yet be dropped as a blip (short) or that began in the tail; lowers
  // @p movement to an unseen run that K4 decides only at its end.
  std::size_t walk_back(ObjectIndex k, std::size_t& movement) const {
    const std::size_t nf = s_.frame_count();
    std::size_t x = nf, earliest = nf;
    while (x > 0) {
      if (!s_.rec(k, x - 1)) {
        const std::size_t e = x;  // an unseen run [x, e), open or before a seen run that may change
        while (x > 0 && !s_.rec(k, x - 1)) --x;
        bool hidden = false;  // K4 leaves a run in which something hides k to K5
        for (std::size_t t = x; t < e && !hidden; ++t) hidden = s_.occluder[k][t] != no_object;
        if (!hidden && x > 0 && (e == nf || in_tail(e))) movement = std::min(movement, x);
        continue;
      }
      std::size_t s0 = x;  // the seen run [s0, x)
      while (s0 > 0 && s_.rec(k, s0 - 1)) --s0;
      if (times_[x - 1] - times_[s0] > p_.gate_blip && !in_tail(s0)) break;
      earliest = x = s0;
    }
    return x == 0 ? 0 : earliest;  // not yet seen outside the tail: K6 and its first estimates
  }

  // One pass over the One-way runs: lowers the hidden object's movement bound where K5 is not
  // yet decided or its estimate follows a front that may change. True if anything was lowered.
  bool k5_pass(Settled& out) const {
    const std::size_t nf = s_.frame_count();
    auto& mov = out.movement;
    bool changed = false;
    const auto lower = [&](ObjectIndex k, std::size_t n) {
      if (n < mov[k]) mov[k] = n, changed = true;
    };
    for (std::size_t i = 0; i < s_.states.stored_pair_count(); ++i) {
      for_each_k5_run(s_, s_.states.stored_at(i),
                      [&](ObjectIndex a, ObjectIndex b, std::size_t n, std::size_t e, std::size_t m) {
                        const std::size_t final_a = mov[a];  // a's movement and estimate are final before it
                        if (final_a < e) lower(b, std::max(n, final_a));  // b's estimate follows a's
                        if (m == e) return;                               // K5 fills from m
                        double moved = 0.0;
                        for (std::size_t t = m; t < std::min(e, final_a); ++t)
                          moved = std::max(moved, (s_.estimate(a, t) - s_.estimate(a, m)).norm());
                        const bool open = e == nf || in_tail(e) || e >= out.frame;
                        // Moved more than a_disp: decided, b moves as a does (final where a's
                        // movement is). Else, undecided: final only where a is still (K5 gives No
                        // there either way).
                        if (moved > p_.a_disp || (!open && final_a >= e)) return;
                        const auto& ma = s_.states.object(a).movement;
                        std::size_t t = m;
                        while (t < std::min(e, final_a) && ma[t] == Movement::No) ++t;
                        lower(b, t);
                      });
    }
    return changed;
  }

  const InferenceState& s_;
  const std::vector<double>& times_;
  const Parameters& p_;
  double tail_;
};

/// How far the state @p s of an observed prefix is final (SettledScan).
inline Settled settled_state(const InferenceState& s) { return SettledScan(s).run(); }

/// True when no later frame can change event @p e of @p s, given @p settled: everything
/// deciding it reads (up to its reach: classify_stop()) is final, the movement of its object
/// and of every object it may be put on or into included.
inline bool is_certain(const InferenceState& s, const Event& e, const Settled& settled) {
  std::size_t reach = e.frame;
  if (e.type != EventType::Start) (void)classify_stop(s, e.object, e.frame, &reach);
  if (reach >= settled.frame || reach >= settled.movement[e.object]) return false;
  if (e.type == EventType::Start) return true;
  for (ObjectIndex j = 0; j < s.object_count(); ++j) {
    if (j != e.object && s.states.is_stored(e.object, j) && reach >= settled.movement[j]) return false;
  }
  return true;
}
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
/// Latency at the defaults: about 3-3.5 s after an event (the rules' windows, 2.3 s, plus
/// gap_max and up to one period; measured 2.8-3.6 s on the shipped tracks); longer while an
/// object involved is unseen with nothing hiding it (until it is seen again, or the stream
/// ends), while K5 cannot yet tell whether a hidden object moves with what hides it, and for a
/// put-on from above that only a later carrying confirms (visible support: until the object
/// below moves again). docs/algorithm.md, "Online", has each rule's window.
///
/// Cost: each evaluation observes the whole stream so far, so the cost of a frame grows with
/// the stream's length (tests/bench/bench_inference.cpp, BM_ObserverPush); memory is that of
/// the track plus one observe() result.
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
    if (!(options_.period >= 0.0) || !std::isfinite(options_.period))
      throw InvalidArgument("Observer: expected a period >= 0 s, got " +
                            detail::format_number(options_.period));
    for (const auto frame : header) {
      std::vector<ObservationType> obs(frame.begin(), frame.end());
      (void)push(frame.time(), obs);
    }
  }

  /// @brief Pushes the next frame: one observation per object, in object order. @return the
  /// events that became certain with it, in frame order (often none).
  /// @throws InvalidArgument as TrackSequence::append_frame (and the observer is unchanged), or
  /// after finish(); what observe() throws (a sequence beyond the inference limits; a sanity
  /// warning with ObserveOptions::strict; the frame stays pushed, and the next push evaluates again).
  std::vector<CertainEvent> push(Scalar time, const std::vector<ObservationType>& frame) {
    if (finished_) throw InvalidArgument("Observer::push: the stream has ended (finish() was called)");
    seq_.append_frame(time, frame);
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
    auto out = evaluate(true);
    finished_ = true;
    return out;
  }

  /// @brief observe() on the frames so far at the last evaluation (after finish(): on the whole
  /// stream). Its events and goals past settled_frame() are provisional until then.
  [[nodiscard]] const ObserveResult& result() const noexcept { return result_; }
  /// @brief Every event reported so far, in the order reported.
  [[nodiscard]] const std::vector<CertainEvent>& events() const noexcept { return events_; }
  /// @brief How far the state no longer changes, as of the last evaluation (everything after
  /// finish()).
  [[nodiscard]] const Settled& settled() const noexcept { return settled_; }
  /// @brief The frame before which no value changes any more: settled().all().
  [[nodiscard]] std::size_t settled_frame() const noexcept { return settled_.all(); }
  /// @brief How many times observe() has run.
  [[nodiscard]] std::size_t evaluations() const noexcept { return evaluations_; }
  /// @brief The frames pushed so far, with the header's places and parameters.
  [[nodiscard]] const TrackSequence<Scalar>& track() const noexcept { return seq_; }
  /// @brief True after finish().
  [[nodiscard]] bool finished() const noexcept { return finished_; }

 private:
  using Key = std::tuple<std::size_t, int, ObjectIndex, ObjectIndex>;
  static Key key_of(const Event& e) {
    return {e.frame, static_cast<int>(e.type), e.object, e.other.value_or(no_object)};
  }

  std::vector<CertainEvent> evaluate(bool end) {
    result_ = observe(seq_, options_.observe);
    ++evaluations_;
    evaluated_ = true;
    const std::size_t nf = seq_.frame_count();
    last_evaluation_ = static_cast<double>(seq_.times().back());
    if (end) {
      settled_.frame = nf;
      settled_.movement.assign(seq_.object_count(), nf);
    } else {
      settled_ = detail::settled_state(result_.state);
    }
    std::vector<CertainEvent> out;
    std::size_t stop_frame = nf, stop_object = 0;  // the stop last judged (a Load or Box follows it)
    bool stop_certain = false;
    for (const Event& e : result_.events) {
      if (!end && e.frame >= settled_.frame) break;  // sorted by frame: nothing later is certain
      if (reported_.count(key_of(e)) != 0) continue;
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
      reported_.insert(key_of(e));
      out.push_back({e, nf - 1, last_evaluation_});
    }
    events_.insert(events_.end(), out.begin(), out.end());
    return out;
  }

  ObserverOptions options_;
  TrackSequence<Scalar> seq_;
  ObserveResult result_;
  std::vector<CertainEvent> events_;
  std::set<Key> reported_;
  Settled settled_;
  std::size_t evaluations_ = 0;
  double last_evaluation_ = 0.0;
  bool evaluated_ = false, finished_ = false;
};

}  // namespace hifes
