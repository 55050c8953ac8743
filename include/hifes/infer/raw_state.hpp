// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The raw (observed) state variables of a track sequence, before any knowledge rule.

#include <hifes/detail/sweep.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/state_variables.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Per object per frame: the velocity estimate (m/s), or NaN where it cannot be estimated.
using VelocityTable = std::vector<std::vector<Eigen::Vector3d>>;

/// @brief Estimates the velocity of every object at every frame.
///
/// The estimate at frame n is the least-squares slope of position over time through the
/// recognized frames of the object with |t - t_n| <= params.v_window. It uses the timestamps (no
/// fixed frame period), and it is one-sided at the first and last frame of a visible run. An
/// isolated detection (no other in the window) uses its nearest recognized neighbours within
/// twice the window. It is NaN when frame n is unrecognized or no other recognized frame lies
/// within twice the window.
/// Cost: O(frames x objects x frames-per-window).
template <typename Scalar>
[[nodiscard]] VelocityTable estimate_velocities(const TrackSequence<Scalar>& seq, const Parameters& params);

namespace detail {
/// Per object per frame: 1 where a detection is accepted, 0 where the detection gate dropped it
/// (Gate::keep). The inference reads a dropped detection as unrecognized, as it would in the
/// gated copy of the track, without making that copy.
using Accepted = std::vector<FrameVector<std::uint8_t>>;

/// True when @p k is seen at frame @p n: recognized, and (with the gate, @p accepted not null)
/// its detection accepted. A raw state's s_V is Rec exactly there.
template <typename Scalar>
[[nodiscard]] bool seen_in(const TrackSequence<Scalar>& seq, const Accepted* accepted, std::size_t n,
                           ObjectIndex k) {
  return seq.row(n)[k].recognized && (accepted == nullptr || (*accepted)[k][n] != 0);
}

/// The velocity estimate of object @p k (estimate_velocities()) at the frames from @p from on,
/// written into @p out (frame_count() entries; NaN where there is none, entries before @p from
/// untouched), with the detections @p accepted says (all, if null). It reads only the frames
/// from the first within twice the window before @p from: the velocities of a last stretch of
/// frames, as new frames arrive, are those of the whole sequence, to the bit (the same sums in
/// the same order). @p rec, @p rp and @p rt are scratch space.
template <typename Scalar, typename Out>
void object_velocities(const TrackSequence<Scalar>& seq, const Parameters& params, const Accepted* accepted,
                       ObjectIndex k, std::size_t from, Out& out, std::vector<std::size_t>& rec,
                       std::vector<Eigen::Vector3d>& rp, std::vector<double>& rt) {
  const std::size_t nf = seq.frame_count();
  const auto& times = seq.times();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t n = from; n < nf; ++n) out[n] = Eigen::Vector3d::Constant(nan);
  if (from >= nf) return;
  // The first frame a velocity from `from` on may read: within twice the window before it.
  std::size_t first = from;
  const double reach = static_cast<double>(times[from]) - 2.0 * params.v_window;
  while (first > 0 && static_cast<double>(times[first - 1]) >= reach) --first;
  rec.clear();
  rp.clear();
  rt.clear();
  for (std::size_t n = first; n < nf; ++n) {
    if (seen_in(seq, accepted, n, k)) {
      rec.push_back(n);
      rp.push_back(seq.row(n)[k].position.template cast<double>());
      rt.push_back(static_cast<double>(times[n]));
    }
  }
  std::size_t lo = 0, hi = 0;  // window [lo, hi) in rec
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const double tn = rt[i];
    while (rt[lo] < tn - params.v_window) ++lo;
    if (hi < i + 1) hi = i + 1;
    while (hi < rec.size() && rt[hi] <= tn + params.v_window) ++hi;
    if (rec[i] < from) continue;
    std::size_t a = lo, b = hi;
    if (b - a < 2) {
      // An isolated detection: take the nearest recognized neighbours within twice the window.
      if (a > 0 && rt[a - 1] >= tn - 2.0 * params.v_window) --a;
      if (b < rec.size() && rt[b] <= tn + 2.0 * params.v_window) ++b;
    }
    const std::size_t m = b - a;
    if (m < 2) continue;
    // Centre times and positions on frame n for conditioning.
    double st = 0.0;
    Eigen::Vector3d sp = Eigen::Vector3d::Zero();
    const Eigen::Vector3d pn = rp[i];
    for (std::size_t j = a; j < b; ++j) {
      st += rt[j] - tn;
      sp += rp[j] - pn;
    }
    const double tm = st / static_cast<double>(m);
    const Eigen::Vector3d pm = sp / static_cast<double>(m);
    double stt = 0.0;
    Eigen::Vector3d stp = Eigen::Vector3d::Zero();
    for (std::size_t j = a; j < b; ++j) {
      const double dt = rt[j] - tn - tm;
      stt += dt * dt;
      stp += dt * (rp[j] - pn - pm);
    }
    if (stt > 0.0) out[rec[i]] = stp / stt;
  }
}

/// estimate_velocities() with the detections @p accepted says (all, if null).
template <typename Scalar>
[[nodiscard]] VelocityTable estimate_velocities(const TrackSequence<Scalar>& seq, const Parameters& params,
                                                const Accepted* accepted) {
  params.validate();
  const std::size_t nf = seq.frame_count();
  const std::size_t no = seq.object_count();
  VelocityTable vel(no, std::vector<Eigen::Vector3d>(nf));
  std::vector<std::size_t> rec;     // recognized frames of one object
  std::vector<Eigen::Vector3d> rp;  // ... and its positions there, contiguous
  std::vector<double> rt;           // ... and times
  rec.reserve(nf);
  rp.reserve(nf);
  rt.reserve(nf);
  for (ObjectIndex k = 0; k < no; ++k) object_velocities(seq, params, accepted, k, 0, vel[k], rec, rp, rt);
  return vel;
}
}  // namespace detail

template <typename Scalar>
VelocityTable estimate_velocities(const TrackSequence<Scalar>& seq, const Parameters& params) {
  return detail::estimate_velocities(seq, params, nullptr);
}

/// @brief s_M from a velocity: Unknown when it is missing (NaN), Yes from v_thr up, else No.
[[nodiscard]] inline Movement movement_of(const Eigen::Vector3d& v, const Parameters& params) {
  return !v.allFinite() ? Movement::Unknown : v.norm() >= params.v_thr ? Movement::Yes : Movement::No;
}

/// @brief S_C from the two objects' s_M (@p m0, @p m1) and velocities: co_movement_of() when
/// each s_M is already known (compute_raw_states() computes it once per object).
[[nodiscard]] inline CoMovement co_movement_of(Movement m0, Movement m1, const Eigen::Vector3d& v0,
                                               const Eigen::Vector3d& v1, const Parameters& params,
                                               bool as_printed = false) {
  return detail::co_movement_rule(m0, m1, v0, v1, params.e_a, as_printed);
}

/// @brief The paper's co-movement formula (Sec. IV-D-1) for two velocities (NaN = unknown).
///
/// Unknown when a velocity is missing or neither object moves; No when exactly one moves, or both
/// move with ||v0 - v1|| >= e_a; Yes otherwise. This follows the paper's prose ("co-movement":
/// similar velocities); with @p as_printed the last two cases swap, as the formula is printed
/// (No when both move with ||v0 - v1|| < e_a), see Extensions::co_movement_as_printed.
[[nodiscard]] inline CoMovement co_movement_of(const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                                               const Parameters& params, bool as_printed = false) {
  return co_movement_of(movement_of(v0, params), movement_of(v1, params), v0, v1, params, as_printed);
}

/// @brief Which pairs a StateSet stores (StateSet): the pairs whose objects come closer than
/// d_near in some frame (and those a rule writes to), or every pair (the same values, for tests
/// and studies that want the dense representation).
enum class PairStorage : std::uint8_t { Interacting, All };

/// @brief Computes the five state variables as observed, with every value's Source = Observed.
///
/// - s_V: Rec where recognized.
/// - s_M: Yes where the speed >= v_thr, No below, Unknown where there is no velocity.
/// - S_D: Near where both are recognized and closer than d_near, Far where farther, else Unknown.
/// - S_C: co_movement_of() of the two velocities.
/// - S_H: Independent where both are recognized; with Extensions::partial_occlusion, where both
///   are Near and both report a visible fraction, Mutual if both are below mutual_below and
///   One-way(the other) if only one is (it is partly hidden by the one seen whole); Unknown where
///   either is unrecognized. Otherwise One-way comes only from knowledge.
/// @param seq the tracked sequence
/// @param params the thresholds (d_near, v_thr, e_a, v_window, mutual_below)
/// @param velocities if not null, receives the velocity table used.
/// @param ext the departures in force (partial_occlusion, co_movement_as_printed).
/// @param storage which pairs to store (StateSet): those Near in some frame, or all; the values
///        read are the same.
/// @throws InvalidArgument if the sequence has no frames or the parameters are invalid; LimitError
///         if it exceeds InferenceLimits.
template <typename Scalar>
[[nodiscard]] StateSet compute_raw_states(const TrackSequence<Scalar>& seq, const Parameters& params,
                                          VelocityTable* velocities = nullptr, const Extensions& ext = {},
                                          PairStorage storage = PairStorage::Interacting);

namespace detail {
/// Whether two detections are closer than d_near (@p d_near_squared = d_near^2): the raw S_D is
/// Near there. The one test of raw_states() and RawStateCache.
template <typename Scalar>
[[nodiscard]] bool near_detections(const Observation<Scalar>& a, const Observation<Scalar>& b,
                                   double d_near_squared) {
  return (a.position.template cast<double>() - b.position.template cast<double>()).squaredNorm() <
         d_near_squared;
}

/// S_H as observed of objects @p a and @p b, both seen (observations @p oa, @p ob) and Near or
/// not (@p is_near): Independent, or with Extensions::partial_occlusion Mutual or One-way.
template <typename Scalar>
[[nodiscard]] Hierarchy raw_hierarchy(const Observation<Scalar>& oa, const Observation<Scalar>& ob,
                                      ObjectIndex a, ObjectIndex b, bool is_near, const Parameters& params,
                                      const Extensions& ext) {
  if (!(ext.partial_occlusion && is_near && oa.visible_fraction && ob.visible_fraction))
    return Hierarchy::independent();
  const bool pa = static_cast<double>(*oa.visible_fraction) < params.mutual_below;
  const bool pb = static_cast<double>(*ob.visible_fraction) < params.mutual_below;
  // Partial occlusion (an extension): both partly hidden is Mutual; one partly hidden beside one
  // seen whole is One-way(the whole one), as a cup on a large tray.
  if (pa && pb) return Hierarchy::mutual();
  if (pa) return Hierarchy::one_way(b);
  if (pb) return Hierarchy::one_way(a);
  return Hierarchy::independent();
}

/// compute_raw_states() with the detections @p accepted says (all, if null).
template <typename Scalar>
[[nodiscard]] StateSet raw_states(const TrackSequence<Scalar>& seq, const Parameters& params,
                                  VelocityTable* velocities, const Extensions& ext, PairStorage storage,
                                  const Accepted* accepted) {
  HIFES_REQUIRE(seq.frame_count() > 0, "expected a sequence with at least one frame, got none");
  HIFES_REQUIRE(seq.object_count() > 0, "expected a sequence with at least one object, got none");
  check_inference_size(seq.object_count(), seq.frame_count());
  params.validate();
  const std::size_t nf = seq.frame_count();
  const std::size_t no = seq.object_count();
  const auto seen = [&seq, accepted](std::size_t n, ObjectIndex k) { return seen_in(seq, accepted, n, k); };
  std::vector<double> times(nf);
  for (std::size_t n = 0; n < nf; ++n) times[n] = static_cast<double>(seq.times()[n]);
  StateSet s(no, std::move(times));
  for (std::size_t k = 0; k < no; ++k) {
    auto& ok = s.object(k);
    for (std::size_t n = 0; n < nf; ++n)
      ok.recognizability.observe(n, seen(n, k) ? Recognizability::Rec : Recognizability::Unrec);
  }
  {
    VelocityTable vel = detail::estimate_velocities(seq, params, accepted);
    for (std::size_t k = 0; k < no; ++k) {
      auto& m = s.object(k).movement;
      for (std::size_t n = 0; n < nf; ++n) m.observe(n, movement_of(vel[k][n], params));
    }
    s.set_velocities(vel, params.e_a, ext.co_movement_as_printed);
    if (velocities != nullptr) *velocities = std::move(vel);
  }
  const double dn2 = params.d_near * params.d_near;
  const auto near = [&](std::size_t n, ObjectIndex a, ObjectIndex b) {
    return seen(n, a) && seen(n, b) && near_detections(seq.row(n)[a], seq.row(n)[b], dn2);
  };
  // Which pairs interact: Near in some frame. The others keep the values StateSet derives from
  // their objects (Far and Independent where both are seen), which is what the loop below would
  // write for them.
  std::vector<std::uint8_t> interacts(s.pair_count(), storage == PairStorage::All ? 1 : 0);
  if (storage == PairStorage::Interacting) {
    // Sweep and prune along x: only pairs whose x differ by less than d_near are tested.
    std::vector<std::pair<double, std::uint32_t>> order;
    std::size_t found = 0;  // pairs found Near so far: each is stored for every frame
    for (std::size_t n = 0; n < nf; ++n) {
      const Observation<Scalar>* row = seq.row(n);
      const std::size_t before = found;
      detail::sweep_pairs(
          no, [&](std::size_t k) { return seen(n, k); },
          [row](std::size_t k) { return static_cast<double>(row[k].position.x()); }, params.d_near, order,
          [&](std::uint32_t a, std::uint32_t b) {
            if (!near(n, a, b)) return;
            auto& flag = interacts[pair_index(ObjectPair{a, b}, no)];
            found += flag == 0;
            flag = 1;
          });
      // Refused at the frame that shows it, not after the last; checked only when the count grew.
      if (found != before) check_stored_pairs(found, nf);
    }
  }
  struct Stored {
    ObjectIndex a, b;
    PairStates* states;
  };
  std::vector<Stored> pairs;
  {
    std::size_t i = 0;
    for (ObjectIndex a = 0; a < no; ++a) {
      for (ObjectIndex b = a + 1; b < no; ++b, ++i) {
        if (interacts[i]) pairs.push_back({a, b, nullptr});
      }
    }
  }
  check_stored_pairs(pairs.size(), nf);
  for (auto& p : pairs) p.states = &s.stored_pair(p.a, p.b);  // the derived values, then as below
  // Frame by frame (the track is frame-major), every stored pair in pair_index order. S_C and,
  // where either object is unseen, S_D and S_H are already what the StateSet derived.
  for (std::size_t n = 0; n < nf; ++n) {
    const Observation<Scalar>* row = seq.row(n);
    for (const auto& p : pairs) {
      const ObjectIndex a = p.a, b = p.b;
      const auto& oa = row[a];
      const auto& ob = row[b];
      if (!(seen(n, a) && seen(n, b))) continue;
      auto& ps = *p.states;
      const bool is_near = near(n, a, b);
      ps.distance.observe(n, is_near ? Distance::Near : Distance::Far);
      ps.hierarchy.observe(n, raw_hierarchy(oa, ob, a, b, is_near, params, ext));
    }
  }
  return s;
}
}  // namespace detail

template <typename Scalar>
StateSet compute_raw_states(const TrackSequence<Scalar>& seq, const Parameters& params,
                            VelocityTable* velocities, const Extensions& ext, PairStorage storage) {
  return detail::raw_states(seq, params, velocities, ext, storage, nullptr);
}

}  // namespace hifes
