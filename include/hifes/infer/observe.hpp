// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The whole observation phase: track sequence -> state variables -> K1..K6 -> events ->
/// goals and usages, and their PDDL fact strings.

#include <hifes/detail/extern_template.hpp>
#include <hifes/infer/events.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/gate.hpp>
#include <hifes/infer/goals.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_cache.hpp>
#include <hifes/infer/sanity.hpp>
#include <hifes/track/sequence.hpp>

#include <algorithm>
#include <cctype>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hifes {

/// @brief Options of observe(): parameters, rule switches, the departures from the paper, and
/// what to keep for a study.
struct ObserveOptions {
  /// The parameters. Precedence, lowest first: the defaults; the track's `# param` lines (with
  /// track_params); every parameter here that differs from its default (explicit, so it wins).
  Parameters params;
  KnowledgeSwitches rules;  ///< which of K1..K6 run (all by default)
  /// Run the detection gate (gate.hpp) first. On by default; off in paper().
  bool gate = true;
  /// The readings and extensions past the paper's text (docs/algorithm.md, "Departures").
  Extensions ext{};
  /// Keep the state before the knowledge passes (after the gate) in ObserveResult::raw.
  bool keep_raw = false;
  /// Called after each pass of the fixpoint (run_knowledge()).
  KnowledgeHook hook{};
  /// Apply the track's `# param` lines (TrackSequence::params()) under the explicit ones.
  bool track_params = true;
  /// Refuse a track with any sanity warning (sanity_warnings(), and slow motion): InvalidArgument
  /// with its message. The no-place warning, about the outcome (an object that ends in no place),
  /// is not refused.
  bool strict = false;
  /// Which pairs the state stores (StateSet): those whose objects come within d_near (the
  /// default), or all (the dense representation: the same result, more memory).
  PairStorage pair_storage = PairStorage::Interacting;

  /// @brief The paper's method alone: no gate, no K6, every entry of Extensions off
  /// (Extensions::none()), with @p params.
  [[nodiscard]] static ObserveOptions paper(const Parameters& params = {}) {
    ObserveOptions o;
    o.params = params;
    o.gate = false;
    o.rules.k6 = false;
    o.ext = Extensions::none();
    return o;
  }
  /// @brief Switches off what @p name names, case-insensitive: a rule "k1".."k6", "gate", or an
  /// extension of Extensions::names (dashes or underscores). @return false when nothing has
  /// that name (and nothing is changed).
  [[nodiscard]] bool disable(const std::string& name) {
    std::string low = name;
    for (auto& c : low) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    bool* rule = low == "k1"     ? &rules.k1
                 : low == "k2"   ? &rules.k2
                 : low == "k3"   ? &rules.k3
                 : low == "k4"   ? &rules.k4
                 : low == "k5"   ? &rules.k5
                 : low == "k6"   ? &rules.k6
                 : low == "gate" ? &gate
                                 : nullptr;
    if (rule != nullptr) {
      *rule = false;
      return true;
    }
    return ext.set(low.c_str(), false);
  }
  /// @brief True when these options are the paper's method (paper(), whatever the parameters).
  [[nodiscard]] bool is_paper() const {
    KnowledgeSwitches k;
    k.k6 = false;
    return !gate && rules == k && ext == Extensions::none();
  }
};

/// @brief @p goals as sorted PDDL facts with the names @p objects: "(at dish-green shelf)",
/// "(on a b)", "(in a b)".
[[nodiscard]] HIFES_INLINE std::vector<std::string> goal_strings(const std::vector<std::string>& objects,
                                                                 const std::vector<Goal>& goals)
#if HIFES_BODIES
{
  std::vector<std::string> out;
  for (const auto& g : goals) {
    switch (g.kind) {
      case GoalKind::At: out.push_back("(at " + objects.at(g.object) + " " + g.place + ")"); break;
      case GoalKind::On:
        out.push_back("(on " + objects.at(g.object) + " " + objects.at(*g.other) + ")");
        break;
      case GoalKind::In:
        out.push_back("(in " + objects.at(g.object) + " " + objects.at(*g.other) + ")");
        break;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}
#else
    ;
#endif

/// @brief Everything observe() found, including the full state for timelines and explanations.
struct ObserveResult {
  std::vector<std::string>
      objects;           ///< the object names, in the track's order (the indices of everything else)
  InferenceState state;  ///< the state variables after the knowledge, positions, velocities and estimates
  /// With ObserveOptions::keep_raw: the state before the knowledge passes (the raw state
  /// variables of the gated track, its positions and velocities).
  std::optional<InferenceState> raw;
  /// The detections the gate dropped (empty with the gate off); the state is built without them.
  GateReport gate;
  /// Units and order mistakes and other implausible input (sanity_warnings()).
  std::vector<Warning> warnings;
  KnowledgeReport knowledge;  ///< what the fixpoint of K1..K6 did (rounds, values filled per rule)
  std::vector<Event> events;  ///< the events (start, stop, put on, put into), in frame order
  LearnedTask task;           ///< the relations, goals and usages learned

  /// @brief The goal facts as sorted, lower-case PDDL: "(at dish-green shelf)", "(on a b)".
  [[nodiscard]] std::vector<std::string> goal_strings() const {
    return hifes::goal_strings(objects, task.goals);
  }
  /// @brief The usage facts, sorted and distinct: "(as-mat dish-green)". With @p question_mark,
  /// the paper's spelling "(as-mat? dish-green)" (for people; PDDL tools reject it).
  [[nodiscard]] std::vector<std::string> usage_strings(bool question_mark = false) const {
    std::vector<std::string> out;
    for (const auto& u : task.usages) {
      out.push_back(std::string("(") + to_string(u.kind) + (question_mark ? "? " : " ") + objects[u.object] +
                    ")");
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
};

/// @brief The parameters for @p seq: @p base with the track's `# param` lines applied.
/// @throws InvalidArgument on an unknown parameter name or an out-of-range value.
template <typename Scalar>
[[nodiscard]] Parameters parameters_for(const TrackSequence<Scalar>& seq, Parameters base = {}) {
  base.apply(seq.params());
  return base;
}

/// @brief The parameters observe() uses for @p seq: @p options.params, with the track's `# param`
/// lines applied (if options.track_params) to every parameter that options.params leaves at its
/// default. So: defaults < the file < explicit options.
/// @throws InvalidArgument on an unknown parameter name or an out-of-range value in the track.
template <typename Scalar>
[[nodiscard]] Parameters effective_parameters(const TrackSequence<Scalar>& seq,
                                              const ObserveOptions& options) {
  Parameters p = options.params;
  if (!options.track_params) return p;
  const Parameters defaults;
  for (const auto& [name, value] : seq.params()) {
    if (p.get(name) == defaults.get(name)) p.set(name, value);
  }
  return p;
}

namespace detail {
/// A warning for each object that ends in no place (LearnedTask::unplaced): without one, its
/// goal would be missing with nothing said.
HIFES_INLINE void add_unplaced_warnings(ObserveResult& r)
#if HIFES_BODIES
{
  const auto& s = r.state;
  if (s.frame_count() == 0) return;
  const std::size_t last = s.frame_count() - 1;
  const double t = s.states.time(last);
  for (const ObjectIndex o : r.task.unplaced) {
    const Eigen::Vector3d p = s.estimate(o, last);
    const bool seen = s.states.object(o).recognizability[last] == Recognizability::Rec;
    std::string where = "no position";
    if (p.allFinite())
      where = std::string(seen ? "seen" : "estimated") + " at (" + format_rounded(p.x(), 3) + ", " +
              format_rounded(p.y(), 3) + ", " + format_rounded(p.z(), 3) + ") m";
    r.warnings.push_back({WarningCode::NoPlace,
                          "object '" + r.objects[o] + "' ends in no place (" + where +
                              " at the last frame, " + format_rounded(t, 2) +
                              " s) and on or in nothing: it has no goal (still held when the recording "
                              "ended, or a place the track does not declare)",
                          o, last, t});
  }
}
#else
    ;
#endif

/// The slow-motion scan of one object (WarningCode::SlowMotion): its first run of frames without
/// s_M = Yes over which it is seen more than a_disp from where the run first saw it.
struct SlowScan {
  bool open = false;      // in a run without s_M = Yes
  std::size_t start = 0;  // its first frame
  Eigen::Vector3d first = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::optional<std::size_t> found;  // the frame where it was seen beyond a_disp (the run: start)
  double distance = 0.0;             // how far from the first seen position, there (m)
  void step(const InferenceState& s, const Timeline<Movement>& moving, ObjectIndex k, std::size_t n) {
    if (found) return;
    if (moving[n] == Movement::Yes) {
      open = false;
      return;
    }
    if (!open)
      open = true, start = n, first = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    if (!s.rec(k, n)) return;
    const Eigen::Vector3d& p = s.position[k][n];
    if (!first.allFinite()) {
      first = p;
      return;
    }
    const double d = (p - first).norm();
    if (d > s.params.a_disp) found = n, distance = d;
  }
};

/// What the slow-motion scan keeps between the Observer's evaluations: each object's scan over
/// the frames before `scanned` (final ones).
struct SlowCache {
  std::vector<SlowScan> scan;
  std::vector<std::size_t> scanned;
};

/// A warning for each object that moved too slowly to be seen moving (SlowScan), the frames
/// before @p from (before min(from, (*object_from)[k]) for object k, if given: Settled::reset)
/// read from @p cache (if not null; they are final). @return whether any was added.
HIFES_INLINE bool add_slow_motion_warnings(ObserveResult& r, SlowCache* cache, std::size_t from,
                                           const std::vector<std::size_t>* object_from = nullptr)
#if HIFES_BODIES
{
  const auto& s = r.state;
  const std::size_t no = s.object_count(), nf = s.frame_count();
  SlowCache fresh;
  SlowCache& c = cache != nullptr ? *cache : fresh;
  if (c.scan.size() != no) c.scan.assign(no, {}), c.scanned.assign(no, 0);
  if (object_from != nullptr && object_from->size() != no) object_from = nullptr;
  bool added = false;
  for (ObjectIndex k = 0; k < no; ++k) {
    const std::size_t from_k = object_from != nullptr ? std::min(from, (*object_from)[k]) : from;
    const std::size_t fin = cache != nullptr ? std::min(from_k, nf) : 0;  // final frames: kept
    const auto& moving = s.states.object(k).movement;
    // The frames before scanned[k] were final when scanned (before k's bound then), so they are
    // for good, even where this evaluation's bound lies before them (an object seen again lowers
    // the knowledge's start to where it vanished): the scan goes on, it does not start anew (from
    // frames that may be released).
    for (std::size_t n = c.scanned[k]; n < fin; ++n) c.scan[k].step(s, moving, k, n);
    c.scanned[k] = std::max(c.scanned[k], fin);
    SlowScan t = c.scan[k];
    for (std::size_t n = c.scanned[k]; n < nf; ++n) t.step(s, moving, k, n);
    if (!t.found) continue;
    const double t0 = s.states.time(t.start), t1 = s.states.time(*t.found);
    r.warnings.push_back({WarningCode::SlowMotion,
                          "object '" + r.objects[k] + "' is seen " + format_rounded(t.distance, 3) +
                              " m from where it was at " + format_rounded(t0, 2) + " s by " +
                              format_rounded(t1, 2) + " s without moving at v_thr (" +
                              format_number(s.params.v_thr) +
                              " m/s) or faster: a motion that slow is not seen as one, and no event came of "
                              "it; a lower v_thr (--v-thr) sees it",
                          k, *t.found, t1});
    added = true;
  }
  return added;
}
#else
    ;
#endif

/// What observe_with() keeps between the Observer's evaluations of a growing track.
template <typename Scalar>
struct ObserveCache {
  RawStateCache<Scalar> raw;   ///< the raw state
  GateCache<Scalar> gate;      ///< the gate's coincide and speed decisions
  SanityCache<Scalar> sanity;  ///< the sanity scan and the median frame period
  EventCache events;           ///< the last evaluation's events and what each read
  TaskCache task;              ///< the relation tracker and carrying evidence over final frames
  SlowCache slow;              ///< the slow-motion scan over final frames
  /// Where the knowledge may start: the last evaluation's state (brought up to date in place and
  /// moved into the result), its settled frame and its values filled, and its gate's first round
  /// (set by the Observer before each evaluation; none at the end, which runs it whole).
  KnowledgeStates states{};
};

/// observe(), with the raw state, the gate's decisions and the sanity scan kept in @p caches from
/// one call to the next (if not null): the Observer's evaluations of a growing track
/// (RawStateCache, GateCache, SanityCache), the knowledge computed in place in the last
/// evaluation's states (KnowledgeStates, the final one moved into the result; not with
/// keep_raw, a hook or strict), and the events and relations before its start kept
/// (EventCache, TaskCache). The same result either way.
template <typename Scalar>
[[nodiscard]] ObserveResult observe_with(const TrackSequence<Scalar>& seq, const ObserveOptions& given,
                                         ObserveCache<Scalar>* caches) {
  RawStateCache<Scalar>* cache = caches != nullptr ? &caches->raw : nullptr;
  // The knowledge in place from the last evaluation's settled frames, unless every pass is to be
  // seen, or a strict refusal is to leave that state as it was.
  KnowledgeStates* states = nullptr;
  if (caches != nullptr) {
    caches->states.result = nullptr;
    caches->states.keep_round1 = false;
    if (!given.keep_raw && !given.hook && !given.strict && caches->states.last.done != nullptr)
      states = &caches->states;
  }
  ObserveOptions options = given;
  options.params = effective_parameters(seq, given);
  ObserveResult r;
  r.objects = seq.object_names();
  std::optional<InferenceState> done;                     // the gate's last round may already have run K1..K6
  const bool reuse = !options.keep_raw && !options.hook;  // else the knowledge runs here, observed
  const Accepted* mask = nullptr;
  std::optional<Accepted> accepted;
  if (options.gate) {
    // What the gate accepts is read through a mask: the track is not copied.
    accepted = gate_accepted(seq, options.params, &r.gate, options.rules, reuse ? &done : nullptr,
                             &r.knowledge, options.ext, options.pair_storage, cache,
                             caches != nullptr ? &caches->gate : nullptr, states);
    mask = caches != nullptr ? caches->gate.mask() : accepted ? &*accepted : nullptr;
  }
  // The raw state, with what the gate changed since it was last read (the gate's rounds read it).
  const auto raw_state = [&]() -> const InferenceState& {
    const auto& raw = cache->update(seq, options.params, options.ext, options.pair_storage, mask,
                                    options.gate ? &caches->gate.touched() : nullptr);
    if (options.gate) caches->gate.untouch();
    return raw;
  };
  const bool known =
      done.has_value() || (states != nullptr && states->result != nullptr);  // the knowledge ran
  if (!known && states != nullptr) {
    InferenceState& st = knowledge_on(raw_state(), *cache, &states->last, options.rules, done, r.knowledge);
    if (&st == states->last.done)
      states->result = &st;  // in place; else in `done`
    else
      ++states->copies;
  } else if (!known) {
    if (cache != nullptr) {
      (void)raw_state();  // brought up to date
      std::optional<InferenceState> copy;
      cache->copy_into(copy);  // into the spare's buffers, if one was given
      r.state = std::move(*copy);
    } else {
      r.state = options.gate ? inference_state(seq, options.params, options.ext, options.pair_storage, mask)
                             : make_inference_state(seq, options.params, options.ext, options.pair_storage);
    }
  }
  if (options.keep_raw) r.raw = r.state;
  // strict: the refusal, with the first of the warnings from @p first on
  const auto refuse = [&r](std::size_t first) {
    std::string msg = "strict: " + r.warnings[first].message;
    const std::size_t more = r.warnings.size() - first - 1;
    if (more > 0) msg += " (and " + std::to_string(more) + " more warnings)";
    throw InvalidArgument(msg);
  };
  r.warnings = caches != nullptr ? caches->sanity.warnings(seq, r.gate) : sanity_warnings(seq, r.gate);
  if (options.strict && !r.warnings.empty()) refuse(0);
  // The events and the task go on from the last evaluation's where the knowledge did (in its
  // final state: the frames before its start are that state's).
  std::size_t from = 0;
  // per object, where its own s_M is final (KnowledgeStart::movement_from), if given
  const std::vector<std::size_t>* object_from = nullptr;
  if (states != nullptr && states->result != nullptr) {
    if (states->result == states->last.done) {
      from = states->last.from;
      if (!states->last.movement_from.empty()) object_from = &states->last.movement_from;
    }
    if (states->result == &states->round1) caches->raw.merge_dirty();  // it is the final state now
    r.state = std::move(*states->result);  // in place, on this very track, with these rules
  } else if (done) {
    r.state = std::move(*done);  // on this very track, with these rules
  } else {
    r.knowledge = run_knowledge(r.state, options.rules, options.hook);
  }
  if (caches != nullptr) {
    r.events = extract_events_from(r.state, caches->events, from, object_from);
    // the relation tracker from where every object's s_M is final
    std::size_t task_from = from;
    if (object_from != nullptr) {
      for (const std::size_t f : *object_from) task_from = std::min(task_from, f);
    }
    r.task = learn_task_from(r.state, r.events, caches->events.reach, seq.places(), caches->task, task_from);
  } else {
    r.events = extract_events(r.state);
    r.task = learn_task(r.state, r.events, seq.places());
  }
  // Warnings that need the state: slow motion (about the input, so refused by strict), and an
  // object that ends in no place (about the outcome: not refused).
  const std::size_t before = r.warnings.size();
  if (add_slow_motion_warnings(r, caches != nullptr ? &caches->slow : nullptr, from, object_from) &&
      options.strict)
    refuse(before);
  add_unplaced_warnings(r);
  return r;
}
}  // namespace detail

/// @brief Runs the detection gate (unless switched off), then Hi-Fes, on @p seq with @p options
/// and the track's own `# param` lines (effective_parameters()).
/// @throws InvalidArgument if the sequence is empty, the parameters are invalid, or (strict) a
///         sanity warning is raised.
template <typename Scalar>
[[nodiscard]] ObserveResult observe(const TrackSequence<Scalar>& seq, const ObserveOptions& given = {}) {
  return detail::observe_with<Scalar>(seq, given, nullptr);
}

// The compiled mode (detail/extern_template.hpp).
HIFES_EXTERN_TEMPLATE(ObserveResult observe<double>(const TrackSequence<double>&, const ObserveOptions&))

}  // namespace hifes
