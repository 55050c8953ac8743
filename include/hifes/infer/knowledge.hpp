// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The knowledge K1..K5 (paper Sec. IV-D) and K6 (objects hidden from the start) as
/// separate passes, and the fixpoint driver.

#include <hifes/detail/extern_template.hpp>
#include <hifes/detail/grow.hpp>
#include <hifes/infer/extensions.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_state.hpp>
#include <hifes/infer/state_variables.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace hifes {

/// @brief "No object" in an occluder table.
inline constexpr std::uint32_t no_object = std::numeric_limits<std::uint32_t>::max();

/// @brief Which knowledge rules run. K1..K5 on is the paper's Hi-Fes; switching one off is an
/// ablation. The extensions of the rules (K1's bridge and held position, K4's mid-motion miss)
/// have their own switches in Extensions, so switching a rule off switches off only that rule
/// (and its extensions, which cannot run without it).
struct KnowledgeSwitches {
  bool k1 = true;  ///< K1: One-way hierarchy when one of two close objects vanishes
  bool k2 = true;  ///< K2: both unseen after One-way: the front one was missed
  bool k3 = true;  ///< K3: One-way after close: they stay close
  bool k4 = true;  ///< K4: the tunnel effect (moved while unseen, from the positions before and after)
  bool k5 = true;  ///< K5: object permanence (a hidden object moves with what hides it)
  /// K6 (not in the paper; it lifts assumption A1): an object unseen from the first frame that
  /// first appears Near another was hidden by it until then.
  bool k6 = true;
  /// @brief Equal when every field is equal.
  friend constexpr bool operator==(const KnowledgeSwitches& a, const KnowledgeSwitches& b) noexcept {
    return a.k1 == b.k1 && a.k2 == b.k2 && a.k3 == b.k3 && a.k4 == b.k4 && a.k5 == b.k5 && a.k6 == b.k6;
  }
  /// @brief Not operator==.
  friend constexpr bool operator!=(const KnowledgeSwitches& a, const KnowledgeSwitches& b) noexcept {
    return !(a == b);
  }
};

/// @brief Where an estimated position came from (InferenceState::estimate_origin).
enum class EstimateKind : std::uint8_t {
  Observed,  ///< the object was recognized: its observed position
  Held,      ///< unrecognized: where it was last estimated (it did not move, or nothing says it did)
  Carried,   ///< hidden and carried: its carrier's displacement added, where S_C = Yes (K5)
  K6,        ///< hidden from the start (K6): its occluder's estimate plus the offset at first sight
  First,     ///< before its first estimate: its first one
  None       ///< never estimated (never seen)
};

/// @brief The name of an EstimateKind as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(EstimateKind k) noexcept {
  switch (k) {
    case EstimateKind::Observed: return "observed";
    case EstimateKind::Held: return "held";
    case EstimateKind::Carried: return "carried";
    case EstimateKind::K6: return "K6";
    case EstimateKind::First: return "first";
    case EstimateKind::None: return "none";
  }
  return "?";
}

/// @brief The origin of one estimate: its kind and, for Carried and K6, the object it moved with.
struct EstimateOrigin {
  EstimateKind kind = EstimateKind::None;  ///< how the estimate was made
  std::uint32_t by =
      std::numeric_limits<std::uint32_t>::max();  ///< the object it moved with (Carried, K6), else no_object
  /// @brief Equal when every field is equal.
  friend constexpr bool operator==(EstimateOrigin a, EstimateOrigin b) noexcept {
    return a.kind == b.kind && a.by == b.by;
  }
  /// @brief Not operator==.
  friend constexpr bool operator!=(EstimateOrigin a, EstimateOrigin b) noexcept { return !(a == b); }
};

/// @brief Everything the passes read and write: the state variables plus the track's positions.
///
/// Invariants: occluder[k][n] is the front object f of the one pair (f, k) whose S_H is
/// One-way(f) at frame n, or no_object; at most one such pair exists per hidden object per frame
/// (the N-object consistency rule); every vector has frame_count() entries.
struct InferenceState {
  StateSet states;    ///< the five state variables with their sources
  Parameters params;  ///< the parameters the passes use
  /// The departures from the paper's text in force (raw S_H, K1's and K4's extensions).
  Extensions ext;
  /// Observed positions (m), NaN where unrecognized: position[k][n].
  std::vector<detail::FrameVector<Eigen::Vector3d>> position;
  /// The object hiding k at frame n, or no_object.
  std::vector<detail::FrameVector<std::uint32_t>> occluder;
  /// The estimates where an object is unrecognized, written by estimate_positions() (read them
  /// with estimate()): per object, each frame's slot in `at` and `origin`, or no_slot where the
  /// object is recognized (there its estimate is its position, observed). So the estimates cost 4
  /// bytes per object and frame, and 32 more per unrecognized one.
  struct HiddenEstimates {
    detail::FrameVector<std::uint32_t> slot;     ///< per frame: the index in at and origin, or no_slot
    detail::FrameVector<Eigen::Vector3d> at;     ///< the estimates of the unrecognized frames, in frame order
    detail::FrameVector<EstimateOrigin> origin;  ///< where each came from
  };
  /// @brief The slot of a recognized frame in HiddenEstimates.
  static constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();
  /// Per object (empty before estimate_positions()).
  std::vector<HiddenEstimates> hidden_estimates;

  /// @brief The estimated position of @p k at @p n (m), valid after estimate_positions():
  /// observed where recognized; where hidden, the last estimate plus the occluder's displacement
  /// in frames where the states say the two move together (S_C = Yes), else the last estimate;
  /// the last estimate (or the first, before any) where unrecognized and not hidden; NaN where
  /// there is none (never seen) or before estimate_positions(). Unchecked: k < object_count(),
  /// n < frame_count().
  [[nodiscard]] Eigen::Vector3d estimate(ObjectIndex k, std::size_t n) const noexcept {
    if (k >= hidden_estimates.size())
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    const auto& h = hidden_estimates[k];
    return h.slot[n] == no_slot ? position[k][n] : h.at[h.slot[n]];
  }
  /// @brief Where estimate() of @p k at @p n came from (None before estimate_positions()).
  [[nodiscard]] EstimateOrigin estimate_origin(ObjectIndex k, std::size_t n) const noexcept {
    if (k >= hidden_estimates.size()) return {};
    const auto& h = hidden_estimates[k];
    return h.slot[n] == no_slot ? EstimateOrigin{EstimateKind::Observed, no_object} : h.origin[h.slot[n]];
  }
  /// @brief What the frames released (detail::release_state()) held that the rules still read,
  /// of an object unseen at first_frame() since before it (K4, the settled scan, the rest before).
  struct ReleasedUnseen {
    bool open = false;           ///< unseen from `start` through first_frame() at least
    std::size_t start = 0;       ///< the run's first frame
    bool hidden = false;         ///< something hid it in [start, first_frame())
    bool seen_long = false;      ///< the seen run before it lasted more than gate_blip
    std::optional<double> rest;  ///< detail::rest_height_before() of it at `start`
  };
  /// @brief ... of a One-way run holding first_frame() that began before it (K5).
  struct ReleasedOneWay {
    bool open = false;                               ///< One-way(front) from `start` through first_frame()
    ObjectIndex front = 0;                           ///< its front object
    std::size_t start = 0;                           ///< its first frame
    std::optional<std::size_t> m;                    ///< the first frame the front was still, if released
    Eigen::Vector3d at_m = Eigen::Vector3d::Zero();  ///< the front's estimate there
    double moved = 0.0;                  ///< the front's farthest estimate from at_m over [m, first_frame())
    bool settled = true;                 ///< the front seen or still at every frame of [m, first_frame())
    std::optional<std::size_t> moving;   ///< the first frame of [m, first_frame()) the front moved (s_M Yes)
    std::optional<std::size_t> unknown;  ///< ... and the first its s_M was Unknown
  };
  /// Per object (empty: nothing released).
  std::vector<ReleasedUnseen> released_unseen;
  /// Per stored pair, by pair_index() (empty: nothing released).
  std::vector<std::pair<std::size_t, ReleasedOneWay>> released_one_way;
  /// @brief The released part of @p k's unseen run holding first_frame(), if any.
  [[nodiscard]] const ReleasedUnseen* released_run(ObjectIndex k) const noexcept {
    return first_frame() > 0 && k < released_unseen.size() && released_unseen[k].open ? &released_unseen[k]
                                                                                      : nullptr;
  }
  /// @brief The released part of the One-way(@p front) run of the pair {a, b} holding first_frame().
  [[nodiscard]] const ReleasedOneWay* released_one_way_run(ObjectIndex a, ObjectIndex b,
                                                           ObjectIndex front) const noexcept {
    if (first_frame() == 0) return nullptr;
    const std::size_t i = pair_index(ObjectPair{std::min(a, b), std::max(a, b)}, object_count());
    for (const auto& [j, r] : released_one_way) {
      if (j == i && r.open && r.front == front) return &r;
    }
    return nullptr;
  }

  /// @brief True once estimate_positions() has run.
  [[nodiscard]] bool has_estimates() const noexcept { return !hidden_estimates.empty(); }

  /// @brief Frames of the sequence.
  [[nodiscard]] std::size_t frame_count() const noexcept { return states.frame_count(); }
  /// @brief The first frame whose values are held (0 unless drop_before() released history).
  [[nodiscard]] std::size_t first_frame() const noexcept { return states.first_frame(); }
  /// @brief Releases every per-frame value before frame @p n (at most frame_count()): the
  /// states, positions, occluders and estimates; their frame numbers stay (an Observer on an
  /// endless stream, Observer::history()). Nothing may read them afterwards.
  void drop_before(std::size_t n) {
    n = std::min(n, frame_count());
    if (n <= first_frame()) return;
    states.drop_before(n);
    for (auto& p : position) p.drop_before(n);
    for (auto& o : occluder) o.drop_before(n);
    for (auto& h : hidden_estimates) {
      std::uint32_t s = no_slot;  // the first slot still used
      for (std::size_t f = n; f < h.slot.size() && s == no_slot; ++f) s = h.slot[f];
      const std::size_t keep = s == no_slot ? h.at.size() : s;
      h.slot.drop_before(n);
      h.at.drop_before(keep);
      h.origin.drop_before(keep);
    }
  }
  /// @brief Objects of the sequence.
  [[nodiscard]] std::size_t object_count() const noexcept { return states.object_count(); }
  /// @brief Whether k is recognized at n. Unchecked: k < object_count(), n < frame_count().
  [[nodiscard]] bool rec(ObjectIndex k, std::size_t n) const noexcept {
    return states.objects()[k].recognizability[n] == Recognizability::Rec;
  }
};

namespace detail {
/// A raw state's position of @p o: the track's where @p seen (recognized and accepted: s_V is
/// Rec), NaN elsewhere. The one rule for inference_state() and RawStateCache::positions().
template <typename Scalar>
[[nodiscard]] Eigen::Vector3d raw_position(const Observation<Scalar>& o, bool seen) {
  return seen ? Eigen::Vector3d(o.position.template cast<double>())
              : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

/// make_inference_state() with the detections @p accepted says (all, if null; Accepted).
template <typename Scalar>
[[nodiscard]] InferenceState inference_state(const TrackSequence<Scalar>& seq, const Parameters& params,
                                             const Extensions& ext, PairStorage storage,
                                             const Accepted* accepted) {
  InferenceState s;
  s.params = params;
  s.ext = ext;
  s.states = raw_states(seq, params, nullptr, ext, storage, accepted);
  const std::size_t nf = seq.frame_count(), no = seq.object_count();
  s.position.assign(no, detail::FrameVector<Eigen::Vector3d>(nf));
  for (std::size_t n = 0; n < nf; ++n) {
    for (std::size_t k = 0; k < no; ++k) {
      s.position[k][n] = raw_position(seq.row(n)[k], seen_in(seq, accepted, n, k));
    }
  }
  s.occluder.assign(no, detail::FrameVector<std::uint32_t>(nf, no_object));
  return s;
}
}  // namespace detail

/// @brief Builds the raw state of @p seq: compute_raw_states() plus the positions.
/// @throws InvalidArgument beyond InferenceLimits (check_inference_size()), before allocating.
template <typename Scalar>
[[nodiscard]] InferenceState make_inference_state(const TrackSequence<Scalar>& seq, const Parameters& params,
                                                  const Extensions& ext = {},
                                                  PairStorage storage = PairStorage::Interacting) {
  return detail::inference_state(seq, params, ext, storage, nullptr);
}

namespace detail {

/// Sets S_H(front, hidden) = One-way(front) at n, if it is Unknown and the hidden object has no
/// other occluder at n and the front object is not itself hidden by the hidden one.
HIFES_INLINE bool set_one_way(InferenceState& s, ObjectIndex front, ObjectIndex hidden, std::size_t n,
                              Source rule)
#if HIFES_BODIES
{
  const std::uint32_t cur = s.occluder[hidden][n];
  if (cur != no_object && cur != front) return false;
  if (s.occluder[front][n] == hidden) return false;
  auto& h = s.states.stored_pair(front, hidden).hierarchy;
  if (!h.fill(n, Hierarchy::one_way(front), rule)) return false;
  s.occluder[hidden][n] = static_cast<std::uint32_t>(front);
  return true;
}
#else
    ;
#endif

HIFES_INLINE double distance_at(const InferenceState& s, ObjectIndex a, ObjectIndex b, std::size_t n)
#if HIFES_BODIES
{
  const Eigen::Vector3d d = s.position[a][n] - s.position[b][n];
  return d.allFinite() ? d.norm() : 0.0;  // Near by K3 alone: the continuing occluder comes first
}
#else
    ;
#endif

/// True when the (a Rec, b Unrec) run starting at n ends, within gap_max, with b seen and a not
/// (possibly after frames where neither is seen): b was missed, not hidden, and it is a that
/// vanishes (into b). K1 then leaves the run to the swapped reading.
HIFES_INLINE bool swaps_soon(const InferenceState& s, ObjectIndex a, ObjectIndex b, std::size_t n)
#if HIFES_BODIES
{
  const auto& times = s.states.times();
  const std::size_t nf = s.frame_count();
  std::size_t m = n;
  while (m < nf && s.rec(a, m) && !s.rec(b, m) && times[m] - times[n] <= s.params.gap_max) ++m;
  while (m < nf && !s.rec(a, m) && !s.rec(b, m) && times[m] - times[n] <= s.params.gap_max) ++m;
  return m < nf && s.rec(b, m) && !s.rec(a, m) && times[m] - times[n] <= s.params.gap_max;
}
#else
    ;
#endif

/// True when b, unrecognized at n, is seen again within gap_max of n: a hiding that short, with
/// nothing carried away or put back in that time, is a missed detection (A2's "nearby time"), and
/// a put-on or put-into undone within it is no relation either. K1 does not start a run there.
HIFES_INLINE bool reappears_soon(const InferenceState& s, ObjectIndex b, std::size_t n)
#if HIFES_BODIES
{
  const auto& times = s.states.times();
  const std::size_t nf = s.frame_count();
  std::size_t m = n;
  while (m < nf && !s.rec(b, m) && times[m] - times[n] <= s.params.gap_max) ++m;
  return m < nf && s.rec(b, m) && times[m] - times[n] <= s.params.gap_max;
}
#else
    ;
#endif

/// The last seen position of b, if b is unrecognized at n, was last seen at most gap_max before
/// n, was not moving then, and nothing hid it since.
HIFES_INLINE std::optional<Eigen::Vector3d> held_position(const InferenceState& s, ObjectIndex b,
                                                          std::size_t n)
#if HIFES_BODIES
{
  const auto& times = s.states.times();
  std::size_t r = n;
  while (r > 0 && !s.rec(b, r - 1)) {
    if (s.occluder[b][r - 1] != no_object || times[n] - times[r - 1] > s.params.gap_max) return std::nullopt;
    --r;
  }
  if (r == 0 || times[n] - times[r - 1] > s.params.gap_max) return std::nullopt;
  if (s.states.object(b).movement[r - 1] != Movement::No) return std::nullopt;
  return s.position[b][r - 1];
}
#else
    ;
#endif

}  // namespace detail

/// @brief K1 at frame n: "when only one target is detected after two targets get close, One-way
/// visual hierarchy occurs and continues until the occluded target appears again."
///
/// For each object b unrecognized at n with no occluder:
/// - continuation: if the occluder f of b at n-1 is recognized at n, S_H(f, b)(n) = One-way(f)
///   (the hiding continues until b appears again);
/// - start: among the objects a recognized at n that start an (a Rec, b Unrec) run at n and were
///   Near b at the frame r before it, the nearest at r hides b: S_H(a, b)(n) = One-way(a)
///   (k1_above: the nearest of those not under b, if any).
///
/// Its extensions, each with its switch in InferenceState::ext (docs/algorithm.md):
/// - k1_bridge: frames where a was missed (at most gap_max, A2's "nearby time") may lie between r
///   and n; they get One-way(a) where b is unseen and S_D = Near where b is seen (source Bridge;
///   K3 carries S_D over the One-way frames).
/// - k1_held: if b was merely missed first (unrecognized, unhidden, last seen still at most
///   gap_max before n, and still then), "near" is judged between a (at n-1 or n) and b's last
///   seen position (A4); the Near this gives at n-1 (or at n, if a came down within one frame) is
///   written with source Held.
/// - k1_swap: a run that, within gap_max, ends with b seen and a not does not start: b was
///   missed while a went into it.
/// - k1_missed: nor does one in which b is seen again within gap_max: b was missed, not hidden.
/// - k1_above: an a whose centre is at least support_gap lower than b's (at r; b's held position)
///   is chosen only when every candidate is: from above, a tray cannot hide the plate on it.
/// @param s the state to fill
/// @param n the frame
/// @param earliest if not null, lowered to the earliest frame written (for the driver to revisit).
/// @return the number of values filled.
HIFES_INLINE std::size_t apply_k1_at(InferenceState& s, std::size_t n, std::size_t* earliest = nullptr)
#if HIFES_BODIES
{
  if (n == 0) return 0;
  std::size_t filled = 0;
  const std::size_t no = s.object_count();
  const auto& times = s.states.times();
  const Extensions& x = s.ext;
  const auto wrote = [&](bool w, std::size_t at) {
    if (w) {
      ++filled;
      if (earliest != nullptr && at < *earliest) *earliest = at;
    }
  };
  for (ObjectIndex b = 0; b < no; ++b) {
    if (s.rec(b, n) || s.occluder[b][n] != no_object) continue;
    const std::uint32_t prev = s.occluder[b][n - 1];
    if (prev != no_object && s.rec(prev, n) && s.states.pair(prev, b).hierarchy[n - 1].is_one_way(prev)) {
      wrote(detail::set_one_way(s, prev, b, n, Source::K1), n);
      continue;
    }
    if (x.k1_missed && detail::reappears_soon(s, b, n)) continue;
    ObjectIndex best = no;
    std::size_t best_r = 0;
    bool best_held = false, best_under = false;
    double best_d = std::numeric_limits<double>::infinity();
    for (ObjectIndex a = 0; a < no; ++a) {
      if (a == b || !s.rec(a, n) || (x.k1_swap && detail::swaps_soon(s, a, b, n))) continue;
      std::size_t r = n - 1;
      double d = std::numeric_limits<double>::infinity();
      bool held = false;
      Eigen::Vector3d held_at = Eigen::Vector3d::Zero();  // b's held position, when judged from it
      if (!(s.rec(a, n - 1) && !s.rec(b, n - 1))) {
        // an (a Rec, b Unrec) run starts at n; with the bridge, look back over frames where a was missed
        while (x.k1_bridge && r > 0 && !s.rec(a, r) && times[n] - times[r - 1] <= s.params.gap_max &&
               !s.states.pair(a, b).hierarchy[r].is_one_way()) {
          --r;
        }
        if (s.states.pair(a, b).distance[r] == Distance::Near) d = detail::distance_at(s, a, b, r);
      }
      if (x.k1_held && d == std::numeric_limits<double>::infinity()) {
        // b was merely missed first (unrecognized, unhidden, last seen still within gap_max): it
        // is where it was (A4), so "close" is judged between a (at n-1, or at n) and that position.
        if (const auto pos = detail::held_position(s, b, n)) {
          const double dh = std::min(s.rec(a, n - 1) ? (s.position[a][n - 1] - *pos).norm() : d,
                                     (s.position[a][n] - *pos).norm());
          if (dh < s.params.d_near) d = dh, r = n - 1, held = true, held_at = *pos;
        }
      }
      if (d == std::numeric_limits<double>::infinity()) continue;
      // k1_above: a candidate under b (lower by support_gap) comes after every other
      bool under = false;
      if (x.k1_above) {
        const Eigen::Vector3d pb = held ? held_at : s.position[b][r];  // b where judged close
        const Eigen::Vector3d pa = s.rec(a, r) ? s.position[a][r] : s.position[a][n];
        under = pa.allFinite() && pb.allFinite() && pa.z() <= pb.z() - s.params.support_gap;
      }
      if (best == no || (best_under && !under) || (best_under == under && d < best_d))
        best = a, best_d = d, best_r = r, best_held = held, best_under = under;
    }
    if (best == no) continue;
    auto& pair = s.states.stored_pair(best, b);
    if (best_held) {
      // b's held position was judged Near a at n-1: record it, so that K3 carries it.
      wrote(pair.distance.fill(best_r, Distance::Near, Source::Held), best_r);
      // Judged close at n itself (a came down over b within one frame, S_D(n-1) observed Far):
      // the pair is Near at n.
      if (pair.distance[n - 1] != Distance::Near)
        wrote(pair.distance.fill(n, Distance::Near, Source::Held), n);
    }
    for (std::size_t g = best_r + 1; g < n; ++g) {
      // the bridge: the pair stayed close while the front object was missed (A2)
      if (s.rec(b, g))
        wrote(pair.distance.fill(g, Distance::Near, Source::Bridge), g);
      else
        wrote(detail::set_one_way(s, best, b, g, Source::Bridge), g);
    }
    wrote(detail::set_one_way(s, best, b, n, Source::K1), n);
  }
  return filled;
}
#else
    ;
#endif

/// @brief K2 at frame n: "if both targets become unrecognizable after One-way visual hierarchy is
/// detected, the detection of the target in front failed": S_H(n-1) = One-way(f) and both
/// unrecognized at n give S_H(n) = One-way(f).
HIFES_INLINE std::size_t apply_k2_at(InferenceState& s, std::size_t n)
#if HIFES_BODIES
{
  if (n == 0) return 0;
  std::size_t changed = 0;
  // Only pairs unrecognized both at n can fire, and only stored ones (a derived pair is never
  // One-way); visited in pair order (which pair claims a hidden object first matters to set_one_way).
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    const auto& ps = s.states.stored_at(i);
    if (s.rec(ps.pair.first, n) || s.rec(ps.pair.second, n)) continue;
    const Hierarchy h = ps.hierarchy[n - 1];
    if (!h.is_one_way()) continue;
    const ObjectIndex f = h.front;
    changed += detail::set_one_way(s, f, ps.pair.other(f), n, Source::K2);
  }
  return changed;
}
#else
    ;
#endif

/// @brief K3 at frame n: "if One-way visual hierarchy continues after both targets become close,
/// both continue to be close" (A3): S_H(n) One-way and S_D(n-1) = Near give S_D(n) = Near.
///
/// Applied frame after frame this fills a whole One-way run whose frame before was Near.
HIFES_INLINE std::size_t apply_k3_at(InferenceState& s, std::size_t n)
#if HIFES_BODIES
{
  if (n == 0) return 0;
  std::size_t changed = 0;
  // A pair recognized both at n has its S_D(n) observed, which K3 cannot change: only the pairs
  // with a member unrecognized at n are visited, and only stored ones (a derived pair is never
  // One-way); each fill reads only its own pair.
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    auto& ps = s.states.stored_at(i);
    if (s.rec(ps.pair.first, n) && s.rec(ps.pair.second, n)) continue;
    if (ps.hierarchy[n].is_one_way() && ps.distance[n - 1] == Distance::Near) {
      changed += ps.distance.fill(n, Distance::Near, Source::K3);
    }
  }
  return changed;
}
#else
    ;
#endif

namespace detail {
template <typename F>
std::size_t sweep(InferenceState& s, F&& at) {
  std::size_t changed = 0;
  for (std::size_t n = 1; n < s.frame_count(); ++n) changed += at(s, n);
  return changed;
}
}  // namespace detail

/// @brief K1 over the whole sequence (frame by frame, forward). @return the number of values filled.
inline std::size_t apply_k1(InferenceState& s) {
  return detail::sweep(s, [](InferenceState& st, std::size_t n) { return apply_k1_at(st, n); });
}
/// @brief K2 over the whole sequence. @return the number of values filled.
inline std::size_t apply_k2(InferenceState& s) { return detail::sweep(s, apply_k2_at); }
/// @brief K3 over the whole sequence. @return the number of values filled.
inline std::size_t apply_k3(InferenceState& s) { return detail::sweep(s, apply_k3_at); }

namespace detail {
/// How many of @p h's slots belong to the frames before @p from (slots are given in frame
/// order): the first slot from @p from on, or all of them. Reads only the frames from it on.
HIFES_INLINE std::size_t slots_before(const InferenceState::HiddenEstimates& h, std::size_t from)
#if HIFES_BODIES
{
  for (std::size_t n = from; n < h.slot.size(); ++n) {
    if (h.slot[n] != InferenceState::no_slot) return h.slot[n];
  }
  return h.at.size();
}
#else
    ;
#endif
}  // namespace detail

/// @brief Computes InferenceState::estimate (and estimate_origin) from the positions, the
/// occluders and the states.
///
/// A recognized object is where it was seen. A hidden object moves only where the states say it
/// moves with its occluder: at a frame n where S_C(k, occluder) = Yes (K5), or at the first frame
/// the occluder is seen again after a gap in which the two co-moved (the carrier's estimate, held
/// over its own gap, catches up there), its estimate is the last one plus the occluder's
/// displacement; everywhere else it stays where it was last estimated. So an occluder that K4 or
/// K5 says did not move (a dish settling onto the hidden one during a drop-out) never drags it,
/// and down a stack each object follows the one above where its own S_C says so. An
/// unrecognized object that nothing hides keeps its last estimate; before its first sighting it
/// takes its first one; an object hidden from the start (K6) is at its occluder plus the offset
/// they have at its first sighting. The driver recomputes it each round, as K4/K5 fill.
///
/// @p from: the estimates before it are kept (the Observer's evaluations: final there, as an
/// earlier run left them, every object seen before it); only the frames from it on are
/// computed. 0, or no estimates yet: all.
HIFES_INLINE void estimate_positions(InferenceState& s, std::size_t from = 0)
#if HIFES_BODIES
{
  const std::size_t nf = s.frame_count(), no = s.object_count();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (s.hidden_estimates.size() != no) from = 0;
  for (std::size_t k = 0; k < no && from > 0; ++k) {
    if (s.hidden_estimates[k].slot.size() < from) from = 0;
  }
  // A slot per unrecognized frame (the driver recomputes them each round, reusing the storage);
  // from `from` on: the slots before it stay.
  s.hidden_estimates.resize(no);
  for (std::size_t k = 0; k < no; ++k) {
    auto& h = s.hidden_estimates[k];
    const std::size_t kept = detail::slots_before(h, from);
    detail::grow(h.slot, nf);
    std::fill(h.slot.begin() + static_cast<std::ptrdiff_t>(from), h.slot.end(), InferenceState::no_slot);
    h.at.resize(kept);
    h.origin.resize(kept);
    for (std::size_t n = from; n < nf; ++n) {
      if (s.rec(k, n)) continue;
      h.slot[n] = static_cast<std::uint32_t>(h.at.size());
      h.at.push_back(Eigen::Vector3d::Constant(nan));
      h.origin.push_back(EstimateOrigin{});
    }
  }
  // Sets the estimate of k at an unrecognized frame n.
  const auto set = [&s](ObjectIndex k, std::size_t n, const Eigen::Vector3d& e, EstimateOrigin origin) {
    auto& h = s.hidden_estimates[k];
    h.at[h.slot[n]] = e;
    h.origin[h.slot[n]] = origin;
  };
  std::vector<std::uint8_t> done(no), active(no);
  // Whether hidden k moves with its occluder o between n-1 and n.
  const auto moves_with = [&s](ObjectIndex k, ObjectIndex o, std::size_t n) {
    if (n == 0 || s.occluder[k][n - 1] != o) return false;  // the hiding begins: k stays
    const auto& sc = s.states.pair(k, o).co_movement;
    return sc[n] == CoMovement::Yes || (sc[n - 1] == CoMovement::Yes && !s.rec(o, n - 1) && s.rec(o, n));
  };
  // The recursion follows occluder chains; `active` cuts a cycle should one ever appear, so the
  // depth is at most the number of objects.
  struct Visit {
    InferenceState& s;
    std::vector<std::uint8_t>& done;
    std::vector<std::uint8_t>& active;
    const decltype(moves_with)& with;
    const decltype(set)& set_at;
    std::size_t n;
    void operator()(ObjectIndex k) {
      if (done[k]) return;
      done[k] = 1;
      if (s.rec(k, n)) return;  // observed: the estimate is the position
      active[k] = 1;
      Eigen::Vector3d e = s.position[k][n];
      EstimateOrigin origin{EstimateKind::None, no_object};
      const std::uint32_t o = s.occluder[k][n];
      if (n > 0) {
        e = s.estimate(k, n - 1);
        origin = {e.allFinite() ? EstimateKind::Held : EstimateKind::None, no_object};
        if (o != no_object && !active[o]) {
          (*this)(o);
          const Eigen::Vector3d step = s.estimate(o, n) - s.estimate(o, n - 1);
          if (e.allFinite() && step.allFinite() && with(k, o, n))
            e += step, origin = {EstimateKind::Carried, o};
        }
      }
      set_at(k, n, e, origin);
      active[k] = 0;
    }
  };
  // An object nothing ever hides keeps its last estimate where unrecognized (what the visit below
  // gives it): computed object by object, in one pass over its frames, and read by the visit of
  // the others as done. Most objects of a crowded room are such.
  std::vector<std::uint8_t> never_hidden(no, 0);
  std::vector<ObjectIndex> hidden;  // the others, visited frame by frame
  for (ObjectIndex k = 0; k < no; ++k) {
    const auto& oc = s.occluder[k];
    never_hidden[k] = std::all_of(oc.begin() + static_cast<std::ptrdiff_t>(from), oc.end(),
                                  [](std::uint32_t o) { return o == no_object; })
                          ? 1
                          : 0;
    if (!never_hidden[k]) {
      hidden.push_back(k);
      continue;
    }
    for (std::size_t n = std::max<std::size_t>(from, 1); n < nf; ++n) {
      if (s.rec(k, n)) continue;
      const Eigen::Vector3d e = s.estimate(k, n - 1);
      set(k, n, e, {e.allFinite() ? EstimateKind::Held : EstimateKind::None, no_object});
    }
    // Frame 0 unrecognized: no estimate (NaN, None), as the slots were made.
  }
  for (std::size_t n = from; n < nf && !hidden.empty(); ++n) {
    done = never_hidden;
    Visit visit{s, done, active, moves_with, set, n};
    for (const ObjectIndex k : hidden) visit(k);
  }
  // Hidden from the start (K6): the hidden object is where its occluder is, plus the offset they
  // have when it first appears. (With history released, every object was first seen before
  // `from`: these and the first estimates below are final; knowledge_horizon().)
  const bool whole = s.first_frame() == 0;
  for (ObjectIndex k = 0; k < no && whole; ++k) {
    std::size_t f = 0;
    while (f < nf && !s.rec(k, f)) ++f;
    if (f == 0 || f == nf || f < from || s.occluder[k][f - 1] == no_object) continue;
    const std::uint32_t o = s.occluder[k][f - 1];
    if (!s.estimate(o, f).allFinite()) continue;
    const Eigen::Vector3d off = s.position[k][f] - s.estimate(o, f);
    for (std::size_t n = f; n-- > 0 && s.occluder[k][n] == o;) {
      if (s.estimate(o, n).allFinite()) set(k, n, s.estimate(o, n) + off, {EstimateKind::K6, o});
    }
  }
  for (ObjectIndex k = 0; k < no && whole; ++k) {
    std::size_t first = 0;
    while (first < nf && !s.estimate(k, first).allFinite()) ++first;
    if (first < from) continue;  // the frames before it were given it already
    for (std::size_t n = 0; n < first && first < nf; ++n)
      set(k, n, s.estimate(k, first), {EstimateKind::First, no_object});
  }
}
#else
    ;
#endif

/// @brief K6 (objects hidden at the start; the paper's Sec. V-C sketch): "If an unrecognizable
/// object A becomes recognizable and it is close to another B at that time, A must have been
/// occluded by B."
///
/// For each object a unseen from frame 0 until its first sighting f, later than gap_max after the
/// start (an earlier first sighting is a missed detection, A2), and hidden by nothing in [0, f):
/// the object b nearest to a at f (b's position at f, or, if b was missed then, at its nearest
/// sighting within gap_max), if closer than d_near, hid it. Over [0, f),
/// S_H(b, a) = One-way(b) and S_D(a, b) = Near, both with source K6. estimate_positions() then
/// puts a at b plus the offset they have at f. Monotone like the others: only Unknown values.
HIFES_INLINE std::size_t apply_k6(InferenceState& s)
#if HIFES_BODIES
{
  std::size_t changed = 0;
  const std::size_t nf = s.frame_count(), no = s.object_count();
  const auto& times = s.states.times();
  // History released (drop_before()): only after every object was seen (knowledge_horizon()), so
  // every first sighting and all K6 writes lie before it, final.
  if (s.first_frame() > 0) return 0;
  for (ObjectIndex a = 0; a < no; ++a) {
    std::size_t f = 0;
    while (f < nf && !s.rec(a, f)) ++f;
    if (f == 0 || f == nf || times[f] - times[0] <= s.params.gap_max) continue;
    bool hidden = false;
    for (std::size_t n = 0; n < f && !hidden; ++n) hidden = s.occluder[a][n] != no_object;
    if (hidden) continue;
    ObjectIndex best = no;
    double best_d = s.params.d_near;
    for (ObjectIndex b = 0; b < no; ++b) {
      if (b == a) continue;
      // b where a appears: seen at f, or (missed at f) at its nearest sighting within gap_max
      std::optional<std::size_t> seen;
      for (std::size_t w = 0; !seen && w < nf; ++w) {
        const bool lo_ok = w <= f && times[f] - times[f - w] <= s.params.gap_max;
        const bool hi_ok = f + w < nf && times[f + w] - times[f] <= s.params.gap_max;
        if (!lo_ok && !hi_ok) break;
        if (lo_ok && s.rec(b, f - w))
          seen = f - w;
        else if (hi_ok && s.rec(b, f + w))
          seen = f + w;
      }
      if (!seen) continue;
      const double d = (s.position[a][f] - s.position[b][*seen]).norm();
      if (d < best_d) best = b, best_d = d;
    }
    if (best == no) continue;
    auto& pair = s.states.stored_pair(a, best);
    for (std::size_t n = 0; n < f; ++n) {
      if (s.occluder[best][n] == a) break;  // never make the two hide each other
      changed += pair.distance.fill(n, Distance::Near, Source::K6);
      changed += detail::set_one_way(s, best, a, n, Source::K6);
    }
  }
  return changed;
}
#else
    ;
#endif

/// @brief K4 (tunnel effect): an object unrecognized over a run, seen before and after, that
/// nothing hides anywhere in the run, moved (s_M = Yes over the run) if its positions before and
/// after differ by more than a_disp, or, with Extensions::k4_through, if it moved both at the
/// frame before and at the frame after (a short miss in mid-motion: it did not stop unseen, A4);
/// else it did not (No). @return the number of values filled.
/// @p from: the runs that end before it are left as they are (the frames before it final, as
/// the Observer's evaluations have them); 0: every run.
HIFES_INLINE std::size_t apply_k4(InferenceState& s, std::size_t from = 0)
#if HIFES_BODIES
{
  std::size_t changed = 0;
  const std::size_t nf = s.frame_count();
  const std::size_t lo = std::max<std::size_t>(s.first_frame(), 1);  // frames held (drop_before())
  for (ObjectIndex k = 0; k < s.object_count(); ++k) {
    std::size_t n = std::min(std::max(from, lo), nf);
    if (n > lo && !s.rec(k, n - 1)) {  // an unseen run holds `from`: nothing to fill if it goes on to the end
      std::size_t e = n;
      while (e < nf && !s.rec(k, e)) ++e;
      if (e == nf) continue;  // (so an object out of view costs no walk back over its absence)
    }
    while (n > lo && !s.rec(k, n - 1)) --n;  // the start of the unseen run that holds `from`
    if (n == lo && n < nf && !s.rec(k, n) && s.released_run(k) != nullptr) {
      // a run begun before the frames held, released only where something hid it: K4 leaves it
      while (n < nf && !s.rec(k, n)) ++n;
      ++n;
    }
    while (n < nf) {
      if (s.rec(k, n) || !s.rec(k, n - 1)) {
        ++n;
        continue;
      }
      std::size_t e = n;
      bool hidden = false;
      while (e < nf && !s.rec(k, e)) hidden |= s.occluder[k][e] != no_object, ++e;
      if (e < nf && !hidden) {  // seen again at e
        const double d = (s.position[k][e] - s.position[k][n - 1]).norm();
        const auto& mk = s.states.object(k).movement;
        const bool moving_through = s.ext.k4_through && mk[n - 1] == Movement::Yes && mk[e] == Movement::Yes;
        const Movement m = d > s.params.a_disp || moving_through ? Movement::Yes : Movement::No;
        for (std::size_t t = n; t < e; ++t) changed += s.states.object(k).movement.fill(t, m, Source::K4);
      }
      n = e + 1;
    }
  }
  return changed;
}
#else
    ;
#endif

namespace detail {
/// Calls @p f(front, hidden, n, e, m, released) for each One-way run [n, e) of the stored pair
/// @p ps (one front throughout), m being its first frame at which the front is still (s_M = No), e
/// if none: the runs K5 reads (apply_k5(), and the Observer's settled_state()). @p released: the
/// part of the run before the frames held, if it began before them (InferenceState::ReleasedOneWay;
/// else null): what f reads there.
template <typename F>
void for_each_k5_run(const InferenceState& s, const PairStates& ps, F&& f, std::size_t from = 0) {
  const std::size_t nf = s.frame_count(), lo = s.first_frame();
  std::size_t n = std::min(std::max(from, lo), nf);
  // The run that holds `from` (from its start); the runs that end before it are not visited.
  if (n < nf && ps.hierarchy[n].is_one_way()) {
    const ObjectIndex front = ps.hierarchy[n].front;
    while (n > lo && ps.hierarchy[n - 1].is_one_way(front)) --n;
  }
  while (n < nf) {
    const Hierarchy h = ps.hierarchy[n];
    if (!h.is_one_way()) {
      ++n;
      continue;
    }
    const ObjectIndex a = h.front, b = ps.pair.other(h.front);
    std::size_t e = n;
    while (e < nf && ps.hierarchy[e].is_one_way(a)) ++e;
    const auto& ma = s.states.object(a).movement;
    const InferenceState::ReleasedOneWay* released =
        n == lo ? s.released_one_way_run(ps.pair.first, ps.pair.second, a) : nullptr;
    std::size_t m = n;
    if (released != nullptr && released->m) {
      m = *released->m;
    } else {
      while (m < e && ma[m] != Movement::No) ++m;
    }
    f(a, b, released != nullptr ? released->start : n, e, m, released);
    n = e;
  }
}
}  // namespace detail

/// @brief K5 (object permanence): while B is hidden by A, B keeps its offset to A (A3) once the
/// hiding has settled, from the first frame m of the One-way(A) run at which s_M^A = No.
///
/// From m on: if A's estimate moves more than a_disp away from where it was at m at any frame of
/// the run, s_M^B = s_M^A and S_C = Yes wherever A moves; otherwise s_M^B = No (where A is
/// unseen and not known still, only once A's own movement is filled: down a stack, A's estimate
/// follows its carrier only after the round that fills A).
/// Needs estimate_positions() to have run. Reading: docs/algorithm.md. @return the number of values filled.
/// @p from: only the frames from it on are filled (those before final, as the Observer's
/// evaluations have them; the runs that hold it are still read whole); 0: all.
HIFES_INLINE std::size_t apply_k5(InferenceState& s, std::size_t from = 0)
#if HIFES_BODIES
{
  std::size_t changed = 0;
  // Only stored pairs: a derived pair is never One-way.
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    auto& ps = s.states.stored_at(i);
    detail::for_each_k5_run(
        s, ps,
        [&](ObjectIndex a, ObjectIndex b, std::size_t, std::size_t e, std::size_t m,
            const InferenceState::ReleasedOneWay* released) {
          if (m == e) return;
          const auto& ma = s.states.object(a).movement;
          double moved = 0.0;
          // A's estimate is final only where A is seen or known still: where A is unseen
          // and may move (a stack: A is itself hidden, and carried by what K5 fills this
          // round), "A did not move" is left to a later round, which sees A's estimate
          // follow its own carrier.
          bool settled = true;
          std::size_t t0 = m;  // (the frames released: what they showed)
          Eigen::Vector3d at_m = Eigen::Vector3d::Zero();
          if (released != nullptr && m < s.first_frame()) {
            at_m = released->at_m, moved = released->moved, settled = released->settled, t0 = s.first_frame();
          } else {
            at_m = s.estimate(a, m);
          }
          for (std::size_t t = t0; t < e; ++t) {
            const double d = (s.estimate(a, t) - at_m).norm();
            if (d > moved) moved = d;
            settled &= s.rec(a, t) || ma[t] == Movement::No;
          }
          auto& mb = s.states.object(b).movement;
          for (std::size_t t = std::max(m, from); t < e; ++t) {
            if (moved > s.params.a_disp) {
              if (ma[t] != Movement::Unknown) changed += mb.fill(t, ma[t], Source::K5);
              if (ma[t] == Movement::Yes) changed += ps.co_movement.fill(t, CoMovement::Yes, Source::K5);
            } else if (settled || ma[t] == Movement::No) {
              changed += mb.fill(t, Movement::No, Source::K5);
            }
          }
        },
        from);
  }
  return changed;
}
#else
    ;
#endif

/// @brief What one pass of the fixpoint driver filled (KnowledgeReport::passes, KnowledgeHook).
struct PassRecord {
  int round = 0;             ///< 1-based round of the driver
  Source rule = Source::K1;  ///< K1, K2, K3 (their forward sweep: one record each per round), K6, K4 or K5
  std::size_t filled = 0;    ///< values that pass filled (Bridge and Held fills count with K1)
};

/// @brief Called after each pass with what it filled and the state as it is then: for studies
/// of the fixpoint (the state may be read, not changed).
using KnowledgeHook = std::function<void(const PassRecord&, const InferenceState&)>;

/// @brief What the fixpoint driver did.
struct KnowledgeReport {
  /// Rounds of the driver, the last of which changed nothing (1 when nothing was Unknown-fillable).
  int rounds = 0;
  /// Values filled at the end, by source: K1..K6, Bridge, Held (index fill_index(source)).
  std::array<std::size_t, filling_sources> filled{};
  /// Per round, per pass: K1, K2, K3, K6, K4, K5 in the order they run.
  std::vector<PassRecord> passes;

  /// @brief Values filled by @p rule (K1..K6, Bridge or Held) at the end.
  [[nodiscard]] std::size_t filled_by(Source rule) const noexcept {
    return rule == Source::Observed || rule == Source::Unknown ? 0 : filled[fill_index(rule)];
  }
};

namespace detail {
/// Values per Source (index: the Source).
using SourceCounts = std::array<std::size_t, static_cast<std::size_t>(Source::Unknown) + 1>;

/// Adds to @p by the sources of @p s's values at the frames [from, to): the objects' s_M and the
/// stored pairs' S_D, S_C and S_H (a derived pair holds only Observed and Unknown values).
HIFES_INLINE void count_sources(const InferenceState& s, std::size_t from, std::size_t to, SourceCounts& by)
#if HIFES_BODIES
{
  if (from >= to) return;
  const auto count = [&](const auto& sources) {
    // four tallies, summed at the end: consecutive equal sources do not wait on one counter
    std::array<SourceCounts, 4> lane{};
    std::size_t i = from;
    for (; i + 4 <= to; i += 4) {
      for (std::size_t j = 0; j < 4; ++j) ++lane[j][static_cast<std::size_t>(sources[i + j])];
    }
    for (; i < to; ++i) ++lane[0][static_cast<std::size_t>(sources[i])];
    for (const auto& l : lane) {
      for (std::size_t v = 0; v < l.size(); ++v) by[v] += l[v];
    }
  };
  for (const auto& o : s.states.objects()) count(o.movement.sources());
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    const auto& p = s.states.stored_at(i);
    count(p.distance.sources());
    count(p.co_movement.sources());
    count(p.hierarchy.sources());
  }
}
#else
    ;
#endif

/// run_knowledge() on a state whose frames before @p from hold what run_knowledge() gives them
/// already (final: the Observer's settled frames, copied from its last evaluation), and whose
/// frames from it on are as observed: only those are swept and filled (K4 and K5 read their runs
/// that began before it whole), and the estimates before it are kept. The same state as
/// run_knowledge() on the whole (tests/test_observe_cache.cpp); the report's rounds, passes and
/// values filled are those of the frames swept.
HIFES_INLINE KnowledgeReport run_knowledge_from(InferenceState& s, const KnowledgeSwitches& on,
                                                const KnowledgeHook& hook, std::size_t from);
}  // namespace detail

/// @brief Runs K1..K6 until nothing changes.
///
/// Each round sweeps K1, K2 and K3 forward frame by frame, each frame to its own fixpoint (when
/// K1 writes into earlier frames, as its bridge does, the sweep goes back to the earliest of them),
/// then applies K6, K4 and K5 over the whole sequence. Why it ends: a pass only fills Unknown
/// values and never changes a known one, so every round but the last fills at least one of the
/// finitely many values (objects x frames x 2 + pairs x frames x 3), and the iteration is monotone.
/// Why the order does not change the answer: K1..K3 read only s_V, S_D, S_H and observed
/// positions and movement (K1's held position), depend on the same and earlier frames (and on
/// s_V of later ones), and K4/K5 never write S_D or S_H (K6 writes them only before an
/// object's first sighting, where K1..K3 have nothing to read; the next round's sweep carries
/// them); so the forward sweep leaves K1..K3 at their fixpoint before K4 and K5 read the
/// hierarchy. K4 -> K5 (a frame-out while carrying) and K5 -> K5 (a stack) chains are what later
/// rounds resolve; rounds <= stack depth + 2. Positions are re-estimated each round (they follow
/// the movement K4/K5 fill). @p hook, if set, is called after each pass.
/// Cost: O(rounds x frames x pairs).
inline KnowledgeReport run_knowledge(InferenceState& s, const KnowledgeSwitches& on = {},
                                     const KnowledgeHook& hook = {}) {
  return detail::run_knowledge_from(s, on, hook, 0);
}

namespace detail {
HIFES_INLINE KnowledgeReport run_knowledge_from(InferenceState& s, const KnowledgeSwitches& on,
                                                const KnowledgeHook& hook, std::size_t from)
#if HIFES_BODIES
{
  KnowledgeReport r;
  const auto record = [&](Source rule, std::size_t filled) {
    r.passes.push_back({r.rounds, rule, filled});
    if (hook) hook(r.passes.back(), s);
    return filled;
  };
  for (;;) {
    ++r.rounds;
    std::size_t changed = 0, f1 = 0, f2 = 0, f3 = 0;
    for (std::size_t n = std::max<std::size_t>(from, 1); n < s.frame_count(); ++n) {
      for (;;) {
        std::size_t earliest = n;
        const std::size_t c1 = on.k1 ? apply_k1_at(s, n, &earliest) : 0;
        const std::size_t c2 = on.k2 ? apply_k2_at(s, n) : 0;
        const std::size_t c3 = on.k3 ? apply_k3_at(s, n) : 0;
        f1 += c1, f2 += c2, f3 += c3;
        if (c1 + c2 + c3 == 0) break;
        changed += c1 + c2 + c3;
        if (earliest < n) {
          n = std::max<std::size_t>(earliest, 1);  // K1 wrote into earlier frames: sweep them again
        }
      }
    }
    record(Source::K1, f1);
    record(Source::K2, f2);
    record(Source::K3, f3);
    if (on.k6) changed += record(Source::K6, apply_k6(s));
    estimate_positions(s, from);
    if (on.k4) changed += record(Source::K4, apply_k4(s, from));
    if (on.k5) changed += record(Source::K5, apply_k5(s, from));
    if (changed == 0) break;  // the estimate of this round is final: nothing changed after it
  }
  // Provenance counts, for reports and tests: of the frames swept (all, from 0).
  SourceCounts by_source{};
  count_sources(s, from, s.frame_count(), by_source);
  for (std::size_t i = 0; i < by_source.size(); ++i) {
    const auto src = static_cast<Source>(i);
    if (src != Source::Observed && src != Source::Unknown) r.filled[fill_index(src)] = by_source[i];
  }
  return r;
}
#else
    ;
#endif

/// Where the knowledge of an Observer's evaluation may start: the state its last evaluation left
/// (brought up to date in place by run_knowledge_in_place()) and the frame before which that is
/// final (its Settled::all()); none: from the start.
struct KnowledgeStart {
  InferenceState* done = nullptr;  ///< the last evaluation's state, or null
  std::size_t from = 0;            ///< frames before it are final in it
  /// Per object (or empty): s_M reset and filled anew from here where before `from` (an open
  /// unseen run K4 decides at its end: Settled::reset); the events and the task go on from there.
  std::vector<std::size_t> movement_from;
  std::array<std::size_t, filling_sources> filled{};  ///< its values filled (KnowledgeReport::filled)
  bool resolved = false;  ///< `from` walked back and `prefix` counted (at the first run)
  SourceCounts prefix{};  ///< the sources of done's values before `from`
  bool current = false;   ///< done holds the last run's knowledge (it ran in place)
  std::size_t slot = 0;   ///< which of RawStateCache's dirty() records follows done
};

/// Writes an object's positions from a frame on: fill(k, from, out) resizes out to the frames and
/// writes out[n] for n >= from (RawStateCache::position_fill()).
using PositionFill = std::function<void(ObjectIndex, std::size_t, FrameVector<Eigen::Vector3d>&)>;

/// Brings @p done, the state run_knowledge() left for an earlier stage of a stream, to the raw
/// state @p raw of this stage (inference_state()), keeping done's values before @p from (final
/// there): afterwards @p done is @p raw with those values (the state variables with their
/// sources, the occluders; the estimates, which estimate_positions() computes from @p from on)
/// at the frames before @p from, pairs stored in either stored. Only what may differ is written: the frames
/// from @p from on; an object's recognizability, positions and velocities from min(@p from, dirty[k]) on,
/// where @p dirty[k] is the first frame of k that @p raw changed since @p done was last brought to it (0:
/// unknown).
/// The positions come from @p fill where given (a raw state that keeps none: RawStateCache), else
/// from @p raw.
/// @return false (and @p done unchanged) when @p raw is not a longer stage of it (other objects,
/// parameters or frames; other recognizability before @p from).
HIFES_INLINE bool sync_final(InferenceState& done, const InferenceState& raw,
                             const std::vector<std::size_t>& dirty, std::size_t from,
                             const PositionFill& fill = {},
                             const std::vector<std::size_t>* movement_from = nullptr)
#if HIFES_BODIES
{
  const std::size_t no = raw.object_count(), nf = raw.frame_count(), old = done.frame_count();
  if (done.object_count() != no || old > nf || from > old || dirty.size() != no ||
      done.position.size() != no || done.occluder.size() != no || !(done.params == raw.params) ||
      !(done.ext == raw.ext) || (old > 0 && done.states.time(old - 1) != raw.states.time(old - 1)))
    return false;
  const auto first = [&](ObjectIndex k) { return std::min(dirty[k], from); };
  for (ObjectIndex k = 0; k < no; ++k) {
    const auto &a = done.states.object(k).recognizability.values(),
               &b = raw.states.object(k).recognizability.values();
    const auto d = static_cast<std::ptrdiff_t>(first(k));
    if (!std::equal(a.begin() + d, a.begin() + static_cast<std::ptrdiff_t>(from), b.begin() + d))
      return false;
  }
  // Velocities first: the only step that can refuse (no velocities: a state built by hand), and
  // then at the first object, before anything changed.
  for (ObjectIndex k = 0; k < no; ++k) {
    if (!done.states.copy_velocities_from(raw.states, k, first(k))) return false;
  }
  for (std::size_t n = old; n < nf; ++n) done.states.append_frame(raw.states.time(n));
  for (ObjectIndex k = 0; k < no; ++k) {
    const std::size_t d = first(k);
    auto& o = done.states.object(k);
    o.recognizability.assign_from(raw.states.object(k).recognizability, d);
    o.movement.assign_from(raw.states.object(k).movement,
                           movement_from != nullptr ? std::min(from, (*movement_from)[k]) : from);
    if (fill) {
      fill(k, d, done.position[k]);
    } else {
      detail::grow(done.position[k], nf);
      std::copy(raw.position[k].begin() + static_cast<std::ptrdiff_t>(d), raw.position[k].end(),
                done.position[k].begin() + static_cast<std::ptrdiff_t>(d));
    }
    // A raw state has no occluders (it may not even keep the lists: RawStateCache).
    detail::grow(done.occluder[k], nf);
    std::fill(done.occluder[k].begin() + static_cast<std::ptrdiff_t>(from), done.occluder[k].end(),
              no_object);
    // The estimates: estimate_positions(s, from), the first reader, computes them from `from` on.
  }
  for (std::size_t i = 0; i < raw.states.stored_pair_count(); ++i) {
    const PairStates& r = raw.states.stored_at(i);
    const bool had = done.states.is_stored(r.pair.first, r.pair.second);
    PairStates& p = done.states.stored_pair(r.pair.first, r.pair.second);
    const std::size_t f = had ? from : 0;  // a pair new to done: all its frames are raw's
    p.distance.assign_from(r.distance, f);
    p.co_movement.assign_from(r.co_movement, f);
    p.hierarchy.assign_from(r.hierarchy, f);
  }
  for (std::size_t i = 0; i < done.states.stored_pair_count(); ++i) {
    PairStates& p = done.states.stored_at(i);
    if (raw.states.is_stored(p.pair.first, p.pair.second)) continue;
    const PairView v = raw.states.pair(p.pair.first, p.pair.second);  // derived in raw
    for (std::size_t n = from; n < nf; ++n) {
      p.distance.observe(n, v.distance[n]);
      p.co_movement.observe(n, v.co_movement[n]);
      p.hierarchy.observe(n, v.hierarchy[n]);
    }
  }
  return true;
}
#else
    ;
#endif

/// run_knowledge() on the raw state @p raw of a stream, computed in place in @p start.done, the
/// state of an earlier stage whose frames before start.from are final: sync_final(), then
/// run_knowledge_from() (the report's values filled counted whole: the frames before from
/// start.prefix). The same state as run_knowledge() on a copy of @p raw (tests/test_observe_cache.cpp).
/// @p dirty, @p fill: as in sync_final(). @return none when @p raw is not a longer stage of start.done
/// (start.done is unchanged then; run the knowledge on a copy of @p raw instead).
///
/// The sweep starts before any K1 bridge or held position that ends at start.from: those are
/// written back from a later frame, so a sweep that found them already in place would let K2 or
/// K3 fill the frames after with their own source, before K1 (the same values, another provenance).
HIFES_INLINE std::optional<KnowledgeReport> run_knowledge_in_place(KnowledgeStart& start,
                                                                   const InferenceState& raw,
                                                                   const std::vector<std::size_t>& dirty,
                                                                   const KnowledgeSwitches& on,
                                                                   const PositionFill& fill = {})
#if HIFES_BODIES
{
  start.current = false;
  if (start.done == nullptr) return std::nullopt;
  InferenceState& done = *start.done;
  if (!start.resolved) {
    std::size_t from = std::min(start.from, done.frame_count());
    const auto written_back = [&](std::size_t n) {
      for (std::size_t i = 0; i < done.states.stored_pair_count(); ++i) {
        const PairStates& p = done.states.stored_at(i);
        const Source d = p.distance.source(n), h = p.hierarchy.source(n);
        if (d == Source::Bridge || d == Source::Held || h == Source::Bridge || h == Source::Held) return true;
      }
      return false;
    };
    while (from > 0 && written_back(from - 1)) --from;
    // The counts before `from`: done's filled less those of the frames after.
    SourceCounts after{};
    count_sources(done, from, done.frame_count(), after);
    for (std::size_t i = 0; i < after.size(); ++i) {
      const auto src = static_cast<Source>(i);
      if (src == Source::Observed || src == Source::Unknown) continue;
      const std::size_t total = start.filled[fill_index(src)];
      if (after[i] > total) start.done = nullptr;  // not done's report: no start
      start.prefix[i] = total - std::min(total, after[i]);
    }
    start.from = from;
    start.resolved = true;
    if (start.done == nullptr) return std::nullopt;
  }
  HIFES_REQUIRE(start.from >= done.first_frame(),
                "run_knowledge_in_place: the knowledge would start at frame " + std::to_string(start.from) +
                    ", before the frames held (from " + std::to_string(done.first_frame()) + ")");
  // Objects whose s_M is reset from before `from` (an open unseen run, filled whole by K4 when it
  // ends): the counts of their values there, before and after, keep `prefix` done's.
  const auto& mf = start.movement_from;
  const bool early = mf.size() == done.object_count() &&
                     std::any_of(mf.begin(), mf.end(), [&](std::size_t f) { return f < start.from; });
  const auto count_early = [&](SourceCounts& by) {
    for (ObjectIndex k = 0; early && k < mf.size(); ++k) {
      const auto& m = done.states.object(k).movement;
      for (std::size_t t = mf[k]; t < start.from; ++t) ++by[static_cast<std::size_t>(m.source(t))];
    }
  };
  if (early) {
    for (const std::size_t f : mf) {
      HIFES_REQUIRE(f >= done.first_frame(), "run_knowledge_in_place: s_M would be reset from frame " +
                                                 std::to_string(f) + ", before the frames held (from " +
                                                 std::to_string(done.first_frame()) + ")");
    }
  }
  SourceCounts before{};
  count_early(before);
  if (!sync_final(done, raw, dirty, start.from, fill, early ? &mf : nullptr)) return std::nullopt;
  KnowledgeReport r = run_knowledge_from(done, on, {}, start.from);
  SourceCounts after{};
  count_early(after);
  for (std::size_t i = 0; i < start.prefix.size(); ++i) {
    start.prefix[i] = start.prefix[i] + after[i] - before[i];
    const auto src = static_cast<Source>(i);
    if (src != Source::Observed && src != Source::Unknown) r.filled[fill_index(src)] += start.prefix[i];
  }
  start.current = true;
  return r;
}
#else
    ;
#endif

/// The median height of object k over the last frames (at most 15, at least 3) of the run,
/// ending before frame @p before, in which k was seen and observed still (s_M = No, not
/// filled): where it rested. (At most 15, as rest_position_from(): it reads a bounded stretch of
/// the past, which an Observer on an endless stream needs to release the rest.)
HIFES_INLINE std::optional<double> rest_height_before(const InferenceState& s, ObjectIndex k,
                                                      std::size_t before)
#if HIFES_BODIES
{
  const auto& m = s.states.object(k).movement;
  const auto resting = [&](std::size_t n) {
    return m[n] == Movement::No && m.source(n) == Source::Observed && s.rec(k, n);
  };
  const std::size_t lo = s.first_frame();  // the frames held (drop_before())
  std::size_t b = before;
  while (b > lo && !resting(b - 1)) --b;
  if (b == lo && lo > 0 && b < s.frame_count() && !s.rec(k, b)) {
    // in an unseen run begun before the frames held: the rest before it, as the frames released had it
    if (const auto* released = s.released_run(k)) return released->rest;
  }
  std::vector<double> z;
  while (z.size() < 15 && b > 0 && resting(b - 1)) z.push_back(s.position[k][--b].z());
  if (z.size() < 3) return std::nullopt;  // never seen at rest before
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  return z[z.size() / 2];
}
#else
    ;
#endif

/// The first frame rest_height_before(s, k, @p before) reads (not before s.first_frame()).
HIFES_INLINE std::size_t rest_reads_from(const InferenceState& s, ObjectIndex k, std::size_t before)
#if HIFES_BODIES
{
  const auto& m = s.states.object(k).movement;
  const auto resting = [&](std::size_t n) {
    return m[n] == Movement::No && m.source(n) == Source::Observed && s.rec(k, n);
  };
  const std::size_t lo = s.first_frame();
  std::size_t b = std::min(before, s.frame_count());
  while (b > lo && !resting(b - 1)) --b;
  if (b == lo && lo > 0 && b < s.frame_count() && !s.rec(k, b) && s.released_run(k) != nullptr)
    return before;  // what it reads before the frames held, the frames released gave (ReleasedUnseen::rest)
  for (std::size_t z = 0; b > lo && resting(b - 1) && z < 15; ++z) --b;
  return b > 0 ? b - 1 : 0;  // and the frame before, which ends the run
}
#else
    ;
#endif

/// What the frames of k's unseen run holding @p h would leave to InferenceState::ReleasedUnseen
/// were they released (release_state()): from where it began, whether something hid it in it,
/// whether the seen run before it lasted more than gate_blip, and the rest before it.
HIFES_INLINE InferenceState::ReleasedUnseen released_unseen_at(const InferenceState& s, ObjectIndex k,
                                                               std::size_t h, bool with_rest = true)
#if HIFES_BODIES
{
  const std::size_t first = s.first_frame();
  InferenceState::ReleasedUnseen r;
  r.open = true;
  std::size_t x = h;
  while (x > first && !s.rec(k, x - 1)) --x;
  for (std::size_t t = x; t < h && !r.hidden; ++t) r.hidden = s.occluder[k][t] != no_object;
  if (const auto* old = x == first && first > 0 && !s.rec(k, first) ? s.released_run(k) : nullptr) {
    r.start = old->start, r.hidden = r.hidden || old->hidden, r.seen_long = old->seen_long,
    r.rest = old->rest;
    return r;
  }
  r.start = x;
  if (x > first) {
    const auto& times = s.states.times();
    std::size_t s0 = x - 1;  // the seen run before, walked back as far as it takes
    while (s0 > first && s.rec(k, s0 - 1) && times[x - 1] - times[s0] <= s.params.gate_blip) --s0;
    r.seen_long = times[x - 1] - times[s0] > s.params.gate_blip;
    if (with_rest) r.rest = rest_height_before(s, k, x);
  }
  return r;
}
#else
    ;
#endif

/// Whether the history may be released inside @p k's unseen run holding @p h: K4 and the settled
/// scan leave a run that something hides in to K5 and stop at a seen run longer than gate_blip
/// before it, a later stop of k reads back only to its last motion (k is still here) and the
/// rest before the run: all of it kept by InferenceState::ReleasedUnseen.
HIFES_INLINE bool released_unseen_ok(const InferenceState& s, ObjectIndex k, std::size_t h)
#if HIFES_BODIES
{
  if (s.states.object(k).movement[h] != Movement::No) return false;
  const auto r = released_unseen_at(s, k, h, false);
  if (!r.hidden || !r.seen_long || r.start == 0) return false;
  // the rest before it lies in the frames held (or was kept)
  return r.start < s.first_frame() || rest_reads_from(s, k, r.start) >= s.first_frame();
}
#else
    ;
#endif

/// What the frames of the One-way(@p front) run of @p ps holding @p h would leave to
/// InferenceState::ReleasedOneWay were they released.
HIFES_INLINE InferenceState::ReleasedOneWay released_one_way_at(const InferenceState& s, const PairStates& ps,
                                                                ObjectIndex front, std::size_t h)
#if HIFES_BODIES
{
  const std::size_t first = s.first_frame();
  InferenceState::ReleasedOneWay r;
  std::size_t x = h;
  while (x > first && ps.hierarchy[x - 1].is_one_way(front)) --x;
  const auto* old =
      x == first && first > 0 ? s.released_one_way_run(ps.pair.first, ps.pair.second, front) : nullptr;
  if (old != nullptr) {
    r = *old;
  } else {
    r.start = x;
  }
  r.open = true;
  r.front = front;
  const auto& ma = s.states.object(front).movement;
  std::size_t t = old != nullptr ? first : x;
  if (!r.m) {
    while (t < h && ma[t] != Movement::No) ++t;
    if (t < h) r.m = t, r.at_m = s.estimate(front, t);
  }
  if (r.m) {
    for (std::size_t u = std::max(*r.m, t); u < h; ++u) {
      r.moved = std::max(r.moved, (s.estimate(front, u) - r.at_m).norm());
      r.settled = r.settled && (s.rec(front, u) || ma[u] == Movement::No);
      if (!r.moving && ma[u] == Movement::Yes) r.moving = u;
      if (!r.unknown && ma[u] == Movement::Unknown) r.unknown = u;
    }
  }
  return r;
}
#else
    ;
#endif

/// Whether the history may be released inside that run: K5 reads the front's moves from where
/// it was still, which InferenceState::ReleasedOneWay keeps; the settled scan reads where it
/// first moved after, unless it moved more than a_disp (decided): so not while it has moved
/// less.
HIFES_INLINE bool released_one_way_ok(const InferenceState& s, const PairStates& ps, ObjectIndex front,
                                      std::size_t h)
#if HIFES_BODIES
{
  const auto r = released_one_way_at(s, ps, front, h);
  return !r.m || r.moved > s.params.a_disp || (!r.moving && (!r.unknown || !r.settled));
}
#else
    ;
#endif

/// Releases the frames of @p s before @p n (InferenceState::drop_before()), keeping what the runs
/// that hold @p n showed before it (InferenceState::ReleasedUnseen, ReleasedOneWay): an Observer's
/// history, released up to the horizon knowledge_horizon() and the others allow.
HIFES_INLINE void release_state(InferenceState& s, std::size_t n)
#if HIFES_BODIES
{
  n = std::min(n, s.frame_count());
  if (n <= s.first_frame()) return;
  std::vector<InferenceState::ReleasedUnseen> unseen(s.object_count());
  for (ObjectIndex k = 0; k < s.object_count(); ++k) {
    if (!s.rec(k, n)) unseen[k] = released_unseen_at(s, k, n);
  }
  std::vector<std::pair<std::size_t, InferenceState::ReleasedOneWay>> one_way;
  for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
    const PairStates& ps = s.states.stored_at(i);
    if (ps.hierarchy[n].is_one_way())
      one_way.emplace_back(pair_index(ps.pair, s.object_count()),
                           released_one_way_at(s, ps, ps.hierarchy[n].front, n));
  }
  s.released_unseen = std::move(unseen);
  s.released_one_way = std::move(one_way);
  s.drop_before(n);
}
#else
    ;
#endif

HIFES_INLINE std::size_t releasable_at_or_before(const InferenceState& s, std::size_t h,
                                                 std::optional<std::size_t> reads_from = std::nullopt);

/// The first frame that the knowledge brought up to date in place from @p from
/// (run_knowledge_in_place() on @p s, whose frames before @p from are final, with any frames
/// after) may read: the frames before it may be released (InferenceState::drop_before()) and it
/// gives the same state from there on. What it reads before @p from:
/// - the start's walk back over K1's bridge and held positions (at most gap_max), and K1 there
///   (gap_max further back, and the frame before);
/// - K4: an unseen run holding one of those frames, back to the frame before it (the position it
///   compares with); K5: a One-way run holding one, back to the frame before it (its start, and
///   where the front is still);
/// - K6 and the first estimates read from frame 0 until every object has been seen: 0 until then
///   (an object not yet seen holds the whole history), and @p s.first_frame() is then 0.
/// Later starts only read from later frames: every run holding a frame from the result on holds
/// the result, or began after it.
HIFES_INLINE std::size_t knowledge_horizon(const InferenceState& s, std::size_t from)
#if HIFES_BODIES
{
  const std::size_t nf = s.frame_count(), no = s.object_count();
  from = std::min(from, nf);
  if (from == 0) return 0;
  if (s.first_frame() == 0) {  // every object seen before `from`
    for (ObjectIndex k = 0; k < no; ++k) {
      std::size_t f = 0;
      while (f < from && !s.rec(k, f)) ++f;
      if (f >= from) return 0;
    }
  }
  const auto& times = s.states.times();
  const std::size_t first = s.first_frame();
  std::size_t h = from - 1;
  while (h > first && times[from - 1] - times[h - 1] <= 2.0 * s.params.gap_max) --h;
  if (h > first) --h;
  return releasable_at_or_before(s, h);
}
#else
    ;
#endif

/// The latest frame at or before @p h at which the history of @p s may be released as far as its
/// runs go: one that holds it is released into only where what reads it later reads what
/// release_state() keeps (released_unseen_ok(), released_one_way_ok()); else before the run.
/// Nothing reads before @p reads_from (default @p h) but what walks back over a run holding a frame
/// it reads: an unseen run that ended before it (its object seen again since) is read by nothing
/// later, and is released into. (Else, in a crowd with a few objects missed at every frame, each
/// run would send the frame before the next one, down to a frame at which nothing is missed.)
HIFES_INLINE std::size_t releasable_at_or_before(const InferenceState& s, std::size_t h,
                                                 std::optional<std::size_t> reads_from)
#if HIFES_BODIES
{
  const std::size_t first = s.first_frame(), no = s.object_count();
  h = std::min(h, s.frame_count() > 0 ? s.frame_count() - 1 : 0);
  const std::size_t read = std::min(reads_from.value_or(h), s.frame_count());
  for (bool lowered = true; lowered && h > first;) {
    lowered = false;
    for (ObjectIndex k = 0; k < no; ++k) {
      if (s.rec(k, h)) continue;
      std::size_t n = h, e = h + 1;
      while (n > first && !s.rec(k, n)) --n;
      while (e < read && !s.rec(k, e)) ++e;
      if (e < read) continue;  // seen again before anything reads
      if (n < h && !released_unseen_ok(s, k, h)) h = n, lowered = true;
    }
    for (std::size_t i = 0; i < s.states.stored_pair_count(); ++i) {
      const auto& ps = s.states.stored_at(i);
      const auto& hh = ps.hierarchy;
      if (!hh[h].is_one_way()) continue;
      const ObjectIndex front = hh[h].front;
      std::size_t n = h;
      while (n > first && hh[n].is_one_way(front)) --n;
      if (n < h && !released_one_way_ok(s, ps, front, h)) h = n, lowered = true;
    }
  }
  return h;
}
#else
    ;
#endif
}  // namespace detail

}  // namespace hifes
