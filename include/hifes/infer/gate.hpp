// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// @file
/// @brief The detection gate: drops implausible detections before inference, and keeps each
/// dropped one, with its reason, in a report (nothing is lost silently).
///
/// Hi-Fes trusts every detection (paper Sec. V-C: "cannot currently cope with a false
/// positive"). The gate removes the three kinds of false detection a colour-and-size tracker
/// makes, each by a rule with its own parameters (Parameters::gate_*):
/// - **Coincide**: a detection within gate_coincide of another object's detection in the same
///   frame, while its own last accepted detection is farther than d_near: two rigid objects
///   cannot share a centre, so it is the other's blob.
/// - **Speed**: a detection farther from the last accepted one (within gap_max) than a hand
///   can carry an object, gate_speed x elapsed time + gate_slack, and as far from the next one
///   within gap_max, if any: a spike. (Without an accepted detection within gap_max before it,
///   a detection is never dropped by speed.)
/// - **Blip**: a run of detections at most gate_blip long; before it, the object unseen for at
///   least gate_isolation (or since the start), or hidden (K1..K6 on the track without the
///   detections dropped so far), or last seen within d_near of another object; after it, unseen for at least
///   gate_isolation or to the end; and farther than d_near from where the object is estimated just before the
///   run and from where it is next seen for longer than gate_blip: a glimpse of an object that is elsewhere
///   (hidden in a box, under a dish). The knowledge is recomputed after each round of drops, at most 8
///   rounds.
///
/// On a track without false detections the gate drops nothing that changes the result; the
/// tests compare gated and ungated inference over the paper's tasks and the N-object scenarios.

#include <hifes/detail/grow.hpp>
#include <hifes/detail/sweep.hpp>
#include <hifes/infer/knowledge.hpp>
#include <hifes/infer/parameters.hpp>
#include <hifes/infer/raw_cache.hpp>
#include <hifes/infer/state_variables.hpp>
#include <hifes/track/sequence.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

namespace hifes {

/// @brief Why the gate dropped a detection.
enum class GateRule : std::uint8_t { Coincide, Speed, Blip };

/// @brief The name of a GateRule as reports and JSON print it.
[[nodiscard]] constexpr const char* to_string(GateRule g) noexcept {
  switch (g) {
    case GateRule::Coincide: return "coincide";
    case GateRule::Speed: return "speed";
    case GateRule::Blip: return "blip";
  }
  return "?";
}

/// @brief One dropped detection: which object, where and when, and why.
struct DroppedDetection {
  ObjectIndex object = 0;                              ///< the object whose detection was dropped
  std::size_t frame = 0;                               ///< the frame of the detection
  double time = 0.0;                                   ///< the time of that frame (s)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the position the tracker gave (m)
  GateRule rule = GateRule::Speed;                     ///< the rule that dropped it
};

/// @brief What the gate did, in frame order.
struct GateReport {
  std::vector<DroppedDetection> dropped;  ///< the dropped detections, in frame order then object order
};

namespace detail {
template <typename Scalar>
class GateCache;
template <typename Scalar>
std::optional<Accepted> gate_accepted(const TrackSequence<Scalar>& seq, const Parameters& params,
                                      GateReport* report, const KnowledgeSwitches& rules,
                                      std::optional<InferenceState>* state, KnowledgeReport* knowledge,
                                      const Extensions& ext = {},
                                      PairStorage storage = PairStorage::Interacting,
                                      RawStateCache<Scalar>* cache = nullptr,
                                      GateCache<Scalar>* decided = nullptr,
                                      KnowledgeStates* states = nullptr);
template <typename Scalar>
TrackSequence<Scalar> without_dropped(const TrackSequence<Scalar>& seq, const Accepted& accepted);
}  // namespace detail

/// @brief Returns @p seq with the implausible detections made unrecognized; @p report (if not
/// null) receives each of them. Places and parameters are kept. O(frames x objects^2) for the
/// coincide rule, O(frames x objects) for the others.
/// @throws InvalidArgument if @p params are invalid or @p seq exceeds InferenceLimits.
template <typename Scalar>
[[nodiscard]] TrackSequence<Scalar> gate_detections(const TrackSequence<Scalar>& seq,
                                                    const Parameters& params, GateReport* report = nullptr) {
  const auto accepted = detail::gate_accepted(seq, params, report, KnowledgeSwitches{}, nullptr, nullptr);
  return accepted ? detail::without_dropped(seq, *accepted) : seq;
}

namespace detail {
// The gate's work on one track: what is kept, and why each dropped detection was dropped.
template <typename Scalar>
struct Gate {
  const TrackSequence<Scalar>& seq;
  const Parameters& params;
  std::size_t nf, no;
  // keep[k][n]: the detection of k at n is accepted (only meaningful where recognized).
  Accepted keep;
  Accepted why;  // GateRule + 1 where dropped, else 0
  bool dropped_any = false;
  // A dropped detection: (frame, object), in the report's order.
  using Drop = std::pair<std::size_t, ObjectIndex>;
  std::vector<Drop> dropped;  // each drop(), in the order made
  // Per object: the first frame whose keep may have changed since the raw state last read it
  // (RawStateCache::update()'s hint; 0: any).
  std::vector<std::size_t> touched;
  // A run [a, b) of kept detections of one object (b: the first frame not kept, or nf).
  struct Run {
    std::size_t a, b;
  };
  // Per object: its runs in frame order, listed for the frames before stale[k] (list_runs()
  // brings them up to date); and the indices in runs of those the blip rule looks at (the
  // candidates), in order: a round reads only them, not every run of the history.
  std::vector<std::vector<Run>> runs;
  std::vector<std::vector<std::size_t>> candidate;
  std::vector<std::size_t> stale;  // per object: the first frame whose keep changed since listed
  // Per object: the runs that begin before it are no candidates any more (decided for good:
  // GateCache::fix_decided()); empty: none.
  std::vector<std::size_t> settled_runs;

  // Every detection kept. With @p cached, keep and why are left empty (GateCache fills them).
  Gate(const TrackSequence<Scalar>& s, const Parameters& p, bool cached = false)
      : seq(s),
        params(p),
        nf(s.frame_count()),
        no(s.object_count()),
        touched(no, 0),
        runs(no),
        candidate(no),
        stale(no, cached ? nf : 0) {
    if (cached) return;
    keep.assign(no, FrameVector<std::uint8_t>(nf, 0));
    why.assign(no, FrameVector<std::uint8_t>(nf, 0));
    keep_from(0);
  }
  // keep = recognized, from frame @p from on.
  void keep_from(std::size_t from) {
    for (std::size_t n = from; n < nf; ++n) {
      for (ObjectIndex k = 0; k < no; ++k) keep[k][n] = seq.row(n)[k].recognized ? 1 : 0;
    }
  }
  Eigen::Vector3d pos(std::size_t n, ObjectIndex k) const {
    return seq.row(n)[k].position.template cast<double>();
  }
  double t(std::size_t n) const { return static_cast<double>(seq.times()[n]); }
  void drop(ObjectIndex k, std::size_t n, GateRule r) {
    keep[k][n] = 0;
    why[k][n] = static_cast<std::uint8_t>(static_cast<int>(r) + 1);
    dropped_any = true;
    dropped.emplace_back(n, k);
    touched[k] = std::min(touched[k], n);
    stale[k] = std::min(stale[k], n);
  }
  // The raw state has read keep: nothing touched since.
  void untouch() { std::fill(touched.begin(), touched.end(), nf); }

  // Coincide: against the object's own last accepted detection.
  void coincide() {
    std::vector<std::optional<Eigen::Vector3d>> last(no);
    coincide_from(0, last);
  }
  // Coincide over the frames from @p from on, @p last each object's last accepted detection
  // before it (updated): a forward recurrence, so the frames before are final (GateCache).
  void coincide_from(std::size_t from, std::vector<std::optional<Eigen::Vector3d>>& last) {
    const double coincide2 = params.gate_coincide * params.gate_coincide * (1.0 + 1e-9);
    std::vector<std::uint8_t> shared(no);
    std::vector<std::pair<double, std::uint32_t>> order;
    for (std::size_t n = from; n < nf; ++n) {
      // Which kept detections share a place with another recognized one: only pairs whose x
      // differ by less than gate_coincide (and a margin) are tested (sweep_pairs()).
      std::fill(shared.begin(), shared.end(), 0);
      detail::sweep_pairs(
          no, [&](std::size_t k) { return seq.row(n)[k].recognized; },
          [&](std::size_t k) { return pos(n, k).x(); }, params.gate_coincide * (1.0 + 1e-6), order,
          [&](std::uint32_t a, std::uint32_t b) {
            const double d2 = (pos(n, a) - pos(n, b)).squaredNorm();
            // norm() < gate_coincide, with the square root only near the bound (the same answer)
            if (d2 <= coincide2 && std::sqrt(d2) < params.gate_coincide) shared[a] = shared[b] = 1;
          });
      std::vector<ObjectIndex> bad;
      for (ObjectIndex k = 0; k < no; ++k) {
        if (!keep[k][n] || !shared[k]) continue;
        const Eigen::Vector3d p = pos(n, k);
        if (last[k] && (*last[k] - p).norm() > params.d_near) bad.push_back(k);
      }
      for (ObjectIndex k : bad) drop(k, n, GateRule::Coincide);
      for (ObjectIndex k = 0; k < no; ++k) {
        if (keep[k][n]) last[k] = pos(n, k);
      }
    }
  }

  // Speed: a spike away from both accepted neighbours within gap_max.
  void speed() { speed_from(0); }
  // Speed over the frames from @p from on, those before it decided (keep: what speed kept);
  // only an accepted detection within gap_max before a frame is its reference.
  void speed_from(std::size_t from) {
    for (ObjectIndex k = 0; k < no; ++k) {
      std::optional<std::size_t> prev;
      for (std::size_t m = from; m > 0 && from < nf && t(from) - t(m - 1) <= params.gap_max; --m) {
        if (keep[k][m - 1]) {
          prev = m - 1;
          break;
        }
      }
      for (std::size_t n = from; n < nf; ++n) {
        if (!keep[k][n]) continue;
        std::optional<std::size_t> next;
        for (std::size_t m = n + 1; m < nf && t(m) - t(n) <= params.gap_max; ++m) {
          if (keep[k][m]) {
            next = m;
            break;
          }
        }
        const auto too_fast = [&](std::size_t m) {
          return (pos(m, k) - pos(n, k)).norm() >
                 params.gate_speed * std::abs(t(m) - t(n)) + params.gate_slack;
        };
        const bool has_prev = prev && t(n) - t(*prev) <= params.gap_max;
        if (has_prev && too_fast(*prev) && (!next || too_fast(*next))) {
          drop(k, n, GateRule::Speed);
          continue;
        }
        prev = n;
      }
    }
  }

  // Brings runs and candidate up to date: for each object, the runs that reach stale[k] or
  // later are listed anew (scanning keep from there on), and the candidates from the run before
  // them (its status reads the next run's start). A candidate: a short run (at most gate_blip)
  // followed by gate_isolation unseen or the end, the only runs that can be a blip.
  void list_runs() {
    for (ObjectIndex k = 0; k < no; ++k) {
      const std::size_t s = stale[k];
      if (s >= nf) continue;
      auto& r = runs[k];
      // The runs that end before s (their first frame not kept lies before s) stay.
      const auto first =
          std::lower_bound(r.begin(), r.end(), s, [](const Run& x, std::size_t f) { return x.b < f; });
      const auto stay = static_cast<std::size_t>(first - r.begin());
      std::size_t n = s, a0 = nf;
      if (first != r.end() && first->a < s) a0 = first->a;  // kept up to s: it goes on from there
      r.erase(first, r.end());
      if (a0 < nf) {
        const std::size_t e = next_keep(k, s, 0);
        r.push_back({a0, e});
        n = e;
      }
      for (std::size_t x = next_keep(k, n, 1); x < nf;) {
        const std::size_t e = next_keep(k, x, 0);
        r.push_back({x, e});
        x = next_keep(k, e, 1);
      }
      auto& c = candidate[k];
      const std::size_t from = stay > 0 ? stay - 1 : 0;
      c.erase(std::lower_bound(c.begin(), c.end(), from), c.end());
      for (std::size_t i = from; i < r.size(); ++i) {
        if (k < settled_runs.size() && r[i].a < settled_runs[k]) continue;
        const bool short_run = t(r[i].b - 1) - t(r[i].a) <= params.gate_blip;
        if (short_run && (i + 1 == r.size() || t(r[i + 1].a) - t(r[i].b - 1) >= params.gate_isolation))
          c.push_back(i);
      }
      stale[k] = nf;
    }
  }

  // Only a short run followed by a long gap (or the end) can be a blip.
  bool blip_candidate() {
    list_runs();
    for (ObjectIndex k = 0; k < no; ++k) {
      if (!candidate[k].empty()) return true;
    }
    return false;
  }

  // The first frame from @p n on at which keep[k] is @p v (keep holds only 0 and 1), or nf.
  std::size_t next_keep(ObjectIndex k, std::size_t n, int v) const {
    if (n >= nf) return nf;
    const std::size_t first = keep[k].first();
    HIFES_FRAME_CHECK(n >= first);
    const auto* row = keep[k].data();  // frame `first`
    const void* p = std::memchr(row + (n - first), v, nf - n);
    return p == nullptr ? nf : first + static_cast<std::size_t>(static_cast<const std::uint8_t*>(p) - row);
  }

  // One round of the blip rule, with the knowledge @p st on what is kept so far: drops the short,
  // isolated runs far from where the object is known to be. @return whether it dropped any.
  // Only the candidates (list_runs()) are looked at, object by object in frame order.
  bool blip_round(const InferenceState& st) {
    list_runs();
    bool any = false;
    for (ObjectIndex k = 0; k < no; ++k) {
      const auto& r = runs[k];
      for (const std::size_t i : candidate[k]) {  // drop() leaves runs and candidates as they are
        const std::size_t a = r[i].a, b = r[i].b;
        // The last detection before the run: the end of the run before. (Had that run been
        // dropped this round, it was a candidate, so gate_isolation unseen lies before this one
        // either way: isolated before, whatever came earlier.)
        std::optional<std::size_t> before, after;
        if (i > 0) before = r[i - 1].b - 1;
        if (i + 1 < r.size()) after = r[i + 1].a;
        // Isolated: unseen for gate_isolation after it (or to the end: a candidate), and before
        // it too, or hidden, or vanished beside another object (K1's premise; K1 itself may not
        // fire, as the blip makes the vanishing look like a missed detection). The cheap tests first.
        bool isolated_before = (before ? t(a) - t(*before) : t(a) - t(0)) >= params.gate_isolation ||
                               (a > 0 && st.occluder[k][a - 1] != no_object);
        for (ObjectIndex j = 0; j < no && before && !isolated_before; ++j) {
          isolated_before =
              j != k && keep[j][*before] && (pos(*before, j) - pos(*before, k)).norm() < params.d_near;
        }
        if (!isolated_before) continue;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (std::size_t m = a; m < b; ++m) mean += pos(m, k);
        mean /= static_cast<double>(b - a);
        // The next sustained sighting (a run longer than gate_blip), if any: another blip is no reference.
        std::optional<std::size_t> next_run;
        for (std::size_t j = i + 1; j < r.size() && !next_run; ++j) {
          if (t(r[j].b - 1) - t(r[j].a) > params.gate_blip) next_run = r[j].a;
        }
        const bool has_ref = a > 0 && st.estimate(k, a - 1).allFinite();
        const bool away = (has_ref || next_run) &&
                          (!has_ref || (st.estimate(k, a - 1) - mean).norm() > params.d_near) &&
                          (!next_run || (pos(*next_run, k) - mean).norm() > params.d_near);
        if (away) {  // and isolated, above
          for (std::size_t m = a; m < b; ++m) drop(k, m, GateRule::Blip);
          any = true;
        }
      }
    }
    return any;
  }

  // The coincide and speed drops in frame order, then object order (found object by object:
  // each object's reasons are contiguous).
  std::vector<Drop> coincide_and_speed_drops() const {
    std::vector<Drop> at;
    for (ObjectIndex k = 0; k < no; ++k) {
      const auto& w = why[k];
      const auto by_rule = [](std::uint8_t x) { return x != 0 && x != static_cast<int>(GateRule::Blip) + 1; };
      for (auto it = std::find_if(w.begin(), w.end(), by_rule); it != w.end();
           it = std::find_if(it + 1, w.end(), by_rule))
        at.emplace_back(static_cast<std::size_t>(it - w.begin()), k);
    }
    std::sort(at.begin(), at.end());
    return at;
  }

  // The dropped detections in frame order, then object order: @p early, the coincide and speed
  // drops in that order, and the blip drops of this gate's rounds.
  void report_to(GateReport* report, const std::vector<Drop>& early) const {
    std::vector<Drop> blips;
    for (const Drop& d : dropped) {
      if (why[d.second][d.first] == static_cast<int>(GateRule::Blip) + 1) blips.push_back(d);
    }
    std::sort(blips.begin(), blips.end());
    std::vector<Drop> at(early.size() + blips.size());
    std::merge(early.begin(), early.end(), blips.begin(), blips.end(), at.begin());
    report->dropped.reserve(report->dropped.size() + at.size());
    for (const auto& [n, k] : at)
      report->dropped.push_back({k, n, t(n), pos(n, k), static_cast<GateRule>(why[k][n] - 1)});
  }
};

/// The gate's decisions on a track that grows frame by frame, kept from one gate to the next
/// (the Observer's; observe_with()): coincide is a forward recurrence, so only the new frames
/// are decided, from each object's last accepted detection; speed looks at most gap_max ahead,
/// so only the frames within gap_max of the last frame before are decided again. The masks are
/// kept (no copy: moved into the Gate and back, keep()), with the last gate's blip drops undone
/// at the start (the blip rounds decide anew), and the coincide and speed drops in report order.
/// The same decisions as the rules on the whole track. Another track, other parameters, fewer
/// frames, or masks not given back: decided anew.
template <typename Scalar>
class GateCache {
 public:
  using Drop = typename Gate<Scalar>::Drop;

  // Sets @p g's keep and why to coincide and speed on its track (what Gate::coincide() and
  // Gate::speed() would give), and g.touched to where keep may differ from what the gate before
  // gave back (keep()).
  void coincide_and_speed(Gate<Scalar>& g) {
    const std::size_t nf = g.nf, no = g.no;
    const bool same = valid_ && frames_ > 0 && nf >= frames_ && no == last_.size() && params_ == g.params &&
                      g.t(frames_ - 1) == last_time_;
    valid_ = false;  // until keep(): the masks are the gate's
    if (!same) {
      g.keep.assign(no, FrameVector<std::uint8_t>(nf, 0));
      g.why.assign(no, FrameVector<std::uint8_t>(nf, 0));
      g.keep_from(0);
      last_.assign(no, std::nullopt);
      if (g.params.gate_coincide > 0.0) g.coincide_from(0, last_);
      g.speed();
      coincide_.clear();
      speed_.clear();
      fixed_.clear();
      committed_.clear();
      settled_runs_.clear();
      for (const Drop& d : g.coincide_and_speed_drops())
        (is(g, d, GateRule::Speed) ? speed_ : coincide_).push_back(d);
      finish(g);
      std::fill(g.touched.begin(), g.touched.end(), 0);
      g.runs.assign(no, {});
      g.candidate.assign(no, {});
      std::fill(g.stale.begin(), g.stale.end(), 0);
      return;
    }
    const std::size_t old = frames_;
    g.keep = std::move(keep_);
    g.why = std::move(why_);
    g.runs = std::move(runs_);
    g.candidate = std::move(candidate_);
    g.settled_runs = settled_runs_;
    for (ObjectIndex k = 0; k < no; ++k) {
      detail::grow(g.keep[k], nf, 0);
      detail::grow(g.why[k], nf, 0);
    }
    std::fill(g.touched.begin(), g.touched.end(), old);
    // The last gate's blips are decided anew by this one's rounds (but those of the candidates
    // released: fixed).
    for (const auto& [n, k] : blips_) {
      g.keep[k][n] = 1;
      g.why[k][n] = 0;
      g.touched[k] = std::min(g.touched[k], n);
    }
    const auto blip = static_cast<std::uint8_t>(static_cast<int>(GateRule::Blip) + 1);
    for (const auto& [n, k] : fixed_) g.keep[k][n] = 0, g.why[k][n] = blip;
    // Coincide: the frames before are final; the new ones decided from the objects' last accepted.
    g.keep_from(old);
    if (g.params.gate_coincide > 0.0) g.coincide_from(old, last_);
    // Speed: decided again from the first frame whose look-ahead reaches past the old last frame
    // (the frames before keep what speed kept).
    std::size_t from = old;
    while (from > 0 && g.t(old - 1) - g.t(from - 1) <= g.params.gap_max) --from;
    const auto speed = static_cast<std::uint8_t>(static_cast<int>(GateRule::Speed) + 1);
    for (ObjectIndex k = 0; k < no; ++k) {
      for (std::size_t n = from; n < old; ++n) {
        if (g.why[k][n] == speed) g.keep[k][n] = 1, g.why[k][n] = 0;
      }
      g.touched[k] = std::min(g.touched[k], from);
    }
    g.speed_from(from);
    for (ObjectIndex k = 0; k < no; ++k) g.stale[k] = std::min({g.stale[k], stale_[k], g.touched[k]});
    // The report order: the earlier drops but the speed drops redone, and the new ones (all at
    // frames from `from` on).
    speed_.erase(std::lower_bound(speed_.begin(), speed_.end(), Drop{from, 0}), speed_.end());
    std::vector<Drop> fresh = g.dropped;
    std::sort(fresh.begin(), fresh.end());
    for (const Drop& d : fresh) (is(g, d, GateRule::Speed) ? speed_ : coincide_).push_back(d);
    finish(g);
  }

  // Takes back @p g's masks after its blip rounds (and its blip drops, undone at the next start):
  // what the next coincide_and_speed() starts from. @p g's keep and why are left empty.
  void keep(Gate<Scalar>& g) {
    blips_.clear();
    const auto blip = static_cast<std::uint8_t>(static_cast<int>(GateRule::Blip) + 1);
    for (const Drop& d : g.dropped) {
      if (g.why[d.second][d.first] == blip) blips_.push_back(d);
    }
    keep_ = std::move(g.keep);
    why_ = std::move(g.why);
    runs_ = std::move(g.runs);
    candidate_ = std::move(g.candidate);
    fix_decided(g);
    stale_ = g.stale;
    any_ = g.dropped_any;
    touched_ = g.touched;
    valid_ = true;
  }

  // The coincide and speed drops of the last coincide_and_speed(), in report order (from the
  // first frame held on: the drops before are committed()).
  [[nodiscard]] const std::vector<Drop>& early() const noexcept { return early_; }
  // The drops at the frames released (drop_before()), in report order: final.
  [[nodiscard]] const std::vector<DroppedDetection>& committed() const noexcept { return committed_; }

  // The first frame the next gate may read: each blip candidate still read (not decided for
  // good: fix_decided()) is read from the frame before it (its isolation, the estimate before it).
  [[nodiscard]] std::size_t horizon(std::size_t final) const {
    std::size_t h = final;
    for (std::size_t k = 0; k < candidate_.size() && k < runs_.size(); ++k) {
      const auto& r = runs_[k];
      for (const std::size_t i : candidate_[k]) {
        const std::size_t a = r[i].a, before = i > 0 ? r[i - 1].b - 1 : a;
        h = std::min({h, before, a > 0 ? a - 1 : 0});
      }
    }
    return h;
  }
  // The candidates before the state's settled frame @p final are read by the blip rounds no more
  // (their drops, if any, fixed_) once their decision can no longer change, what the next
  // sustained sighting tells: it has begun before @p final and is longer than gate_blip there
  // (every other thing the decision reads lies before it, final).
  void set_final(std::size_t final) { final_ = final; }

  // Releases the frames before @p n (at most the frames decided), as horizon() allows: their
  // drops become committed() (positions from @p seq), the candidates before them are dropped
  // (decided for good), and the masks and the runs before them released.
  template <typename Track>
  void drop_before(std::size_t n, const Track& seq) {
    if (!valid_) return;
    n = std::min(n, frames_);
    std::vector<Drop> old;  // the drops before n, in report order
    const auto take = [&](std::vector<Drop>& v) {
      const auto e = std::lower_bound(v.begin(), v.end(), Drop{n, 0});
      old.insert(old.end(), v.begin(), e);
      v.erase(v.begin(), e);
    };
    // The candidates that would read a released frame (decided for good: horizon()) are read no
    // more; their blip drops from n on stay as they are (fixed_).
    std::sort(blips_.begin(), blips_.end());
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      const auto& r = runs_[k];
      auto& c = candidate_[k];
      std::vector<std::size_t> stay;
      for (const std::size_t i : c) {
        const std::size_t a = r[i].a, before = i > 0 ? r[i - 1].b - 1 : a;
        if (a > n && before >= n) {
          stay.push_back(i);
          continue;
        }
        settled_runs_.resize(candidate_.size(), 0);
        settled_runs_[k] = std::max(settled_runs_[k], r[i].b);
        for (auto it = blips_.begin(); it != blips_.end();) {
          if (it->second == k && it->first >= std::max(a, n) && it->first < r[i].b) {
            fixed_.push_back(*it);
            it = blips_.erase(it);
          } else {
            ++it;
          }
        }
      }
      c = std::move(stay);
    }
    std::sort(fixed_.begin(), fixed_.end());
    take(coincide_);
    take(speed_);
    take(blips_);
    take(fixed_);
    std::sort(old.begin(), old.end());
    for (const auto& [f, k] : old) {
      committed_.push_back({k, f, static_cast<double>(seq.times()[f]),
                            seq.row(f)[k].position.template cast<double>(),
                            static_cast<GateRule>(why_[k][f] - 1)});
    }
    merge_early();
    for (std::size_t k = 0; k < keep_.size(); ++k) {
      keep_[k].drop_before(n);
      why_[k].drop_before(n);
    }
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      auto& r = runs_[k];
      auto& c = candidate_[k];
      // The first run kept: the one before the first candidate kept, or before the first run
      // that reaches n.
      std::size_t first = 0;
      while (first < r.size() && r[first].b < n) ++first;
      if (!c.empty()) first = std::min(first, c.front());
      const std::size_t cut = first > 0 ? first - 1 : 0;
      for (auto& i : c) i -= cut;
      r.erase(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(cut));
    }
  }
  // The accepted detections the last gate gave back, or null when it dropped none.
  [[nodiscard]] const Accepted* mask() const noexcept { return valid_ && any_ ? &keep_ : nullptr; }
  // Per object, the first frame of mask() the raw state has not read (RawStateCache::update()'s hint).
  [[nodiscard]] const std::vector<std::size_t>& touched() const noexcept { return touched_; }
  // The raw state has read mask().
  void untouch() { std::fill(touched_.begin(), touched_.end(), frames_); }

 private:
  static bool is(const Gate<Scalar>& g, const Drop& d, GateRule r) {
    return g.why[d.second][d.first] == static_cast<int>(r) + 1;
  }

  // early_: the coincide, speed and fixed drops, in report order.
  void merge_early() {
    std::vector<Drop> cs(coincide_.size() + speed_.size());
    std::merge(coincide_.begin(), coincide_.end(), speed_.begin(), speed_.end(), cs.begin());
    early_.resize(cs.size() + fixed_.size());
    std::merge(cs.begin(), cs.end(), fixed_.begin(), fixed_.end(), early_.begin());
  }

  // Takes the candidates decided for good (set_final()) out of the rounds, their drops kept.
  void fix_decided(const Gate<Scalar>& g) {
    bool any = false;
    for (std::size_t k = 0; k < candidate_.size() && k < runs_.size(); ++k) {
      const auto& r = runs_[k];
      auto& c = candidate_[k];
      std::vector<std::size_t> stay;
      for (const std::size_t i : c) {
        bool decided = false;
        for (std::size_t j = i + 1; j < r.size() && !decided && r[j].a < final_; ++j) {
          const std::size_t end = std::min(r[j].b, final_);
          decided = end > r[j].a && g.t(end - 1) - g.t(r[j].a) > params_.gate_blip;
        }
        if (!decided) {
          stay.push_back(i);
          continue;
        }
        settled_runs_.resize(candidate_.size(), 0);
        settled_runs_[k] = std::max(settled_runs_[k], r[i].b);
        for (auto it = blips_.begin(); it != blips_.end();) {
          if (it->second == k && it->first >= r[i].a && it->first < r[i].b) {
            fixed_.push_back(*it);
            it = blips_.erase(it);
            any = true;
          } else {
            ++it;
          }
        }
      }
      c = std::move(stay);
    }
    if (any) {
      std::sort(fixed_.begin(), fixed_.end());
      merge_early();
    }
  }

  void finish(Gate<Scalar>& g) {
    merge_early();
    g.dropped.clear();  // the blip rounds record theirs from here
    g.dropped_any = !early_.empty();
    frames_ = g.nf;
    last_time_ = g.nf > 0 ? g.t(g.nf - 1) : 0.0;
    params_ = g.params;
  }

  bool valid_ = false;      // keep_ and why_ hold the last gate's masks
  std::size_t frames_ = 0;  // frames decided
  double last_time_ = 0.0;  // the time of the last of them
  Parameters params_;
  std::vector<std::optional<Eigen::Vector3d>> last_;           // coincide: each object's last accepted
  Accepted keep_, why_;                                        // the last gate's, after its blip rounds
  std::vector<Drop> blips_;                                    // its blip drops
  std::vector<std::vector<typename Gate<Scalar>::Run>> runs_;  // its runs (Gate::list_runs())
  std::vector<std::vector<std::size_t>> candidate_;            // and which are candidates
  std::vector<std::size_t> stale_;                             // from where they are not listed
  std::vector<Drop> coincide_, speed_;       // the coincide and the speed drops, in report order
  std::vector<Drop> early_;                  // both, in report order
  std::vector<DroppedDetection> committed_;  // the drops at released frames (drop_before())
  std::vector<Drop> fixed_;  // blip drops of candidates read no more (fix_decided()), in report order
  std::size_t final_ = 0;    // set_final()
  std::vector<std::size_t> settled_runs_;  // Gate::settled_runs
  std::vector<std::size_t> touched_;       // see touched()
  bool any_ = false;                       // the last gate dropped any
};

/// @p seq with the detections that @p accepted drops made unrecognized (Accepted).
template <typename Scalar>
TrackSequence<Scalar> without_dropped(const TrackSequence<Scalar>& seq, const Accepted& accepted) {
  const std::size_t nf = seq.frame_count(), no = seq.object_count();
  TrackSequence<Scalar> out(seq.object_names());
  for (const auto& p : seq.places()) out.add_place(p.name, p.min, p.max);
  for (const auto& [name, value] : seq.params()) out.set_param(name, value);
  out.reserve_frames(nf);
  std::vector<Observation<Scalar>> f(no);
  for (std::size_t n = 0; n < nf; ++n) {
    for (ObjectIndex k = 0; k < no; ++k)
      f[k] = accepted[k][n] || !seq.row(n)[k].recognized ? seq.row(n)[k] : Observation<Scalar>::unseen();
    out.append_frame(seq.time(n), f);
  }
  return out;
}

/// The gate: which detections it accepts (Accepted), or nullopt when it drops none; and when its
/// last blip round ran the knowledge (with @p rules) on exactly what it accepts, that state and
/// report in @p state / @p knowledge (observe() reuses them rather than computing them again),
/// or, when that round ran in place (knowledge_on()), in *states->result. The first round starts
/// from states->first when kept, the others from states->last; a first round that drops keeps
/// its knowledge in states->round1 (states->keep_round1). @p state is left empty otherwise. The track is
/// never copied: the knowledge reads it through what is accepted. With @p decided, the masks stay there:
/// nullopt, and decided->mask() is what is accepted (null when nothing is dropped).
template <typename Scalar>
[[nodiscard]] std::optional<Accepted> gate_accepted(const TrackSequence<Scalar>& seq,
                                                    const Parameters& params, GateReport* report,
                                                    const KnowledgeSwitches& rules,
                                                    std::optional<InferenceState>* state,
                                                    KnowledgeReport* knowledge, const Extensions& ext,
                                                    PairStorage storage, RawStateCache<Scalar>* cache,
                                                    GateCache<Scalar>* decided, KnowledgeStates* states) {
  params.validate();
  check_inference_size(seq.object_count(), seq.frame_count() - seq.first_held_frame());
  Gate<Scalar> g(seq, params, decided != nullptr);  // GateCache keeps its own masks
  if (decided != nullptr) {
    decided->coincide_and_speed(g);
  } else {
    if (params.gate_coincide > 0.0) g.coincide();
    g.speed();
  }
  // Blip, in rounds: the knowledge on what is kept so far says which objects are hidden.
  // Without a candidate no knowledge is needed (the common case costs O(frames x objects)).
  const bool candidate = g.blip_candidate();
  std::optional<InferenceState> scratch;
  for (int round = 0; round < 8 && candidate; ++round) {
    const Accepted* mask = g.dropped_any ? &g.keep : nullptr;
    KnowledgeReport kr;
    InferenceState* st = nullptr;
    if (cache != nullptr) {
      const auto& raw =
          cache->update(seq, params, ext, storage, mask, decided != nullptr ? &g.touched : nullptr);
      g.untouch();
      KnowledgeStart* from = nullptr;
      if (states != nullptr)
        from = round == 0 && states->first.done != nullptr ? &states->first : &states->last;
      st = &knowledge_on(raw, *cache, from, rules, scratch, kr);
      if (states != nullptr && st != from->done) ++states->copies;
    } else {
      scratch = inference_state(seq, params, ext, storage, mask);
      kr = run_knowledge(*scratch, rules);
      st = &*scratch;
    }
    const bool dropped = g.blip_round(*st);
    if (round == 0 && states != nullptr && cache != nullptr) {
      // A first round that drops: its knowledge is where the next evaluation's first round starts.
      states->keep_round1 = dropped && !states->no_round1;
      if (states->keep_round1) {
        if (st != &states->round1) {
          states->round1 = *st;  // once: it is brought up to date in place from then on
          cache->clear_dirty(1);
        }
        states->round1_report = kr;
      }
    }
    if (!dropped) {  // it is what is accepted
      const bool in_place = !(scratch && st == &*scratch);
      if (state != nullptr && !in_place) *state = std::move(scratch);
      if (state != nullptr) *knowledge = kr;
      if (states != nullptr && state != nullptr && in_place) states->result = st;
      break;
    }
  }
  if (report != nullptr) {
    if (decided != nullptr) report->dropped = decided->committed();  // those before released frames
    g.report_to(report, decided != nullptr ? decided->early() : g.coincide_and_speed_drops());
  }
  if (decided != nullptr) {
    decided->keep(g);
    return std::nullopt;
  }
  if (!g.dropped_any) return std::nullopt;  // nothing dropped: the sequence as it is
  return std::move(g.keep);
}
}  // namespace detail

}  // namespace hifes
