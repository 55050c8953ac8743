// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The raw inference state of a growing track, kept from one evaluation to the next
/// (detail; the Observer's): each update computes only the frames that new frames or changed
/// detections reach, and gives what make_inference_state() gives on the whole track, to the bit.

#include <hifes/detail/grow.hpp>
#include <hifes/detail/sweep.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_state.hpp>
#include <hifes/infer/state_variables.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hifes::detail {

/// The raw InferenceState (inference_state(): the state variables as observed, the positions,
/// no occluder, no estimate) of a track that grows frame by frame, with a gate whose accepted
/// detections may change anywhere. update() returns what inference_state() returns on the same
/// arguments but the positions and the occluders (one empty list each per object: the track holds
/// the positions, and the occluders are none, so the state the knowledge runs on gets them from
/// there, position_fill() and complete(), rather than a second copy of the track's positions
/// kept here), and costs what the new and changed frames reach:
/// - an object's s_V and position at the frames whose acceptance changed and the new frames; its
///   velocity, s_M and moving velocities from twice v_window before the first of them
///   (object_velocities() reads no farther back);
/// - the stored pairs with such an object, over the same frames (S_D and S_H where either
///   object's detection changed, S_C where either velocity did);
/// - which pairs are stored: the frames at which some pair is Near are counted per pair; a pair
///   counted for the first time is stored (with all its frames, as raw_states() would), one
///   counted no more makes the next update build the state anew (a gate dropping the one Near
///   frame of a pair: rare).
/// Anything else (other parameters, extensions or storage, another track, fewer frames) builds
/// the state anew.
template <typename Scalar>
class RawStateCache {
 public:
  /// inference_state(seq, params, ext, storage, accepted) without the positions and occluders, from what the
  /// last update computed. @p seq must outlive the use of the fills below. @p hint (if not null): per object,
  /// a frame before which @p accepted is what the last update was given (the mask is compared from there on
  /// only).
  const InferenceState& update(const TrackSequence<Scalar>& seq, const Parameters& params,
                               const Extensions& ext, PairStorage storage, const Accepted* accepted,
                               const std::vector<std::size_t>* hint = nullptr) {
    seq_ = &seq;
    if (!reusable(seq, params, ext, storage)) {
      rebuild(seq, params, ext, storage, accepted);
    } else if (!extend(seq, accepted, hint)) {
      rebuild(seq, params, ext, storage, accepted);
    }
    return st_;
  }
  /// The positions of @p k from frame @p from on, as inference_state() has them (the track's
  /// where recognized and accepted, NaN elsewhere), into @p out (resized to the frames; the
  /// frames before @p from untouched). Reads the track of the last update.
  void positions(ObjectIndex k, std::size_t from, FrameVector<Eigen::Vector3d>& out) const {
    const std::size_t nf = st_.frame_count();
    const auto& rec = st_.states.objects()[k].recognizability.values();
    detail::grow(out, nf);
    for (std::size_t n = from; n < nf; ++n)
      out[n] = raw_position(seq_->row(n)[k], rec[n] == Recognizability::Rec);
  }
  /// positions() as sync_final() takes it.
  [[nodiscard]] PositionFill position_fill() const {
    return [this](ObjectIndex k, std::size_t from, FrameVector<Eigen::Vector3d>& out) {
      positions(k, from, out);
    };
  }
  /// The positions and occluders of @p s (a copy of update()'s state): then it is
  /// inference_state()'s.
  void complete(InferenceState& s) const {
    const std::size_t no = st_.object_count(), first = st_.first_frame();
    s.position.resize(no);
    s.occluder.resize(no);
    for (ObjectIndex k = 0; k < no; ++k) {
      s.position[k].assign(first, first, Eigen::Vector3d::Zero());
      positions(k, first, s.position[k]);
      s.occluder[k].assign(first, st_.frame_count(), no_object);
    }
  }
  /// A state whose buffers the next copy of the raw state reuses (copy_into()) instead of
  /// allocating a second state beside the one it replaces (the Observer's result, at the end).
  void give_spare(InferenceState&& s) { spare_ = std::move(s); }
  /// @p out = update()'s state, completed (complete()): into @p out's buffers if it holds a
  /// state, else into the spare's if one was given. The spare is not kept either way.
  void copy_into(std::optional<InferenceState>& out) {
    if (!out && spare_) out = std::move(spare_);
    spare_.reset();
    out = st_;
    complete(*out);
  }
  /// Forgets the spare, if one was given and not used.
  void drop_spare() { spare_.reset(); }
  /// Releases the frames before @p n (InferenceState::drop_before(), the acceptance masks): what an
  /// Observer keeping only the history it may read calls. Afterwards the state is never built
  /// anew (that reads every frame): an update that would is refused (LogicError).
  void drop_before(std::size_t n) {
    st_.drop_before(n);
    for (auto& a : acc_) a.drop_before(st_.first_frame());
  }
  /// Updates that built the state anew (for tests).
  [[nodiscard]] std::size_t rebuilds() const noexcept { return rebuilds_; }
  /// The frames at which the pair {a, b} (a < b) is Near, as counted (Interacting storage; for tests).
  [[nodiscard]] std::uint32_t near_frames(ObjectIndex a, ObjectIndex b) const {
    const std::size_t i = pair_index(ObjectPair{a, b}, st_.object_count());
    return i < near_count_.size() ? near_count_[i] : 0;
  }
  /// Per object, the first frame whose recognizability, position or velocity (so s_M and S_C)
  /// may have changed since the last clear_dirty() of record @p slot (0 after a rebuild):
  /// sync_final()'s `dirty` for the knowledge state that record follows (two are kept).
  [[nodiscard]] const std::vector<std::size_t>& dirty(std::size_t slot = 0) const noexcept {
    return dirty_[slot % 2];
  }
  /// Marks the state as brought into the knowledge state record @p slot follows (sync_final(),
  /// or a copy): nothing changed since.
  void clear_dirty(std::size_t slot = 0) { dirty_[slot % 2].assign(st_.object_count(), st_.frame_count()); }
  /// Record 0 follows the state record 1 followed, or its own (the earlier of the two frames).
  void merge_dirty() {
    for (std::size_t k = 0; k < dirty_[0].size() && k < dirty_[1].size(); ++k)
      dirty_[0][k] = std::min(dirty_[0][k], dirty_[1][k]);
  }

 private:
  bool reusable(const TrackSequence<Scalar>& seq, const Parameters& params, const Extensions& ext,
                PairStorage storage) const {
    const std::size_t cnf = st_.frame_count();
    return valid_ && params == st_.params && ext == st_.ext && storage == storage_ &&
           seq.object_count() == st_.object_count() && seq.frame_count() >= cnf &&
           static_cast<double>(seq.times()[cnf - 1]) == st_.states.time(cnf - 1);
  }

  // Recognized and accepted at n, as the state has it (its s_V).
  bool seen(ObjectIndex k, std::size_t n) const {
    return st_.states.objects()[k].recognizability[n] == Recognizability::Rec;
  }

  void rebuild(const TrackSequence<Scalar>& seq, const Parameters& params, const Extensions& ext,
               PairStorage storage, const Accepted* accepted) {
    if (st_.first_frame() > 0)
      throw std::logic_error("RawStateCache: the raw state would be built anew, but frames before " +
                             std::to_string(st_.first_frame()) + " were released");
    valid_ = false;
    st_ = inference_state(seq, params, ext, storage, accepted);
    for (auto& p : st_.position) FrameVector<Eigen::Vector3d>().swap(p);  // the track has them
    for (auto& o : st_.occluder) FrameVector<std::uint32_t>().swap(o);    // none
    storage_ = storage;
    const std::size_t nf = seq.frame_count(), no = seq.object_count();
    acc_.assign(no, FrameVector<std::uint8_t>(nf, 1));
    for (ObjectIndex k = 0; k < no; ++k) {
      if (accepted != nullptr) acc_[k] = (*accepted)[k];
    }
    for (auto& d : dirty_) d.assign(no, 0);
    near_count_.assign(storage == PairStorage::Interacting ? st_.states.pair_count() : 0, 0);
    for (std::size_t i = 0; i < st_.states.stored_pair_count() && !near_count_.empty(); ++i) {
      const PairStates& ps = st_.states.stored_at(i);
      std::uint32_t c = 0;
      for (std::size_t n = 0; n < nf; ++n) c += ps.distance[n] == Distance::Near ? 1U : 0U;
      near_count_[pair_index(ps.pair, no)] = c;
    }
    ++rebuilds_;
    valid_ = true;
  }

  // The new frames and the changed detections; false when the state must be built anew.
  bool extend(const TrackSequence<Scalar>& seq, const Accepted* accepted,
              const std::vector<std::size_t>* hint) {
    const std::size_t nf = seq.frame_count(), no = seq.object_count(), cnf = st_.frame_count();
    const std::size_t f0 = st_.first_frame();  // the frames before were released (drop_before())
    valid_ = false;  // until the end: a limit error midway leaves the state to be built anew
    check_inference_size(no, nf - f0);
    check_stored_pairs(st_.states.stored_pair_count(), nf - f0);
    const auto& times = seq.times();
    for (std::size_t n = cnf; n < nf; ++n) {
      st_.states.append_frame(static_cast<double>(times[n]));
      for (ObjectIndex k = 0; k < no; ++k) {
      }
    }
    // Per object: the first frame whose detection changed or is new and seen (nf: none), and the
    // first frame whose velocity that reaches.
    changed_.assign(no, nf);
    vfrom_.assign(no, nf);
    mism_.resize(no);
    bool changed_any = false;  // some object changed or is seen in a new frame
    ones_.resize(nf - f0, 1);
    for (ObjectIndex k = 0; k < no; ++k) {
      // The old frames: where the acceptance changed at a recognized frame (the track's old
      // frames never change), found by comparing the masks, which are contiguous (from frame
      // f0, where both begin); from the hint.
      std::size_t c = nf;
      auto& acc = acc_[k];
      HIFES_ASSERT(acc.first() == f0 && (accepted == nullptr || (*accepted)[k].first() == f0));
      const std::uint8_t* now = accepted != nullptr ? (*accepted)[k].data() : ones_.data();
      const std::size_t h =
          std::max(f0, hint != nullptr && hint->size() == no ? std::min((*hint)[k], cnf) : std::size_t{0});
      auto& m = mism_[k];
      m.clear();
      for (std::size_t n = h; n < cnf; ++n) {
        const std::uint8_t* a = acc.data();  // frame f0
        n = f0 +
            static_cast<std::size_t>(std::mismatch(a + (n - f0), a + (cnf - f0), now + (n - f0)).first - a);
        if (n < cnf && seq.row(n)[k].recognized) m.push_back(n);
      }
      if (!m.empty()) c = m.front();
      for (std::size_t n = cnf; n < nf && c == nf; ++n) {
        if (seen_in(seq, accepted, n, k)) c = n;
      }
      detail::grow(acc, nf);
      std::copy(now + (h - f0), now + (nf - f0), acc.data() + (h - f0));
      if (c == nf) continue;
      changed_[k] = c;
      std::size_t v = c;
      const double reach = st_.states.time(c) - 2.0 * st_.params.v_window;
      while (v > f0 && st_.states.time(v - 1) >= reach) --v;
      vfrom_[k] = v;
      for (auto& d : dirty_) d[k] = std::min(d[k], v);
      changed_any = true;
    }
    if (!changed_any) {  // nothing new is seen, nothing changed
      valid_ = true;
      return true;
    }
    // Which stored pairs were Near at the frames about to change (to count them off), read
    // before the objects change.
    for (std::size_t i = 0; i < st_.states.stored_pair_count() && !near_count_.empty(); ++i) {
      const PairStates& ps = st_.states.stored_at(i);
      auto& c = near_count_[pair_index(ps.pair, no)];
      for_each_old(ps.pair, [&](std::size_t n) { c -= ps.distance[n] == Distance::Near ? 1U : 0U; });
    }
    // The objects.
    for (ObjectIndex k = 0; k < no; ++k) {
      if (changed_[k] == nf) continue;
      auto& ok = st_.states.object(k);
      const auto detect = [&](std::size_t n) {
        const bool s = seen_in(seq, accepted, n, k);
        ok.recognizability.observe(n, s ? Recognizability::Rec : Recognizability::Unrec);
      };
      for (const std::size_t n : mism_[k]) detect(n);  // the old frames whose acceptance changed
      for (std::size_t n = std::max(changed_[k], cnf); n < nf; ++n) detect(n);
      velocity_.assign(vfrom_[k], nf, Eigen::Vector3d::Zero());
      object_velocities(seq, st_.params, accepted, k, vfrom_[k], velocity_, rec_, rp_, rt_);
      for (std::size_t n = vfrom_[k]; n < nf; ++n)
        ok.movement.observe(n, movement_of(velocity_[n], st_.params));
      st_.states.set_velocities(k, vfrom_[k], velocity_);
    }
    // The pairs Near at the changed frames now (raw_states(): sweep and prune along x).
    std::vector<std::size_t> fresh;  // pair indices counted for the first time
    if (!near_count_.empty()) {
      const double dn2 = st_.params.d_near * st_.params.d_near;
      const auto count = [&](const Observation<Scalar>* row, std::uint32_t a, std::uint32_t b) {
        if (!near_detections(row[a], row[b], dn2)) return;
        auto& c = near_count_[pair_index(ObjectPair{a, b}, no)];
        if (c == 0 && !st_.states.is_stored(a, b)) fresh.push_back(pair_index(ObjectPair{a, b}, no));
        ++c;
      };
      // The old frames whose acceptance changed (an old detection the gate decided anew), object
      // by object: only their pairs there, tested directly (few), not by a sweep.
      at_.clear();
      for (ObjectIndex k = 0; k < no; ++k) {
        for (const std::size_t n : mism_[k]) at_.emplace_back(n, k);
      }
      std::sort(at_.begin(), at_.end());
      is_changed_.assign(no, 0);
      for (std::size_t i = 0; i < at_.size();) {
        const std::size_t n = at_[i].first, e = i;
        for (; i < at_.size() && at_[i].first == n; ++i) is_changed_[at_[i].second] = 1;
        const Observation<Scalar>* row = seq.row(n);
        for (std::size_t j = e; j < i; ++j) {
          const auto a = static_cast<std::uint32_t>(at_[j].second);
          if (!seen(a, n)) continue;
          for (std::uint32_t b = 0; b < no; ++b) {
            // each pair once: with an unchanged object, or the other changed one after a
            if (b == a || !seen(b, n) || (is_changed_[b] && b < a)) continue;
            count(row, std::min(a, b), std::max(a, b));
          }
        }
        for (std::size_t j = e; j < i; ++j) is_changed_[at_[j].second] = 0;
      }
      // The new frames: every pair seen there.
      for (std::size_t n = cnf; n < nf; ++n) {
        const Observation<Scalar>* row = seq.row(n);
        sweep_pairs(
            no, [&](std::size_t k) { return seen(static_cast<ObjectIndex>(k), n); },
            [row](std::size_t k) { return static_cast<double>(row[k].position.x()); }, st_.params.d_near,
            order_, [&](std::uint32_t a, std::uint32_t b) { count(row, a, b); });
      }
      for (std::size_t i = 0; i < st_.states.stored_pair_count(); ++i) {
        // A stored pair no longer Near anywhere: raw_states() would not store it.
        if (near_count_[pair_index(st_.states.stored_at(i).pair, no)] == 0) return false;
      }
    }
    // The stored pairs with a changed object, over the frames that changed (a new stored pair:
    // all its frames, after it is stored with its derived values).
    for (std::size_t i = 0; i < st_.states.stored_pair_count(); ++i) {
      PairStates& ps = st_.states.stored_at(i);
      const ObjectIndex a = ps.pair.first, b = ps.pair.second;
      if (std::min(changed_[a], changed_[b]) < nf) {
        for_each_old(ps.pair, [&](std::size_t n) { write_pair(seq, ps, n, n + 1); });
        write_pair(seq, ps, cnf, nf);
      }
      const std::size_t vfrom = std::min(vfrom_[a], vfrom_[b]);
      const PairView derived(st_.states, ps.pair);
      for (std::size_t n = vfrom; n < nf; ++n) ps.co_movement.observe(n, derived.co_movement[n]);
    }
    std::sort(fresh.begin(), fresh.end());
    fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
    check_stored_pairs(st_.states.stored_pair_count() + fresh.size(), nf - f0);
    for (const std::size_t index : fresh) {
      const PairView any = st_.states.pair_at(index);
      PairStates& ps = st_.states.stored_pair(any.pair.first, any.pair.second);  // its derived values
      write_pair(seq, ps, f0, nf);
    }
    valid_ = true;
    return true;
  }

  // Calls @p f(n) for each old frame n at which either object of @p p changed its acceptance
  // (this update), in frame order, once each.
  template <typename F>
  void for_each_old(ObjectPair p, F&& f) const {
    const auto &x = mism_[p.first], &y = mism_[p.second];
    std::size_t i = 0, j = 0;
    while (i < x.size() || j < y.size()) {
      const std::size_t n = j == y.size() || (i < x.size() && x[i] < y[j]) ? x[i] : y[j];
      f(n);
      while (i < x.size() && x[i] == n) ++i;
      while (j < y.size() && y[j] == n) ++j;
    }
  }

  // S_D and S_H of the stored pair @p ps over [from, to): as raw_states() writes them where both
  // objects are seen, the derived values (Unknown) elsewhere.
  void write_pair(const TrackSequence<Scalar>& seq, PairStates& ps, std::size_t from, std::size_t to) {
    const ObjectIndex a = ps.pair.first, b = ps.pair.second;
    const double dn2 = st_.params.d_near * st_.params.d_near;
    for (std::size_t n = from; n < to; ++n) {
      if (!(seen(a, n) && seen(b, n))) {
        ps.distance.observe(n, Distance::Unknown);
        ps.hierarchy.observe(n, Hierarchy::unknown());
        continue;
      }
      const auto& oa = seq.row(n)[a];
      const auto& ob = seq.row(n)[b];
      const bool is_near = near_detections(oa, ob, dn2);
      ps.distance.observe(n, is_near ? Distance::Near : Distance::Far);
      ps.hierarchy.observe(n, raw_hierarchy(oa, ob, a, b, is_near, st_.params, st_.ext));
    }
  }

  InferenceState st_;                           // no positions, no occluders: complete()
  const TrackSequence<Scalar>* seq_ = nullptr;  // the last update's track
  std::optional<InferenceState> spare_;         // give_spare()
  PairStorage storage_ = PairStorage::Interacting;
  bool valid_ = false;
  Accepted acc_;                              // per object per frame: the acceptance (1 without a mask)
  std::vector<std::uint8_t> ones_;            // scratch: "all accepted"
  std::vector<std::uint32_t> near_count_;     // per pair index: frames Near (Interacting storage)
  std::vector<std::size_t> changed_, vfrom_;  // scratch: per object, as in extend()
  FrameVector<Eigen::Vector3d> velocity_;     // scratch: one object's velocities, from vfrom_ on
  std::vector<std::size_t> rec_;
  std::vector<Eigen::Vector3d> rp_;
  std::vector<double> rt_;
  std::vector<std::pair<double, std::uint32_t>> order_;
  std::vector<std::vector<std::size_t>> mism_;           // scratch: per object, the old frames changed
  std::vector<std::pair<std::size_t, ObjectIndex>> at_;  // scratch: those (frame, object), in order
  std::vector<std::uint8_t> is_changed_;                 // scratch: per object, changed at a frame
  std::array<std::vector<std::size_t>, 2> dirty_;        // per record, per object: dirty()
  std::size_t rebuilds_ = 0;
};

/// The knowledge states an Observer's evaluation starts from (ObserveCache): the last
/// evaluation's final state (the result's; dirty() record 0) and, while the gate's first blip
/// round drops something, that round's state too (record 1): the next evaluation's first round,
/// on a mask without the old blip drops, starts from it, so in place (the final state lacks
/// those detections before its settled frame; starting from it would mean a copy and the
/// knowledge of the whole stream, at every evaluation of a stream with a blip).
struct KnowledgeStates {
  KnowledgeStart last;            ///< the last evaluation's final state (set by the Observer)
  KnowledgeStart first;           ///< its first round's state (done = &round1) while kept, else none
  InferenceState round1;          ///< that state
  KnowledgeReport round1_report;  ///< its report (the values filled)
  bool keep_round1 = false;       ///< this evaluation's first round dropped blips: round1 holds it
  /// Never keep round1 (an Observer releasing history: its first round starts from `last`, in
  /// place, as the candidates decided for good keep their drops: GateCache::fix_decided()).
  bool no_round1 = false;
  InferenceState* result = nullptr;  ///< this evaluation's final knowledge, where it ran in place
  std::size_t copies = 0;            ///< knowledge runs on a copy (a statistic)
};

/// The knowledge on the raw state @p raw that @p cache keeps: in place in the last evaluation's
/// state when @p start is set and that state can be brought up to date (run_knowledge_in_place():
/// no copy of the state), else on a copy in @p scratch. @return the state that holds it
/// (*start->done or @p scratch), the same either way; @p report gets the knowledge report.
template <typename Scalar>
InferenceState& knowledge_on(const InferenceState& raw, RawStateCache<Scalar>& cache, KnowledgeStart* start,
                             const KnowledgeSwitches& rules, std::optional<InferenceState>& scratch,
                             KnowledgeReport& report) {
  if (start != nullptr) {
    if (auto r =
            run_knowledge_in_place(*start, raw, cache.dirty(start->slot), rules, cache.position_fill())) {
      cache.clear_dirty(start->slot);
      report = *r;
      return *start->done;
    }
  }
  if (raw.first_frame() > 0)
    throw std::logic_error("knowledge_on: the knowledge could not run in place, and frames before " +
                           std::to_string(raw.first_frame()) + " were released");
  cache.copy_into(scratch);  // raw, completed
  report = run_knowledge(*scratch, rules);
  return *scratch;
}

}  // namespace hifes::detail
